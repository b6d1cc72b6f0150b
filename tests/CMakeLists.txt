add_subdirectory(fixtures/plugins)

# Core pieces, and the loader against the fixtures.
add_executable(unit_tests
  unit/io_test.cc
  unit/params_test.cc
  unit/registry_test.cc
  unit/space_test.cc
  unit/statistics_test.cc
  unit/experiment_test.cc
  unit/schedule_test.cc)
target_link_libraries(unit_tests PRIVATE spotter_core spotter_warnings GTest::gtest_main
                      GTest::gmock)
target_compile_definitions(unit_tests PRIVATE SPOTTER_FIXTURE_DIR="${SPOTTER_FIXTURE_DIR}")
get_property(fixture_targets GLOBAL PROPERTY SPOTTER_FIXTURE_TARGETS)
get_property(plugin_targets GLOBAL PROPERTY SPOTTER_PLUGIN_TARGETS)
add_dependencies(unit_tests ${fixture_targets} ${plugin_targets})
gtest_discover_tests(unit_tests TEST_PREFIX "unit." DISCOVERY_MODE PRE_TEST)

# Every conformance check on every discovered plugin.
get_property(built_plugins GLOBAL PROPERTY SPOTTER_BUILT_PLUGINS)
set(SPOTTER_BUILT_PLUGINS_LIST "")
foreach(p ${built_plugins})
  string(APPEND SPOTTER_BUILT_PLUGINS_LIST "\"${p}\", ")
endforeach()
configure_file(conformance/built_plugins.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/built_plugins.h
               @ONLY)
add_executable(conformance_tests conformance/conformance_test.cc)
target_include_directories(conformance_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(conformance_tests PRIVATE spotter_core spotter_warnings GTest::gtest_main
                      GTest::gmock)
target_compile_definitions(conformance_tests PRIVATE SPOTTER_FIXTURE_DIR="${SPOTTER_FIXTURE_DIR}")
add_dependencies(conformance_tests ${plugin_targets} fixture-plain_env fixture-nan_scene)
# One ctest process per plugin (each process loads every plugin, libtorch included, so one per
# check would spend most of its time starting up), one for the pairings, one for discovery.
foreach(p ${built_plugins})
  string(REPLACE ":" "_" filter_name "${p}")
  string(REPLACE "-" "_" filter_name "${filter_name}")
  string(REPLACE ":" "." test_name "${p}")
  add_test(NAME conformance.${test_name}
           COMMAND conformance_tests --gtest_filter=AllPlugins/Conformance.Passes/${filter_name}_*)
endforeach()
add_test(NAME conformance.pairings COMMAND conformance_tests --gtest_filter=AllPairings/*)
add_test(NAME conformance.discovery COMMAND conformance_tests --gtest_filter=Discovery.*)
add_test(NAME conformance.scene-fixtures COMMAND conformance_tests --gtest_filter=SceneCheck.*)

# The command line end to end.
add_executable(cli_tests integration/cli_test.cc)
target_link_libraries(cli_tests PRIVATE spotter_warnings GTest::gtest_main GTest::gmock
                      nlohmann_json::nlohmann_json)
target_compile_definitions(cli_tests PRIVATE
  SPOTTER_CLI="$<TARGET_FILE:spotter>"
  SPOTTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SPOTTER_FIXTURE_DIR="${SPOTTER_FIXTURE_DIR}")
add_dependencies(cli_tests spotter ${fixture_targets})
gtest_discover_tests(cli_tests TEST_PREFIX "cli." DISCOVERY_MODE PRE_TEST)

# `spotter compare` on short training runs.
add_executable(compare_tests integration/compare_test.cc)
target_link_libraries(compare_tests PRIVATE spotter_warnings GTest::gtest_main GTest::gmock)
target_compile_definitions(compare_tests PRIVATE SPOTTER_CLI="$<TARGET_FILE:spotter>")
add_dependencies(compare_tests spotter)
gtest_discover_tests(compare_tests TEST_PREFIX "compare." DISCOVERY_MODE PRE_TEST)

# Formatting is part of the tests.
add_test(NAME style.clang-format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
# No function of core/src or apps/spotter over 80 lines (clang-tidy, on this build's
# compile_commands.json).
add_test(NAME style.function-size
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-function-size.sh ${CMAKE_BINARY_DIR})
set_tests_properties(style.function-size PROPERTIES TIMEOUT 900)
# One owner per fact: run-folder names only in RunFolder, no table of thresholds; and the check
# fails on a fixture that breaks both rules.
add_test(NAME style.run-folder-names
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-run-folder-names.sh)
add_test(NAME style.run-folder-names.catches
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-run-folder-names.sh
                 ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/style/run_folder_names.txt)
set_tests_properties(style.run-folder-names.catches PROPERTIES WILL_FAIL TRUE)

add_executable(train_tests integration/train_test.cc)
target_link_libraries(train_tests PRIVATE spotter_warnings GTest::gtest_main GTest::gmock
                      nlohmann_json::nlohmann_json)
target_compile_definitions(train_tests PRIVATE SPOTTER_CLI="$<TARGET_FILE:spotter>"
                           SPOTTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(train_tests spotter)
gtest_discover_tests(train_tests TEST_PREFIX "train." DISCOVERY_MODE PRE_TEST)

# `spotter rollout --run DIR`: a trained run replayed, reproducing its final evaluation.
add_executable(replay_tests integration/replay_test.cc)
target_link_libraries(replay_tests PRIVATE spotter_warnings GTest::gtest_main GTest::gmock)
target_compile_definitions(replay_tests PRIVATE SPOTTER_CLI="$<TARGET_FILE:spotter>")
add_dependencies(replay_tests spotter)
gtest_discover_tests(replay_tests TEST_PREFIX "replay." DISCOVERY_MODE PRE_TEST)

# `spotter report --html`, and the page in headless Chromium (skipped without /usr/bin/chromium).
add_executable(report_html_tests integration/report_html_test.cc)
target_link_libraries(report_html_tests PRIVATE spotter_core spotter_warnings GTest::gtest_main
                      GTest::gmock)
target_compile_definitions(report_html_tests PRIVATE SPOTTER_CLI="$<TARGET_FILE:spotter>")
add_dependencies(report_html_tests spotter)
gtest_discover_tests(report_html_tests TEST_PREFIX "report-html." DISCOVERY_MODE PRE_TEST)

# Schedules of boundary and intervention parameters, and the boundary's off condition.
add_executable(schedule_tests integration/schedule_test.cc)
target_link_libraries(schedule_tests PRIVATE spotter_warnings GTest::gtest_main GTest::gmock
                      nlohmann_json::nlohmann_json)
target_compile_definitions(schedule_tests PRIVATE SPOTTER_CLI="$<TARGET_FILE:spotter>")
add_dependencies(schedule_tests spotter)
gtest_discover_tests(schedule_tests TEST_PREFIX "schedule." DISCOVERY_MODE PRE_TEST)

# Faults: SIGKILL at every checkpoint write, a full disk, damaged files, a crashing plugin.
add_executable(fault_tests integration/fault_test.cc)
target_link_libraries(fault_tests PRIVATE spotter_warnings GTest::gtest_main GTest::gmock)
target_compile_definitions(fault_tests PRIVATE SPOTTER_CLI="$<TARGET_FILE:spotter>"
                           SPOTTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SPOTTER_FIXTURE_DIR="${SPOTTER_FIXTURE_DIR}")
add_dependencies(fault_tests spotter ${fixture_targets})
gtest_discover_tests(fault_tests TEST_PREFIX "fault." DISCOVERY_MODE PRE_TEST)

add_executable(run_folder_tests integration/run_folder_test.cc)
target_link_libraries(run_folder_tests PRIVATE spotter_core spotter_warnings GTest::gtest_main
                      GTest::gmock nlohmann_json::nlohmann_json)
target_compile_definitions(run_folder_tests PRIVATE SPOTTER_CLI="$<TARGET_FILE:spotter>"
                           SPOTTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SPOTTER_FIXTURE_DIR="${SPOTTER_FIXTURE_DIR}")
add_dependencies(run_folder_tests spotter ${fixture_targets})
gtest_discover_tests(run_folder_tests TEST_PREFIX "run-folder." DISCOVERY_MODE PRE_TEST)

# The installed SDK and an out-of-tree plugin built against it.
add_test(NAME sdk.out-of-tree
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sdk/out_of_tree.sh ${CMAKE_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(sdk.out-of-tree PROPERTIES TIMEOUT 600)

# Sweeps: the grid, names, shards and the report's statistics (no processes, no plugins).
add_executable(sweep_tests unit/sweep_test.cc)
target_link_libraries(sweep_tests PRIVATE spotter_core spotter_warnings GTest::gtest_main
                      GTest::gmock)
target_compile_definitions(sweep_tests PRIVATE SPOTTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(sweep_tests TEST_PREFIX "sweep." DISCOVERY_MODE PRE_TEST)

# Tunes: the tune section, rung selection, the held-out verdicts (no processes, no plugins).
add_executable(tune_tests unit/tune_test.cc)
target_link_libraries(tune_tests PRIVATE spotter_core spotter_warnings GTest::gtest_main
                      GTest::gmock)
gtest_discover_tests(tune_tests TEST_PREFIX "tune." DISCOVERY_MODE PRE_TEST)

# `spotter tune` end to end: a tiny tune through the real binary, rerun, bad input.
add_executable(tune_cli_tests integration/tune_cli_test.cc)
target_link_libraries(tune_cli_tests PRIVATE spotter_warnings GTest::gtest_main GTest::gmock)
target_compile_definitions(tune_cli_tests PRIVATE SPOTTER_CLI="$<TARGET_FILE:spotter>"
                           SPOTTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tune_cli_tests spotter)
gtest_discover_tests(tune_cli_tests TEST_PREFIX "tune-cli." DISCOVERY_MODE PRE_TEST
                     PROPERTIES TIMEOUT 600)

# `spotter sweep` and `spotter report` end to end (the MPI case runs when MPI was found).
add_executable(sweep_cli_tests integration/sweep_cli_test.cc)
target_link_libraries(sweep_cli_tests PRIVATE spotter_warnings GTest::gtest_main GTest::gmock
                      nlohmann_json::nlohmann_json)
if(SPOTTER_WITH_MPI)
  set(spotter_test_mpi 1)
else()
  set(spotter_test_mpi 0)
endif()
target_compile_definitions(sweep_cli_tests PRIVATE SPOTTER_CLI="$<TARGET_FILE:spotter>"
                           SPOTTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SPOTTER_TEST_MPI=${spotter_test_mpi}
                           SPOTTER_MPIEXEC="${SPOTTER_MPIEXEC}")
add_dependencies(sweep_cli_tests spotter)
gtest_discover_tests(sweep_cli_tests TEST_PREFIX "sweep-cli." DISCOVERY_MODE PRE_TEST
                     PROPERTIES TIMEOUT 600)

# Limits on every input (issue 14): numbers out of range, duplicate keys, folders given as
# files, through the real binary.
add_executable(limits_tests integration/limits_test.cc)
target_link_libraries(limits_tests PRIVATE spotter_warnings GTest::gtest_main GTest::gmock)
target_compile_definitions(limits_tests PRIVATE SPOTTER_CLI="$<TARGET_FILE:spotter>")
add_dependencies(limits_tests spotter)
gtest_discover_tests(limits_tests TEST_PREFIX "limits." DISCOVERY_MODE PRE_TEST)

# The fidelity suite: the ODE ports against the MuJoCo backend (when MuJoCo is built).
if(SPOTTER_WITH_MUJOCO)
  add_executable(fidelity_tests fidelity/fidelity_test.cc)
  target_link_libraries(fidelity_tests PRIVATE spotter_core spotter-planar spotter_warnings
                        GTest::gtest_main)
  target_compile_definitions(fidelity_tests PRIVATE
    SPOTTER_ODE_HOPPER="$<TARGET_FILE:spotter-env-hopper>"
    SPOTTER_MUJOCO_HOPPER="$<TARGET_FILE:spotter-env-mujoco-hopper>"
    SPOTTER_ODE_WALKER2D="$<TARGET_FILE:spotter-env-walker2d>"
    SPOTTER_MUJOCO_WALKER2D="$<TARGET_FILE:spotter-env-mujoco-walker2d>")
  add_dependencies(fidelity_tests spotter-env-hopper spotter-env-mujoco-hopper
                   spotter-env-walker2d spotter-env-mujoco-walker2d)
  gtest_discover_tests(fidelity_tests TEST_PREFIX "fidelity." DISCOVERY_MODE PRE_TEST)
endif()

# libspotter_render: camera, colours, GIF and PNG bytes, the guarded scene (on the drawable
# fixture env).
add_executable(render_tests unit/render_test.cc)
target_link_libraries(render_tests PRIVATE spotter_render spotter_warnings GTest::gtest_main
                      GTest::gmock PkgConfig::CAIRO GIF::GIF)
target_compile_definitions(render_tests PRIVATE SPOTTER_FIXTURE_DIR="${SPOTTER_FIXTURE_DIR}")
add_dependencies(render_tests fixture-scene_env)
gtest_discover_tests(render_tests TEST_PREFIX "render." DISCOVERY_MODE PRE_TEST)

# `spotter render` end to end, on the drawable fixture env.
add_executable(render_cli_tests integration/render_cli_test.cc)
target_link_libraries(render_cli_tests PRIVATE spotter_warnings GTest::gtest_main GTest::gmock)
target_compile_definitions(render_cli_tests PRIVATE SPOTTER_CLI="$<TARGET_FILE:spotter>"
                           SPOTTER_FIXTURE_DIR="${SPOTTER_FIXTURE_DIR}")
add_dependencies(render_cli_tests spotter ${fixture_targets})
gtest_discover_tests(render_cli_tests TEST_PREFIX "render-cli." DISCOVERY_MODE PRE_TEST)
