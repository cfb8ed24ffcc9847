sigtrack_add_test(test_wire SOURCES test_frame.cpp test_messages.cpp DEPS sigtrack::wire)
