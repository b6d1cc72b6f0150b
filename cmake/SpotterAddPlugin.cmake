# spotter_add_plugin(NAME KIND <env|agent|boundary|intervention> SOURCES ... [LIBRARIES ...])
#
# Builds libspotter-<kind>-<name>.so with hidden visibility, linked to the SDK, and installs it
# into lib/spotter/plugins. In Spotter's own build the library goes to the build's plugin folder
# and is recorded in the global property SPOTTER_BUILT_PLUGINS ("<kind>:<name>") so the tests can
# check that each one is discovered and loads. Against an installed Spotter
# (find_package(Spotter)) it goes to SPOTTER_PLUGIN_OUTPUT_DIR if set, else the current binary
# folder: load it from there with `spotter ... --plugin-path DIR`.
function(spotter_add_plugin name)
  cmake_parse_arguments(ARG "" "KIND" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_KIND MATCHES "^(env|agent|boundary|intervention)$")
    message(FATAL_ERROR "spotter_add_plugin(${name}): KIND must be env, agent, boundary or "
                        "intervention (got '${ARG_KIND}')")
  endif()
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "spotter_add_plugin(${name}): SOURCES is required")
  endif()
  set(target spotter-${ARG_KIND}-${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  if(DEFINED SPOTTER_PLUGIN_OUTPUT_DIR)
    set(output_dir ${SPOTTER_PLUGIN_OUTPUT_DIR})
  else()
    set(output_dir ${CMAKE_CURRENT_BINARY_DIR})
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX "lib"
    OUTPUT_NAME ${target}
    LIBRARY_OUTPUT_DIRECTORY ${output_dir}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    BUILD_RPATH "$ORIGIN/../.."
    INSTALL_RPATH "$ORIGIN/../..")
  if(TARGET spotter_core)
    target_link_libraries(${target} PRIVATE spotter_core spotter_warnings ${ARG_LIBRARIES})
    set_property(GLOBAL APPEND PROPERTY SPOTTER_BUILT_PLUGINS "${ARG_KIND}:${name}")
    set_property(GLOBAL APPEND PROPERTY SPOTTER_PLUGIN_TARGETS ${target})
  else()
    target_link_libraries(${target} PRIVATE Spotter::core ${ARG_LIBRARIES})
  endif()
  install(TARGETS ${target} LIBRARY DESTINATION lib/spotter/plugins)
endfunction()

# spotter_add_plugin_test(NAME KIND <kind> SOURCES ... [LIBRARIES ...])
#
# A GoogleTest executable for one in-tree plugin. It links the SDK (not the plugin: tests load
# the real .so through the registry) and gets SPOTTER_PLUGIN_FILE, the plugin's path.
function(spotter_add_plugin_test name)
  if(NOT SPOTTER_BUILD_TESTS OR NOT TARGET spotter_core)
    return()
  endif()
  cmake_parse_arguments(ARG "" "KIND" "SOURCES;LIBRARIES" ${ARGN})
  set(plugin spotter-${ARG_KIND}-${name})
  set(target test-${ARG_KIND}-${name})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE spotter_core spotter_warnings GTest::gtest_main
                        GTest::gmock ${ARG_LIBRARIES})
  target_compile_definitions(${target} PRIVATE SPOTTER_PLUGIN_FILE="$<TARGET_FILE:${plugin}>")
  add_dependencies(${target} ${plugin})
  gtest_discover_tests(${target} TEST_PREFIX "${ARG_KIND}.${name}." DISCOVERY_MODE PRE_TEST)
endfunction()
