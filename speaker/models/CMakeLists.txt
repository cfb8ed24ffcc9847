# The speaker database file: a fixed header (magic, format version, CRC-32, length) and a
# protobuf payload (proto/speaker_db.proto), written to a temporary file and renamed into place.
set(SPEAKER_DB_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated/sigtrack/speaker/proto)
file(MAKE_DIRECTORY ${SPEAKER_DB_PROTO_OUT})
add_custom_command(
  OUTPUT ${SPEAKER_DB_PROTO_OUT}/speaker_db.pb.cc ${SPEAKER_DB_PROTO_OUT}/speaker_db.pb.h
  COMMAND protobuf::protoc --cpp_out=${SPEAKER_DB_PROTO_OUT}
          -I ${CMAKE_CURRENT_SOURCE_DIR}/proto ${CMAKE_CURRENT_SOURCE_DIR}/proto/speaker_db.proto
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/proto/speaker_db.proto protobuf::protoc
  COMMENT "protoc speaker_db.proto"
  VERBATIM)
add_library(sigtrack_speaker_db_proto STATIC ${SPEAKER_DB_PROTO_OUT}/speaker_db.pb.cc)
target_include_directories(sigtrack_speaker_db_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(sigtrack_speaker_db_proto PUBLIC protobuf::libprotobuf)
set_target_properties(sigtrack_speaker_db_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

sigtrack_add_module_part(speaker models SOURCES src/speaker_database.cpp
  DEPS sigtrack::speaker_gmm
  PRIVATE_DEPS sigtrack_speaker_db_proto Boost::headers)
