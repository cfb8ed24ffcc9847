# Frame codec and the message-type registry.
sigtrack_add_area(wire SOURCES frame.cpp messages.cpp DEPS sigtrack::proto)
