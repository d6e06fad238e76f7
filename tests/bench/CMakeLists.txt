# constellation_bench: the benchmark program (a measurement, not a ctest test; see docs/benchmark.md).
add_executable(constellation_bench
  constellation_bench.cpp
  bench_scenario.cpp
  process_monitor.cpp
  round_trip.cpp
  step_probe.cpp)
target_link_libraries(constellation_bench PRIVATE cs_sim cs_dds nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_definitions(constellation_bench PRIVATE CS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                       CS_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
