# Libraries shared by the services, one folder each. Dependencies point one way (docs/architecture.md "Layout").
file(GLOB CS_MATH_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/math/*.cpp)
add_library(cs_math STATIC ${CS_MATH_SRC})
target_include_directories(cs_math PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cs_math PUBLIC Eigen3::Eigen)

file(GLOB CS_MODELS_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/models/*.cpp)
add_library(cs_models STATIC ${CS_MODELS_SRC})
target_link_libraries(cs_models PUBLIC cs_math SUNDIALS::arkode SUNDIALS::nvecserial PRIVATE OpenSSL::Crypto)
# Model data (IGRF coefficients, GOST tables) are read at run time from the source tree (or $CS_MODEL_DATA_DIR).
target_compile_definitions(cs_models PRIVATE CS_MODEL_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models/data")

file(GLOB CS_DIGEST_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/digest/*.cpp)
add_library(cs_digest STATIC ${CS_DIGEST_SRC})
target_include_directories(cs_digest PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cs_digest PUBLIC OpenSSL::Crypto)

file(GLOB CS_SCENARIO_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenario/*.cpp)
add_library(cs_scenario STATIC ${CS_SCENARIO_SRC})
target_link_libraries(cs_scenario PUBLIC cs_models PRIVATE cs_adcs yaml-cpp::yaml-cpp)

file(GLOB CS_SIM_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp)
add_library(cs_sim STATIC ${CS_SIM_SRC})
target_link_libraries(cs_sim PUBLIC cs_adcs cs_formation cs_scenario cs_models cs_digest)

file(GLOB CS_PROCESS_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/process/*.cpp)
add_library(cs_process STATIC ${CS_PROCESS_SRC})
target_include_directories(cs_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cs_process PUBLIC Threads::Threads cs_scenario cs_digest CLI11::CLI11)

file(GLOB CS_DDS_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dds/*.cpp)
add_library(cs_dds STATIC ${CS_DDS_SRC})
# The conversions (dds/message_conversions.h) take the node's plain inputs and outputs (common/sim, no DDS).
target_link_libraries(cs_dds PUBLIC cs_topics cs_scenario cs_sim cs_process cs_security fastrtps fastcdr)
# The transport counts file (dds/transport_counts_file.h) is JSON.
target_link_libraries(cs_dds PRIVATE nlohmann_json::nlohmann_json)

# DDS Security: the run-local PKI and signed governance/permissions made with /usr/bin/openssl. No DDS in it.
file(GLOB CS_SECURITY_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/security/*.cpp)
add_library(cs_security STATIC ${CS_SECURITY_SRC})
target_include_directories(cs_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cs_security PUBLIC Threads::Threads)

# Recording: MCAP writer/reader, IDL schema parsing, generic CDR decoding, recording digest. No DDS in it.
file(GLOB CS_RECORDING_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/recording/*.cpp)
add_library(cs_recording STATIC ${CS_RECORDING_SRC})
target_include_directories(cs_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cs_recording PUBLIC cs_digest PRIVATE PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB)

file(GLOB CS_CONTROL_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/control/*.cpp)
add_library(cs_control STATIC ${CS_CONTROL_SRC})
target_link_libraries(cs_control PUBLIC cs_math)

# ADCS inside the satellite process: sensors, guidance, mode logic and the attitude model that joins them to
# the dynamics ([WHEELS], docs/models.md §8–10). No DDS in it.
file(GLOB CS_ADCS_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/adcs/*.cpp)
add_library(cs_adcs STATIC ${CS_ADCS_SRC})
target_link_libraries(cs_adcs PUBLIC cs_control cs_models)

# Formation flying by aerodynamic force ([AERO], docs/models.md §3–7): HCW LQR, plate-attitude allocation, the
# ellipsoid study. No DDS in it.
file(GLOB CS_FORMATION_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/formation/*.cpp)
if(CS_FORMATION_SRC)
  add_library(cs_formation STATIC ${CS_FORMATION_SRC})
  target_link_libraries(cs_formation PUBLIC cs_adcs cs_models cs_math)
  # CARE of the LQR (docs/models.md §5): SLICOT SB02OD (Debian libslicot-dev, Fortran) over LAPACK and BLAS.
  find_library(CS_SLICOT_LIBRARY NAMES slicot REQUIRED)
  find_package(LAPACK REQUIRED)
  target_link_libraries(cs_formation PRIVATE ${CS_SLICOT_LIBRARY} LAPACK::LAPACK)
endif()
