# Multi-process integration tests: they start the real executables (constellation run, satellites, environment,
# supervisor, recorder) on their own DDS domains.
add_executable(integration_tests run_test.cpp crash_test.cpp recording_test.cpp environment_run_test.cpp
                                 failure_injection_test.cpp adcs_run_test.cpp formation_run_test.cpp
                                 deployment_test.cpp security_run_test.cpp fault_trials_test.cpp
                                 hostile_samples_test.cpp restart_test.cpp startup_wait_test.cpp
                                 cli_process.cpp run_watch.cpp)
target_link_libraries(integration_tests PRIVATE cs_sim cs_dds cs_security cs_recording nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(integration_tests PRIVATE CS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           CS_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(integration_tests constellation satellite environment supervisor recorder)
gtest_discover_tests(integration_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS integration)
