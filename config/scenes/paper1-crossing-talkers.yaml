# Paper 1, section 5: "crossing of moving talkers", one of the other benchmarks. The paper gives
# no details: every number but the room's (paper 1 §5.1) is ours. Two people talk while they walk
# across each other in front of SIG, so their directions cross: an auditory stream must not jump
# from one talker to the other at the crossing (F0 tells them apart; paper 1 §6 notes that the
# system may instead judge that they approach and recede, which speaker IDs would resolve).
#
#   0..4 s      A stands at 25° (1.2 m), B at -25° (2.0 m); both in view (SIG looks ahead, 0°).
#   4..14 s     A walks to -25°, B to 25°, on parallel lines 0.7 m apart: they cross straight ahead
#               at 9 s (A nearer, in front of B), so the azimuth order swaps.
#   14..20 s    both stand at their new places.
#   speech      A 1.0..8.5 s and 9.0..18.0 s, B 2.0..10.0 s and 10.5..19.0 s: both talk through
#               the crossing (overlapping speech from 2 to 18 s but for the breaths).
#
# Material held out from enrolment (sim/README.md): ORL images 6..10; voice files that start
# after the first 5 minutes of their voice in enrolment order (demo-congrats.wav starts at
# ~448 s for fr_CA_f_June, demo-instruct.wav at ~441 s for it_IT_m_Carlo).
# A has June's voice (a woman), B Carlo's (a man): their F0s are far apart.
duration_s: 20
seed: 2011

room:
  size_m: [3.0, 3.0, 2.0]   # paper 1 §5.1: about 3 m wide and long, 2 m high
  rt60_s: 0.1               # paper 1 §5.1
  noise_level_db: 30        # paper 1 §5.1: 30 dBA on average

robot:
  position_m: [0.4, 1.5]    # guess: near one wall, looking into the room (+x)
  head_height_m: 1.2        # guess: SIG's head on its upper-torso body
  yaw_limits_deg: [-90, 90] # guess
  initial_yaw_deg: 0
  head:
    model: kemar
    sphere_radius_m: 0.09
  mics:                     # body frame, head centre at the origin (guess for SIG's layout)
    left_ear: [0.0, 0.09, 0.0]
    right_ear: [0.0, -0.09, 0.0]
    inner_left: [-0.04, 0.05, -0.02]
    inner_right: [-0.04, -0.05, -0.02]
  camera:
    width_px: 640
    height_px: 480
    hfov_deg: 60            # guess: the papers give no field of view
    fps: 30                 # paper 1, 2.2: vision at 30 Hz
  stereo:
    baseline_m: 0.12        # guess: eye spacing of the head

people:
  - name: mr_a
    face_images:
      - $SIG_DATA_DIR/data/orl_faces/s8/6.pgm
      - $SIG_DATA_DIR/data/orl_faces/s8/7.pgm
      - $SIG_DATA_DIR/data/orl_faces/s8/8.pgm
      - $SIG_DATA_DIR/data/orl_faces/s8/9.pgm
      - $SIG_DATA_DIR/data/orl_faces/s8/10.pgm
    voice:
      - /usr/share/asterisk/sounds/fr_CA_f_June/demo-congrats.wav
    face_width_m: 0.15
    f0_hz: 210              # typical for a woman's voice
    trajectory:
      - {t_s: 0.0, x_m: 1.490, y_m: 2.007}    # 25°, 1.2 m
      - {t_s: 4.0, x_m: 1.490, y_m: 2.007}
      - {t_s: 14.0, x_m: 1.490, y_m: 0.993}    # -25°, 1.2 m
    speaking:
      - {start_s: 1.0, end_s: 8.5}
      - {start_s: 9.0, end_s: 18.0}
    looking_away: []
    arm_out: []

  - name: mr_b
    face_images:
      - $SIG_DATA_DIR/data/orl_faces/s21/6.pgm
      - $SIG_DATA_DIR/data/orl_faces/s21/7.pgm
      - $SIG_DATA_DIR/data/orl_faces/s21/8.pgm
      - $SIG_DATA_DIR/data/orl_faces/s21/9.pgm
      - $SIG_DATA_DIR/data/orl_faces/s21/10.pgm
    voice:
      - /usr/share/asterisk/sounds/it_IT_m_Carlo/demo-instruct.wav
    face_width_m: 0.16
    f0_hz: 110              # typical for a man's voice
    trajectory:
      - {t_s: 0.0, x_m: 2.210, y_m: 0.655}    # -25°, 2.0 m
      - {t_s: 4.0, x_m: 2.210, y_m: 0.655}
      - {t_s: 14.0, x_m: 2.210, y_m: 2.345}    # 25°, 2.0 m
    speaking:
      - {start_s: 2.0, end_s: 10.0}
      - {start_s: 10.5, end_s: 19.0}
    looking_away: []
    arm_out: []

body_yaw: []                # SIG looks straight ahead: both stay in view

occluders: []
