cmake_minimum_required(VERSION 3.25)
project(Spotter VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# compile_commands.json, for clang-tidy (scripts/check-function-size.sh).
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SPOTTER_BUILD_TESTS "Build the tests" ON)
option(SPOTTER_BUILD_BENCH "Build the benchmarks" ON)

# The build tree mirrors the install tree: bin/, lib/, lib/spotter/plugins/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(SPOTTER_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/spotter/plugins)
# Installed binaries find libspotter_core next to them (bin/../lib) whatever the prefix.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../lib")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 CONFIG REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

# Boost.DLL is header-only; on std::filesystem it needs no Boost.Filesystem (same define in every
# translation unit, for the ODR).
add_library(spotter_boost_dll INTERFACE)
target_link_libraries(spotter_boost_dll INTERFACE Boost::headers ${CMAKE_DL_LIBS})
target_compile_definitions(spotter_boost_dll INTERFACE BOOST_DLL_USE_STD_FS)

# Warnings are errors for our own code.
add_library(spotter_warnings INTERFACE)
target_compile_options(spotter_warnings INTERFACE -Wall -Wextra -Werror -Wno-deprecated-declarations)

if(SPOTTER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

include(cmake/SpotterAddPlugin.cmake)

add_subdirectory(core)
add_subdirectory(plugins)
add_subdirectory(apps/spotter)

if(SPOTTER_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# The installed SDK: headers, libspotter_core, the CLI, the built-in plugins and a CMake package.
include(CMakePackageConfigHelpers)
install(EXPORT SpotterTargets NAMESPACE Spotter:: DESTINATION lib/cmake/Spotter)
configure_package_config_file(cmake/SpotterConfig.cmake.in
  ${CMAKE_BINARY_DIR}/SpotterConfig.cmake INSTALL_DESTINATION lib/cmake/Spotter)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/SpotterConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/SpotterConfig.cmake ${CMAKE_BINARY_DIR}/SpotterConfigVersion.cmake
  cmake/SpotterAddPlugin.cmake DESTINATION lib/cmake/Spotter)
if(SPOTTER_BUILD_BENCH)
  add_subdirectory(bench)
endif()
