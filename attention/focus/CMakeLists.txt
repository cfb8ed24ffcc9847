# Focus-of-attention control: the priorities and paper 1 §4.4 steps 1-4 with hysteresis.
sigtrack_add_module_part(attention focus
  SOURCES src/attention_config.cpp src/focus_controller.cpp
  DEPS sigtrack::config sigtrack::proto sigtrack::clock
  PRIVATE_DEPS sigtrack::geometry fmt::fmt)
