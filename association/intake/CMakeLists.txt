# Short-term memory with the processing delay, and the body yaw at an event's capture time.
sigtrack_add_module_part(association intake
  SOURCES src/body_yaw.cpp src/event_intake.cpp
  DEPS sigtrack::proto)
