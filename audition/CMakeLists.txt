# audition/: the Audition module, sig-sound (issue 4; paper 1 §4.1, paper 2 §3.1).
# Each part is a static library sigtrack_audition_<part> (alias sigtrack::audition_<part>) with
# its headers under audition/<part>/include/sigtrack/audition/; sigtrack::audition is all of them.
#   core          the types the parts hand each other (header only)
#   spectrum      STFT, spectral peaks, the adaptive noise floor
#   harmonics     harmonic grouping, F0 tracks, separation by inverse FFT
#   localization  head models, IPD/IID beliefs, Dempster-Shafer, GCC-PHAT baseline
#   pipeline      frames in, sound events out (with motor-noise handling)
#   app           the sig-sound executable

sigtrack_add_module(audition PARTS spectrum harmonics localization pipeline)
