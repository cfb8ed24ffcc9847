# The Speaker module's algorithm: config, speech features of a recording, enrolment (background
# model, MAP-adapted speakers), identification (5-best with reliability, or unknown) and the
# streaming pipeline, audio blocks in and speaker events out every cycle.
sigtrack_add_module_part(speaker pipeline
  SOURCES src/speaker_config.cpp src/speech_features.cpp src/enrolment.cpp src/identifier.cpp
          src/speaker_pipeline.cpp
  DEPS sigtrack::speaker_vad sigtrack::speaker_features sigtrack::speaker_gmm
       sigtrack::speaker_models sigtrack::sources sigtrack::config sigtrack::proto
  PRIVATE_DEPS fmt::fmt)
