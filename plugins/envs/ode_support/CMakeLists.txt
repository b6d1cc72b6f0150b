# Shared by the ODE env plugins; a static library, not a plugin.
add_library(spotter-ode-support STATIC ode_support.cc)
target_include_directories(spotter-ode-support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spotter-ode-support PUBLIC spotter_core PkgConfig::ODE PRIVATE spotter_warnings)
