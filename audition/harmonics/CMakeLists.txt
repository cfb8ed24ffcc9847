# audition/harmonics: harmonic grouping, F0 tracks with their interaural evidence, the voiced
# gate, and separation by inverse FFT of each group's peaks (issue 4, steps 3-4).
sigtrack_add_module_part(audition harmonics
  SOURCES src/harmonics.cpp src/multi_f0.cpp src/f0_tracks.cpp src/separation.cpp src/harmonics_config.cpp
  DEPS sigtrack::audition_spectrum sigtrack::config)
