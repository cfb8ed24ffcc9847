# speaker/: the Speaker module, sig-speaker (issue 6; paper 2 §3.3).
# Each part is a static library sigtrack_speaker_<part> (alias sigtrack::speaker_<part>) with its
# headers under speaker/<part>/include/sigtrack/speaker/; sigtrack::speaker is all of them.
#   core      the types the parts hand each other (header only: the feature matrix)
#   vad       voice activity detection (WebRTC's detector, or an energy rule with hangover)
#   features  resampling (libsoxr), MFCC (FFTW: mel filterbank, log, DCT), deltas, CMN
#   gmm       diagonal GMMs: EM training (the UBM), MAP adaptation, likelihood-ratio scoring
#   models    the speaker database file (versioned, checksummed, written atomically)
#   pipeline  the config, enrolment, identification, and audio blocks in -> speaker events out
#   app       the sig-speaker executable

sigtrack_add_module(speaker PARTS vad features gmm models pipeline CORE_DEPS Eigen3::Eigen)
