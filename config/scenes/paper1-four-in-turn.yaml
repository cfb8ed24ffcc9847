# Paper 1, section 5: "alternative talking of four speakers", one of the other benchmarks. The
# paper gives no details: every number but the room's (paper 1 §5.1) is ours. Four people stand
# round SIG and talk in turn, never two at once, with half a second of silence between turns;
# SIG turns to each talker half a second after they start (open-loop attention), so at most two
# of them are in view at a time.
#
#   where       E at -50° (1.4 m), F at -15° (1.6 m), G at 20° (1.6 m), H at 55° (1.4 m).
#   round 1     E 1.0..4.0 s, F 4.5..7.5 s, G 8.0..11.0 s, H 11.5..14.5 s.
#   round 2     G 15.0..17.0 s, E 17.5..19.5 s, H 20.0..22.0 s, F 22.5..24.5 s (another order,
#               with jumps across the room: H after E is a 105° turn).
#
# Material held out from enrolment (sim/README.md): ORL images 6..10; voice files that start
# after the first 5 minutes of their voice in enrolment order (demo-moreinfo.wav starts at
# ~566 s for en_US_f_Allison and ~559 s for ru_RU_f_IvrvoiceRU, dir-intro-fn.wav at ~671 s for
# it_IT_m_Carlo and ~723 s for fr_CA_f_June).
# Four distinct voices: the four packaged voices (asterisk-core-sounds-{en,it,fr,ru}-wav).
duration_s: 26
seed: 2014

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
  - name: ms_e
    face_images:
      - $SIG_DATA_DIR/data/orl_faces/s2/6.pgm
      - $SIG_DATA_DIR/data/orl_faces/s2/7.pgm
      - $SIG_DATA_DIR/data/orl_faces/s2/8.pgm
      - $SIG_DATA_DIR/data/orl_faces/s2/9.pgm
      - $SIG_DATA_DIR/data/orl_faces/s2/10.pgm
    voice:
      - /usr/share/asterisk/sounds/en_US_f_Allison/demo-moreinfo.wav
    face_width_m: 0.15
    f0_hz: 200
    trajectory:
      - {t_s: 0.0, x_m: 1.300, y_m: 0.428}    # -50°, 1.4 m
    speaking:
      - {start_s: 1.0, end_s: 4.0}
      - {start_s: 17.5, end_s: 19.5}
    looking_away: []
    arm_out: []

  - name: mr_f
    face_images:
      - $SIG_DATA_DIR/data/orl_faces/s14/6.pgm
      - $SIG_DATA_DIR/data/orl_faces/s14/7.pgm
      - $SIG_DATA_DIR/data/orl_faces/s14/8.pgm
      - $SIG_DATA_DIR/data/orl_faces/s14/9.pgm
      - $SIG_DATA_DIR/data/orl_faces/s14/10.pgm
    voice:
      - /usr/share/asterisk/sounds/it_IT_m_Carlo/dir-intro-fn.wav
    face_width_m: 0.15
    f0_hz: 110
    trajectory:
      - {t_s: 0.0, x_m: 1.945, y_m: 1.086}    # -15°, 1.6 m
    speaking:
      - {start_s: 4.5, end_s: 7.5}
      - {start_s: 22.5, end_s: 24.5}
    looking_away: []
    arm_out: []

  - name: ms_g
    face_images:
      - $SIG_DATA_DIR/data/orl_faces/s33/6.pgm
      - $SIG_DATA_DIR/data/orl_faces/s33/7.pgm
      - $SIG_DATA_DIR/data/orl_faces/s33/8.pgm
      - $SIG_DATA_DIR/data/orl_faces/s33/9.pgm
      - $SIG_DATA_DIR/data/orl_faces/s33/10.pgm
    voice:
      - /usr/share/asterisk/sounds/fr_CA_f_June/dir-intro-fn.wav
    face_width_m: 0.15
    f0_hz: 210
    trajectory:
      - {t_s: 0.0, x_m: 1.904, y_m: 2.047}    # 20°, 1.6 m
    speaking:
      - {start_s: 8.0, end_s: 11.0}
      - {start_s: 15.0, end_s: 17.0}
    looking_away: []
    arm_out: []

  - name: ms_h
    face_images:
      - $SIG_DATA_DIR/data/orl_faces/s38/6.pgm
      - $SIG_DATA_DIR/data/orl_faces/s38/7.pgm
      - $SIG_DATA_DIR/data/orl_faces/s38/8.pgm
      - $SIG_DATA_DIR/data/orl_faces/s38/9.pgm
      - $SIG_DATA_DIR/data/orl_faces/s38/10.pgm
    voice:
      - /usr/share/asterisk/sounds/ru_RU_f_IvrvoiceRU/demo-moreinfo.wav
    face_width_m: 0.15
    f0_hz: 220
    trajectory:
      - {t_s: 0.0, x_m: 1.203, y_m: 2.647}    # 55°, 1.4 m
    speaking:
      - {start_s: 11.5, end_s: 14.5}
      - {start_s: 20.0, end_s: 22.0}
    looking_away: []
    arm_out: []

body_yaw:                   # to each talker 0.5 s after they start, a 1 s turn (guess)
  - {t_s: 0.0, yaw_deg: 0}
  - {t_s: 1.5, yaw_deg: 0}
  - {t_s: 2.5, yaw_deg: -50}    # E
  - {t_s: 5.0, yaw_deg: -50}
  - {t_s: 6.0, yaw_deg: -15}    # F
  - {t_s: 8.5, yaw_deg: -15}
  - {t_s: 9.5, yaw_deg: 20}     # G
  - {t_s: 12.0, yaw_deg: 20}
  - {t_s: 13.0, yaw_deg: 55}    # H
  - {t_s: 15.5, yaw_deg: 55}
  - {t_s: 16.5, yaw_deg: 20}    # G
  - {t_s: 18.0, yaw_deg: 20}
  - {t_s: 19.0, yaw_deg: -50}   # E
  - {t_s: 20.5, yaw_deg: -50}
  - {t_s: 21.5, yaw_deg: 55}    # H
  - {t_s: 23.0, yaw_deg: 55}
  - {t_s: 24.0, yaw_deg: -15}   # F
  - {t_s: 26.0, yaw_deg: -15}

occluders: []
