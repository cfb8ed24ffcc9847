# Frames, head, camera and stereo models shared by the simulator and the nodes (pure functions).
sigtrack_add_area(geometry SOURCES geometry.cpp)
