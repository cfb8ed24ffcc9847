# The simulated body: a DC gear motor driving SIG's body yaw, and its potentiometer through an ADC.
sigtrack_add_module_part(motor plant SOURCES src/dc_motor.cpp src/plant_config.cpp
  DEPS sigtrack::config)
