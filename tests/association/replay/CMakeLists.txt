# Replays of the simulator's event-level logs (sig-scene render, cached) scored against the truth.
sigtrack_add_test(test_association_replay SOURCES test_replay_scenes.cpp
  DEPS sigtrack::association_engine sigtrack::sim_score sigtrack::sim_truth sigtrack::eventlog
       OpenSSL::Crypto Boost::boost
  LABELS integration TIMEOUT 300)
add_dependencies(test_association_replay sig-scene)
