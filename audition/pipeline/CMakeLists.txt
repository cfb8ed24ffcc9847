# Frames in, sound events out: the front end, the localizer and motor-noise handling wired in
# the order of paper 1 §4.1.
sigtrack_add_module_part(audition pipeline
  SOURCES src/motor_noise_canceller.cpp src/motor_noise_templates.cpp src/audition_pipeline.cpp
  DEPS sigtrack::audition_spectrum sigtrack::audition_harmonics sigtrack::audition_localization
       sigtrack::sources sigtrack::config sigtrack::proto
  PRIVATE_DEPS fmt::fmt)
