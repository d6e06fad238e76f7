# Reads a real recording with independent reference libraries from the npm registry (@mcap/core, fzstd, lz4js,
# @foxglove/omgidl-parser, @foxglove/omgidl-serialization; pinned by package-lock.json): see check_recording.sh.
# Needs node and npm (deploy/install-deps.sh installs them) and the npm registry on the first run.
find_program(CS_NODE_EXECUTABLE node)
find_program(CS_NPM_EXECUTABLE npm)

if(CS_NODE_EXECUTABLE)
  if(NOT CS_NPM_EXECUTABLE)
    message(WARNING "node found (${CS_NODE_EXECUTABLE}) but not npm: recording_read_by_mcap_core will fail")
  endif()
  add_test(NAME recording_read_by_mcap_core
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_recording.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                   ${CMAKE_CURRENT_BINARY_DIR}/work 71)
  set_tests_properties(recording_read_by_mcap_core PROPERTIES LABELS integration TIMEOUT 600)
else()
  message(STATUS "node not found: recording_read_by_mcap_core will be skipped (deploy/install-deps.sh installs node)")
  add_test(NAME recording_read_by_mcap_core
           COMMAND bash -c "echo 'recording_read_by_mcap_core: SKIPPED: node not found (deploy/install-deps.sh installs it)'; exit 77")
  set_tests_properties(recording_read_by_mcap_core PROPERTIES LABELS integration SKIP_RETURN_CODE 77)
endif()
