# sig-scene as a program: whole-output determinism, event-level settings, the tests' render cache.
sigtrack_add_test(test_sim_tools
  SOURCES test_render_determinism.cpp test_sig_scene_events.cpp test_scene_cache.cpp
  DEPS sigtrack::sim_scene sigtrack::eventlog OpenSSL::Crypto Boost::boost Threads::Threads
  LABELS integration TIMEOUT 120)
add_dependencies(test_sim_tools sig-scene)
