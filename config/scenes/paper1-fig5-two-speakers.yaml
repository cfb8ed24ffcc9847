# Paper 1, section 5 and Figs. 5-8: the 40 s benchmark with two speakers, Mr. A and Mr. B.
# What the paper says: focus of attention changes twice (t1, t8); an occlusion makes a gap in A's
# visual stream from t4 to t5 (t5 = 11 s); from t6 to t7 nobody can be seen (the camera's limited
# field of view) and attention goes to an auditory stream at t6; two auditory streams from t3 to
# 23 s and from t9 to t10; A moves and SIG tracks him by turning its body from 11 s to 17 s; up to
# 26 s the two speakers are apart, after that they are close and in the same camera view. The room
# is paper 1's section 5.1: about 3 m x 3 m x 2 m, RT60 0.1 s, 30 dBA.
# The paper gives no positions and only some times: every other number is ours ("guess").
#
#   0 s         A stands at 10° (1.8 m) in front of SIG, in view; B sits at 70° (1.3 m), out of
#               the 60° view (the camera sees ±30° of the body's direction).
#   t1  ~2 s    A has been talking since 1.0 s: his sound and face streams associate; attention.
#   t3  4.0 s   B starts talking out of sight: two auditory streams from here to 23 s.
#   t4  ~7.5 s  A walks to the right (7..12 s, to -30°) and passes behind a partition between him
#               and SIG (the 1.5 m screen of section 5.1, here 0.5 m wide, 1.8 m high).
#   t5  ~11 s   A comes out from behind the partition: the visual gap t4..t5 ends.
#   11..16 s    A walks on to -85° (1.2 m); SIG turns from 0° to -45° after him, but A walks out
#               of the view at ~15 s (paper: directions are poor 11..17 s, moving talker + motor).
#   t6  19.5 s  A's associated stream has lacked its visual part for over 3 s (nobody is in
#               view from ~14.8 s): attention goes to B's auditory stream and SIG turns towards B
#               (19.5..21.5 s, -45° -> 55°).
#   t7  ~21.2 s B comes into view, ending the spell without anybody in sight; t8 (~22 s): B's
#               streams associate and get attention.
#   22..26 s    A walks round the partition over to B (ends at 45°, 1.4 m, 0.6 m from B), both
#               stop talking at 23 s.
#   26..40 s    the two are close, both in the camera's view (SIG at 55°): B talks 26.5..30 s,
#               both talk t9 = 30 s .. t10 = 36 s, A alone 36.5..40 s; A looks away 33.0..33.8 s
#               (paper 1 §4.3: "a person ... looks away for a moment").
#
# Material held out from enrolment (sim/README.md): ORL images 6..10; voice files that start
# after the first 5 minutes of their voice in enrolment order (demo-congrats.wav starts at
# ~386 s for it_IT_m_Carlo and ~431 s for en_US_f_Allison). A has Carlo's voice (a man),
# B Allison's (a woman: the packaged voices hold only one man).
duration_s: 40
seed: 2005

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
      - $SIG_DATA_DIR/data/orl_faces/s3/6.pgm
      - $SIG_DATA_DIR/data/orl_faces/s3/7.pgm
      - $SIG_DATA_DIR/data/orl_faces/s3/8.pgm
      - $SIG_DATA_DIR/data/orl_faces/s3/9.pgm
      - $SIG_DATA_DIR/data/orl_faces/s3/10.pgm
    voice:
      - /usr/share/asterisk/sounds/it_IT_m_Carlo/demo-congrats.wav
      - /usr/share/asterisk/sounds/it_IT_m_Carlo/demo-echotest.wav
    face_width_m: 0.15
    f0_hz: 110              # typical for a man's voice
    trajectory:             # world azimuth, distance from SIG in the comments
      - {t_s: 0.0, x_m: 2.173, y_m: 1.813}    # 10°, 1.8 m
      - {t_s: 7.0, x_m: 2.173, y_m: 1.813}
      - {t_s: 12.0, x_m: 1.959, y_m: 0.600}   # -30°, 1.8 m (behind the partition ~7.5..11 s)
      - {t_s: 16.0, x_m: 0.505, y_m: 0.305}   # -85°, 1.2 m (out of view from ~15 s)
      - {t_s: 22.0, x_m: 0.505, y_m: 0.305}
      - {t_s: 24.0, x_m: 1.900, y_m: 1.200}   # round the far side of the partition
      - {t_s: 26.0, x_m: 1.390, y_m: 2.490}   # 45°, 1.4 m: next to B
    speaking:               # t1 .. 23 s with short breaths (guess), then t9 .. the end
      - {start_s: 1.0, end_s: 4.6}
      - {start_s: 5.0, end_s: 9.0}
      - {start_s: 9.4, end_s: 14.0}
      - {start_s: 14.4, end_s: 18.5}
      - {start_s: 18.9, end_s: 23.0}
      - {start_s: 30.0, end_s: 36.0}
      - {start_s: 36.5, end_s: 40.0}
    looking_away:
      - {start_s: 33.0, end_s: 33.8}
    arm_out: []

  - name: mr_b
    face_images:
      - $SIG_DATA_DIR/data/orl_faces/s17/6.pgm
      - $SIG_DATA_DIR/data/orl_faces/s17/7.pgm
      - $SIG_DATA_DIR/data/orl_faces/s17/8.pgm
      - $SIG_DATA_DIR/data/orl_faces/s17/9.pgm
      - $SIG_DATA_DIR/data/orl_faces/s17/10.pgm
    voice:
      - /usr/share/asterisk/sounds/en_US_f_Allison/demo-congrats.wav
      - /usr/share/asterisk/sounds/en_US_f_Allison/demo-echotest.wav
    face_width_m: 0.16
    f0_hz: 200
    trajectory:
      - {t_s: 0.0, x_m: 0.845, y_m: 2.722}    # 70°, 1.3 m, all the time
    speaking:               # t3 .. 23 s with breaths, then 26.5 s .. t10
      - {start_s: 4.0, end_s: 8.0}
      - {start_s: 8.4, end_s: 12.5}
      - {start_s: 12.9, end_s: 17.0}
      - {start_s: 17.4, end_s: 23.0}
      - {start_s: 26.5, end_s: 36.0}
    looking_away: []
    arm_out: []

body_yaw:                   # open-loop attention (Fig. 6's shape): on A, after A, to B, on B
  - {t_s: 0.0, yaw_deg: 0}
  - {t_s: 11.0, yaw_deg: 0}
  - {t_s: 16.0, yaw_deg: -45}   # tracking A as he walks right
  - {t_s: 19.5, yaw_deg: -45}   # t6: to B's voice
  - {t_s: 21.5, yaw_deg: 55}
  - {t_s: 40.0, yaw_deg: 55}

occluders:                  # the partition A walks behind (t4..t5)
  - {kind: box, center_m: [1.39, 1.36], size_m: [0.05, 0.5], height_m: 1.8}
