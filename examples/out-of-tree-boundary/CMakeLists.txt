# A boundary plugin built outside Spotter's tree, against the installed SDK only:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build
#   PREFIX/bin/spotter check velocity-band --plugin-path build
cmake_minimum_required(VERSION 3.25)
project(velocity_band LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Spotter CONFIG REQUIRED)
spotter_add_plugin(velocity-band KIND boundary SOURCES velocity_band.cc)
target_compile_options(spotter-boundary-velocity-band PRIVATE -Wall -Wextra -Werror)
