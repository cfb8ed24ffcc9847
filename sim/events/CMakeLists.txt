# Event level: sensor events drawn straight from the ground truth (noise, misses, false alarms).
sigtrack_add_module_part(sim events SOURCES events.cpp
  DEPS sigtrack::sim_scene sigtrack::sim_truth sigtrack::proto sigtrack::clock
  PRIVATE_DEPS sigtrack::eventlog sigtrack::geometry)
