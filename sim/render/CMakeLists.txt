# Rendering a whole scene's sensors from its parts (audio today; camera and stereo to come).
sigtrack_add_module_part(sim render SOURCES scene_audio.cpp
  DEPS sigtrack::sim_scene sigtrack::sim_truth sigtrack::sim_audio)
