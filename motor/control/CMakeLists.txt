# The position controller on the potentiometer reading: trapezoidal profile, PID with anti-windup
# and feed-forward, dead-band, yaw limits, watchdog, sensor checks; the command gate; the config.
sigtrack_add_module_part(motor control
  SOURCES src/profile.cpp src/controller.cpp src/command_gate.cpp src/control_config.cpp
    src/velocity_estimator.cpp
  DEPS sigtrack::config sigtrack::clock)
