# Generates the C++ types of the topics with fastddsgen at build time (nothing generated is committed).
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(IDL_FILES RunControl SatelliteState EnvironmentModel EnvironmentSample ProcessStatus Event RelativeState
    AttitudeCommand FailureRequest AdcsTelemetry)
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(GEN_SRCS)
foreach(name ${IDL_FILES})
  set(idl ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
  set(out ${GEN_DIR}/${name}.cxx ${GEN_DIR}/${name}.h ${GEN_DIR}/${name}PubSubTypes.cxx ${GEN_DIR}/${name}PubSubTypes.h)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN_DIR}
    COMMAND ${FASTDDSGEN} -replace -d ${GEN_DIR} ${idl}
    DEPENDS ${idl} VERBATIM COMMENT "fastddsgen ${name}.idl")
  list(APPEND GEN_SRCS ${out})
endforeach()
add_library(cs_topics STATIC ${GEN_SRCS})
target_include_directories(cs_topics SYSTEM PUBLIC ${GEN_DIR})
target_link_libraries(cs_topics PUBLIC fastrtps fastcdr)
# The IDL text is also embedded as the schema of each recording channel (later: recording issue).
set(CS_IDL_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")
