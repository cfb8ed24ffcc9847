# Paper 2's two-speaker scenario in closed loop in one process: the simulator's event level, the
# association library, attention, and a first-order plant for the body (the real motor node is
# issue 9's). Built only once the association library exists.
if(TARGET sigtrack_association_engine AND TARGET sigtrack_sim_events)
  sigtrack_add_test(test_attention_paper2_closed_loop SOURCES test_paper2_closed_loop.cpp
    DEPS sigtrack::attention_focus sigtrack::association_engine sigtrack::sim_events
         sigtrack::sim_scene sigtrack::sim_truth sigtrack::config sigtrack::geometry
         sigtrack::wire fmt::fmt
    LABELS integration TIMEOUT 300)
endif()

# Active audition: paper 1's unseen talkers in closed loop, scored against the scene's truth.
if(TARGET sigtrack_association_engine AND TARGET sigtrack_sim_events)
  sigtrack_add_test(test_attention_active_audition SOURCES test_active_audition.cpp
    DEPS sigtrack::attention_focus sigtrack::association_engine sigtrack::sim_events
         sigtrack::sim_scene sigtrack::sim_truth sigtrack::sim_score sigtrack::config
         sigtrack::geometry sigtrack::wire fmt::fmt
    LABELS integration TIMEOUT 300)
endif()
