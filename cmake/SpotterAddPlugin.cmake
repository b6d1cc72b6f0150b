# spotter_add_plugin(NAME KIND <env|agent|boundary|intervention> SOURCES ... [LIBRARIES ...])
#
# Builds libspotter-<kind>-<name>.so into the plugin folder with hidden visibility, linked to the
# SDK. Every in-tree plugin is recorded in the global property SPOTTER_BUILT_PLUGINS as
# "<kind>:<name>" so the tests can check that each one is discovered and loads.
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
  set_target_properties(${target} PROPERTIES
    PREFIX "lib"
    OUTPUT_NAME ${target}
    LIBRARY_OUTPUT_DIRECTORY ${SPOTTER_PLUGIN_OUTPUT_DIR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    BUILD_RPATH "$ORIGIN/../.."
    INSTALL_RPATH "$ORIGIN/../..")
  target_link_libraries(${target} PRIVATE spotter_core spotter_warnings ${ARG_LIBRARIES})
  set_property(GLOBAL APPEND PROPERTY SPOTTER_BUILT_PLUGINS "${ARG_KIND}:${name}")
  set_property(GLOBAL APPEND PROPERTY SPOTTER_PLUGIN_TARGETS ${target})
endfunction()

# spotter_add_plugin_test(NAME KIND <kind> SOURCES ... [LIBRARIES ...])
#
# A GoogleTest executable for one in-tree plugin. It links the SDK (not the plugin: tests load
# the real .so through the registry) and gets SPOTTER_PLUGIN_FILE, the plugin's path.
function(spotter_add_plugin_test name)
  if(NOT SPOTTER_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "KIND" "SOURCES;LIBRARIES" ${ARGN})
  set(plugin spotter-${ARG_KIND}-${name})
  set(target test-${ARG_KIND}-${name})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE spotter_core spotter_warnings GTest::gtest_main
                        ${ARG_LIBRARIES})
  target_compile_definitions(${target} PRIVATE SPOTTER_PLUGIN_FILE="$<TARGET_FILE:${plugin}>")
  add_dependencies(${target} ${plugin})
  gtest_discover_tests(${target} TEST_PREFIX "${ARG_KIND}.${name}." DISCOVERY_MODE PRE_TEST)
endfunction()
