# sig-speaker: speaker identification with one GMM per enrolled speaker (paper 2, 3.3).
# Numbers from the papers cite their place; the others say they are ours, and why.
# Any key can be overridden on the command line: sig-speaker --speaker.identification.window_ms 1000
node:
  name: speaker
  cycle_ms: 200                # paper 2, Table 2: a speaker event every 200 ms
  status_interval_ms: 1000     # ours
  deployment: deployment.yaml

# Where the sound comes from (`--input` on the command line wins over source.input). On the robot
# sig-sound and sig-speaker read the same microphones through ALSA dsnoop
# (config/alsa/asoundrc-dsnoop; speaker/README.md).
source:
  # input: alsa:sigtrack_mics:CARD=1   # or file:x.wav (any rate, resampled), sim:scene.yaml
  capture:                     # live ALSA capture only (common/include/sigtrack/sources/capture_config.hpp)
    sample_bits: 16            # both papers: 16-bit; dsnoop must deliver what sig-sound asks for too
    channel_map: [0, 1]        # the ears (their mean is what the speaker models hear)
    period_frames: 480         # ours: 10 ms periods (as sig-sound, so one dsnoop slave serves both)
    buffer_frames: 9600        # ours: 200 ms of slack before an overrun
    read_timeout_ms: 1000      # ours: a silent device stops the node with an error, not a hang

speaker:
  sample_rate_hz: 48000        # the same microphones as sig-sound (paper 2, 3.1: 48 KHz); resampled
  # M Gaussians of the background model, and so of every MAP-adapted speaker model (paper 2,
  # Eq. 7). The paper leaves M open; 64 is ours, measured on the bundled voices (speaker/README.md:
  # 32 loses ~1 % at 1 s, 128 gains nothing at twice the cost).
  gmm_components: 64
  # "a list of 5-best speakers with reliability factor"; one speaker at a time ("Speaker does not
  # support simultaneous speeches").
  n_best_speakers: 5

  # MFCC front end (speaker/features/include/sigtrack/speaker/mfcc.hpp). The paper's engine (Juno)
  # is not described; these are the usual GMM speaker-recognition features (Reynolds, Quatieri &
  # Dunn 2000: mel cepstra of 20 ms frames every 10 ms, deltas, channel normalisation).
  features:
    # Ours: the bundled enrolment voices are telephone speech (8 kHz), so models and live audio
    # use 0-4 kHz alike. For enrolment from wide-band microphones 16000 (and max_hz ~7600) is better.
    sample_rate_hz: 8000
    frame_ms: 25               # ours (usual: 20-30 ms)
    hop_ms: 10                 # ours (usual)
    preemphasis: 0.97          # ours (usual)
    mel_filters: 24            # ours (usual for 4 kHz of bandwidth)
    min_hz: 100                # ours: below the lowest F0 harmonics that matter
    max_hz: 3800               # ours: just under Nyquist of 8 kHz
    cepstra: 19                # c1..c19 (Reynolds 2000 uses 19); c0 (loudness) left out
    delta_window: 2            # ours: regression over +-2 frames (Furui 1986)
    # Cepstral mean and variance normalisation (none | mean | mean_variance) over the last
    # normalisation_window_ms of voiced speech of the stream (enrolment: all of a talker's
    # material; 0 = each decision window / each recording by itself). Ours, measured: CMN over the
    # 1-2 s window itself strips the talker (87 % at 1 s instead of 97 %); over 30 s it removes
    # the channel (head, room, microphone) and CMVN also undoes the shrinking of the cepstra by
    # noise (speaker/README.md has the figures).
    normalisation: mean_variance
    normalisation_window_ms: 30000
    log_floor: 1.0e-10         # ours: mel energies below this are taken as this before the log
    # Noise robustness options, off by default (measured no better overall; speaker/README.md):
    dynamic_range_db: 0        # > 0: floor each frame's log mel energies this far below its peak
    noise_subtraction:         # mel-domain spectral subtraction, noise by minimum statistics
      window_ms: 0             # > 0 turns it on (Martin 2001: 1500)
      smoothing: 0.85
      bias: 1.5
      over_subtraction: 2.0    # Berouti et al. 1979
      spectral_floor: 0.05

  # Voice activity detection on 10 ms frames (speaker/vad/include/sigtrack/speaker/vad.hpp).
  vad:
    # energy (our rule: above an adaptive floor, with hangover) | webrtc (WebRTC's detector from
    # libwebrtc-audio-processing). Ours, measured: equal accuracy on the voices and in the room,
    # but WebRTC finds no speech at all at the levels of a robot's capture (the simulator's
    # scenes put a talker at 1 m near -55 dBFS), so energy.
    method: energy
    webrtc_likelihood: very_low  # webrtc only (ours): its most aggressive mode keeps noise out best
    min_level_dbfs: -85        # ours: quieter frames are never speech (16-bit converters hiss at ~-100;
                               # the simulator puts a talker at 1 m near -55 dBFS, as a real capture)
    energy_threshold_db: 10    # energy only (ours): speech is this far above the floor
    floor_rise_db_per_s: 3     # energy only (ours): how fast the floor may rise
    hangover_ms: 150           # energy only (ours): speech continues this long after a frame

  # The universal background model, trained by EM (`sig-speaker train-ubm`).
  background_model:
    em_iterations: 20          # ours: at most, at the full size (converges in ~10 on the voices)
    split_iterations: 4        # ours: after each binary split
    tolerance: 1.0e-4          # ours: stop when a frame's mean log-likelihood gains less (nats)
    variance_floor: 0.01       # ours: variances >= 1 % of the data's (Reynolds 2000 floors them)
    split_offset: 0.2          # ours: split means +-0.2 standard deviations
    max_frames: 20000          # ours: EM on at most 200 s of frames, taken evenly (seconds, not minutes)

  # Speaker models by MAP adaptation of the background model's means (`sig-speaker enroll`).
  enrolment:
    relevance_factor: 16       # Reynolds 2000, Eq. (14): r = 16
    min_speech_s: 30           # ours: less voiced speech than this is refused
    # Multi-condition training (ours): the background model and every speaker also learn from
    # `copies` copies of their material in simulated rooms: convolved with a synthetic room
    # impulse response (unit direct sound + Gaussian tail decaying 60 dB over the RT60) and with
    # white noise added. A condition is drawn uniformly from these ranges for every condition_s
    # of audio (and normalised as one stream), so models see many rooms, not one. The ranges are
    # ordinary rooms (RT60 0.2-0.8 s), talkers from near to beyond the critical distance
    # (direct-to-reverberant -6..+6 dB) and noisy to quiet places (5-20 dB SNR).
    # Measured (speaker/README.md): 1 copy takes the simulated room from 86.8 % to 93.9 % at 2 s
    # and costs ~1 % at 1 s on clean speech; 2 copies gain nothing more and cost more clean.
    augmentation:
      copies: 1                # 0 turns it off
      share: 1.0               # of the recordings each copy covers (evenly)
      condition_s: 30
      rt60_s: [0.2, 0.8]
      direct_to_reverberant_db: [-6, 6]
      snr_db: [5, 20]

  # Decisions (speaker/pipeline/include/sigtrack/speaker/identifier.hpp).
  identification:
    window_ms: 2000            # ours: the last 2 s of voiced speech (issue 6 tests 1 s and 2 s)
    min_voiced_ms: 500         # ours: no decision on less voiced speech
    reset_after_silence_ms: 1000  # ours: after a pause this long the window starts afresh
    top_c: 5                   # Reynolds 2000: score each speaker on the 5 best UBM components
    # Open set: below this mean per-frame log-likelihood ratio against the background model the
    # talker is "unknown". Ours, from the leave-one-voice-out test (tests/speaker/pipeline).
    unknown_llr_threshold: 0.2
    # Reliability = softmax of this x the summed frame LLRs (frames overlap and are correlated,
    # so the raw sum is far too sure). Ours.
    posterior_scale: 0.1
