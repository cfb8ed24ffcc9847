# Tests of audition/localization: the paper's equations on hand-made inputs, the head models
# (limits of the rigid sphere, SOFA and calibration tables) and localization accuracy with
# crossed head models (never a model on the data it was built from).
sigtrack_add_test(test_audition_localization_equations SOURCES test_equations.cpp
  DEPS sigtrack::audition_localization LABELS unit TIMEOUT 60)
sigtrack_add_test(test_audition_localization_head_models SOURCES test_head_models.cpp
  DEPS sigtrack::audition_localization LABELS unit TIMEOUT 60)
sigtrack_add_test(test_audition_localization_accuracy SOURCES test_accuracy.cpp
  DEPS sigtrack::audition_localization sigtrack::sim_audio LABELS unit TIMEOUT 120)
sigtrack_add_test(test_audition_localization_config SOURCES test_config.cpp
  DEPS sigtrack::audition_localization LABELS unit TIMEOUT 60)
sigtrack_add_test(test_audition_localization_direction_clusters SOURCES test_direction_clusters.cpp
  DEPS sigtrack::audition_localization LABELS unit TIMEOUT 60)
