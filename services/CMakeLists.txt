# One folder per executable. Each links the shared service plumbing (cs_dds) and the models it runs.
add_executable(satellite satellite/main.cpp satellite/satellite_service.cpp)
target_link_libraries(satellite PRIVATE cs_dds cs_models cs_digest)

add_executable(environment environment/main.cpp environment/environment_service.cpp)
target_link_libraries(environment PRIVATE cs_dds cs_models)

add_executable(supervisor supervisor/main.cpp supervisor/supervisor_service.cpp supervisor/run_summary.cpp)
target_link_libraries(supervisor PRIVATE cs_dds cs_digest nlohmann_json::nlohmann_json)

add_executable(constellation constellation/main.cpp constellation/run_command.cpp constellation/validate_command.cpp
                             constellation/recording_commands.cpp constellation/replay_command.cpp
                             constellation/plot_command.cpp)
target_link_libraries(constellation PRIVATE cs_dds cs_recording nlohmann_json::nlohmann_json)
target_compile_definitions(constellation PRIVATE CS_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot/plot_run.py")

add_executable(recorder recorder/main.cpp recorder/recorder_service.cpp recorder/run_tap.cpp
                        recorder/recording_sink.cpp)
target_link_libraries(recorder PRIVATE cs_dds cs_recording cs_idl_text)
