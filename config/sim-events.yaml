# The simulator's event level (sig-scene render → events.siglog): sensor events drawn straight
# from a scene's ground truth with noise, misses and false alarms, one simulated node per sensor.
# These are the defaults; a scene file may override any of them in its own `events:` section
# (same keys), and `sig-scene render --config FILE` (an `events:` section) or
# `--events.sound.miss_probability 0.2` override both. Unknown keys and bad values are errors
# naming the file, line and key. The papers give cycles but hardly any accuracies: "ours" marks
# our choices. (sigtrack/sim/event_noise.hpp holds the same numbers as struct defaults.)
events:
  # Names in the face and speaker databases besides the scene's people (the rest of the enrolled
  # population), so that 5-best lists are full and a wrong best name exists.
  extra_enrolled_names: [guest1, guest2, guest3, guest4]

  sound:                        # sig-sound's harmonic groups with their direction
    enabled: true
    cycle_ms: 30                # paper 2, Table 2 (paper 1: 40 ms)
    delay_ms: 30                # ours: about one cycle of processing
    # Gaussian error of the direction (body frame). Paper 2 §3.5 sets the sound→stream gate to
    # ±10° "by the accuracy of auditory epipolar geometry": a 5° σ keeps ~95 % inside it.
    azimuth_sigma_deg: 5.0
    candidate_step_deg: 5.0     # paper 1 §4.1: candidates every 5° in ±90°
    candidate_max_deg: 90.0
    n_best: 20                  # DESIGN.md: 20-best directions per harmonic group
    belief_width_deg: 10.0      # ours: Gaussian fall-off of the belief around the direction
    f0_jitter_rel: 0.01         # ours: per-event F0 jitter, far inside the 0.06 tolerance
    peak_min_hz: 90             # paper 1 §4.1: peaks 90 Hz – 3 kHz
    peak_max_hz: 3000
    max_harmonics: 12           # ours
    power_at_1m_db: 60.0        # ours: the fundamental at 1 m; −20·log10(d), −3 dB per harmonic
    miss_probability: 0.1       # ours: a frame whose group is not extracted
    # ours, as sig-sound does on real voices (about half of a talker's frames in the closed-loop
    # runs): a second group of the frame at the voice's direction, F0 of no harmonic relation
    split_group_probability: 0.5
    split_power_drop_db: 6
    false_alarm_per_s: 0.5      # ours: groups from noise or reverberation
    false_alarm_f0_min_hz: 100  # ours: their F0 is uniform in this range
    false_alarm_f0_max_hz: 300
    motor_noise_velocity_deg_s: 1.0   # events while the body turns faster get motor_noise

  face:                         # sig-face: face boxes with 5-best names
    enabled: true
    cycle_ms: 150               # paper 2, Table 2 (paper 1: 200 ms)
    delay_ms: 100               # ours
    distance_rel_sigma: 0.1     # ours: distance from a ~50 px face's size
    azimuth_sigma_deg: 1.0      # ours: direction from its centre (a pixel or two)
    elevation_sigma_deg: 1.0
    miss_probability: 0.05      # ours: a visible face not found
    p_correct: 0.9              # ours: the true name is the best one
    n_best: 5                   # paper 1 §4.2
    box_aspect: 1.2173913043478262   # ORL images are 92 × 112 px: height / width = 112 / 92

  speaker:                      # sig-speaker: 5-best speaker names, one speaker at a time
    enabled: true
    cycle_ms: 200               # paper 2, Table 2
    delay_ms: 50                # ours
    p_correct: 0.8              # ours
    miss_probability: 0.05      # ours
    n_best: 5                   # paper 2 §3.3

  stereo:                       # sig-stereo: bodies from the disparity map
    enabled: true
    cycle_ms: 50                # paper 2, Table 2
    delay_ms: 50                # ours
    distance_rel_sigma: 0.03    # ours: paper 2 calls stereo the most accurate location
    azimuth_sigma_deg: 0.5      # ours
    elevation_sigma_deg: 1.0    # ours
    miss_probability: 0.02      # ours
    body_width_m: 0.45          # ours: the torso (paper 2 §3.4 extracts the torso, not the arm)

  motor:                        # sig-motor's state: the body yaw
    enabled: true
    cycle_ms: 100               # paper 2, Table 2
    delay_ms: 10                # ours: reading the potentiometer and sending
    yaw_sigma_deg: 0.0          # ours: the potentiometer reads the truth
