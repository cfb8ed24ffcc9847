# common/: the library every node links — wire format, transport, clock sync, config,
# sources, event logs and the node runtime. It knows no module.

# The one schema, compiled by protoc at build time into <build>/common/generated/sigtrack/proto/.
set(SIGTRACK_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated/sigtrack/proto)
file(MAKE_DIRECTORY ${SIGTRACK_PROTO_OUT})
add_custom_command(
  OUTPUT ${SIGTRACK_PROTO_OUT}/sigtrack.pb.cc ${SIGTRACK_PROTO_OUT}/sigtrack.pb.h
  COMMAND protobuf::protoc --cpp_out=${SIGTRACK_PROTO_OUT}
          -I ${CMAKE_CURRENT_SOURCE_DIR}/proto ${CMAKE_CURRENT_SOURCE_DIR}/proto/sigtrack.proto
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/proto/sigtrack.proto protobuf::protoc
  COMMENT "protoc sigtrack.proto"
  VERBATIM)
add_library(sigtrack_proto STATIC ${SIGTRACK_PROTO_OUT}/sigtrack.pb.cc)
target_include_directories(sigtrack_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(sigtrack_proto PUBLIC protobuf::libprotobuf PRIVATE sigtrack::sanitizers)
set_target_properties(sigtrack_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(sigtrack::proto ALIAS sigtrack_proto)

# One static library per area; each area's folder under src/ says what it builds.
foreach(area wire clock config transport sources eventlog node geometry)
  add_subdirectory(src/${area})
endforeach()

# Everything of common/ in one name for the nodes.
add_library(sigtrack_common INTERFACE)
foreach(area wire clock config transport sources eventlog node geometry)
  if(TARGET sigtrack_${area})
    target_link_libraries(sigtrack_common INTERFACE sigtrack::${area})
  endif()
endforeach()
add_library(sigtrack::common ALIAS sigtrack_common)

add_subdirectory(tools/bag)
add_subdirectory(tools/probe)
