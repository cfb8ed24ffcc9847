sigtrack_add_test(test_pubsub SOURCES test_pubsub.cpp DEPS sigtrack::transport)
sigtrack_add_test(test_wire_faults SOURCES test_wire_faults.cpp DEPS sigtrack::transport)
sigtrack_add_test(test_peer_queue SOURCES test_peer_queue.cpp DEPS sigtrack::transport)
target_include_directories(test_peer_queue PRIVATE ${PROJECT_SOURCE_DIR}/common/src/transport)
