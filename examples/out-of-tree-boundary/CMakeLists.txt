# A boundary plugin built outside Spotter's tree, against the installed SDK only:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=PREFIX -DCMAKE_BUILD_TYPE=Release
#   cmake --build build
#   PREFIX/bin/spotter check velocity-band --plugin-path build
# (No build type means -O0: the package does not choose one for this project.) Installing it,
# cmake --install build --prefix PREFIX, puts it in PREFIX/lib/spotter/plugins, where that
# spotter finds it without --plugin-path.
cmake_minimum_required(VERSION 3.25)
project(velocity_band LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Spotter CONFIG REQUIRED)
spotter_add_plugin(velocity-band KIND boundary SOURCES velocity_band.cc)
target_compile_options(spotter-boundary-velocity-band PRIVATE -Wall -Wextra -Werror)
