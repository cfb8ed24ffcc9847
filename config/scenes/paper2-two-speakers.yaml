# Paper 2, section 4 (Fig. 5-9): two speakers, Mr. A and Mr. B, about 20 s; SIG turns to each.
# The paper gives the order of events t1..t10 but no times, positions or room: every number here
# is ours and marked "guess" where the text does not pin it down. The body yaw key-frames are the
# open-loop version of what SIG's attention should do (the truth for "where the robot looks"); a
# closed-loop run takes the yaw from the motor instead.
#
#   t1  ~1.0 s  A starts talking out of SIG's visual field; SIG turns towards the sound.
#   t2  ~2 s    (speaker stream on A associated with the sound stream: nothing in the scene)
#   t3  ~3.5 s  A walks in front of SIG and comes into sight (he starts walking at 3.0 s).
#   t4, t5      (face and stereo streams associated, then all streams on A: nothing in the scene)
#   t6  10.0 s  B starts talking out of sight while A still talks (simultaneous speech t6..t8);
#               SIG turns to B from 10.5 s.
#   t7  ~11.3 s A leaves the view as SIG turns away from him.
#   t8  ~12.1 s B comes into sight; he pauses his speech 12.8..15.0 s ("pauses to speak for a while").
#   t9, t10     (face / stereo / sound / speaker streams on B associated: nothing in the scene)
#
# Fig. 7's face-stream fragments at 3.5, 6 and 9 s ("bad lighting and a person looking away") are
# encoded as A looking away; the first is moved to 3.9 s so that A is in sight before it (guess).
#
# Material held out from enrolment: faces are ORL images 6..10 of a subject (1..5 are reserved
# for face enrolment). Voices: the speaker database enrols on the first 5 minutes of a voice's
# files, taken in byte order of their paths relative to the voice folder (recursively), so
# scenes only use files that start after 300 s in that order (demo-abouttotry.wav starts at
# ~373 s for it_IT_m_Carlo and ~416 s for en_US_f_Allison).
# Mr. A's voice is Carlo's (Italian, male); Mr. B's is Allison's (English, female): the packaged
# voices hold no second man, so B has a woman's voice; only the voices' difference matters here.
duration_s: 20
seed: 2001

room:
  size_m: [6.0, 5.0, 2.7]   # guess: a small lab
  rt60_s: 0.4               # guess: a furnished room
  noise_level_db: 35        # guess: quiet lab with fans

robot:
  position_m: [1.0, 2.5]    # near one wall, looking into the room (+x)
  head_height_m: 1.2        # guess: SIG's head on a table-top body
  yaw_limits_deg: [-60, 60] # guess; limited so that A at 100° stays out of sight at first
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
      - $SIG_DATA_DIR/data/orl_faces/s5/6.pgm
      - $SIG_DATA_DIR/data/orl_faces/s5/7.pgm
      - $SIG_DATA_DIR/data/orl_faces/s5/8.pgm
      - $SIG_DATA_DIR/data/orl_faces/s5/9.pgm
      - $SIG_DATA_DIR/data/orl_faces/s5/10.pgm
    voice:
      - /usr/share/asterisk/sounds/it_IT_m_Carlo/demo-abouttotry.wav
      - /usr/share/asterisk/sounds/it_IT_m_Carlo/demo-moreinfo.wav
    face_width_m: 0.15
    f0_hz: 110              # typical for a man's voice; the renderer measures the real one
    trajectory:             # world azimuth from the robot: 100° (out of reach), then 40°, then 30°
      - {t_s: 0.0, x_m: 0.653, y_m: 4.470}    # 100°, 2.0 m
      - {t_s: 3.0, x_m: 0.653, y_m: 4.470}
      - {t_s: 6.0, x_m: 2.379, y_m: 3.657}    # 40°, 1.8 m
      - {t_s: 10.0, x_m: 2.559, y_m: 3.400}   # 30°, 1.8 m
    speaking:               # t1: from 1.0 s, with short breaths (guess), until after t8's turn
      - {start_s: 1.0, end_s: 4.5}
      - {start_s: 4.9, end_s: 8.4}
      - {start_s: 8.8, end_s: 13.0}
    looking_away:           # Fig. 7's fragments
      - {start_s: 3.9, end_s: 4.2}
      - {start_s: 5.8, end_s: 6.2}
      - {start_s: 8.8, end_s: 9.2}
    arm_out: []

  - name: mr_b
    face_images:
      - $SIG_DATA_DIR/data/orl_faces/s12/6.pgm
      - $SIG_DATA_DIR/data/orl_faces/s12/7.pgm
      - $SIG_DATA_DIR/data/orl_faces/s12/8.pgm
      - $SIG_DATA_DIR/data/orl_faces/s12/9.pgm
      - $SIG_DATA_DIR/data/orl_faces/s12/10.pgm
    voice:
      - /usr/share/asterisk/sounds/en_US_f_Allison/demo-abouttotry.wav
      - /usr/share/asterisk/sounds/en_US_f_Allison/confbridge-mute-extended.wav
    face_width_m: 0.16
    f0_hz: 200
    trajectory:             # -60° (out of sight while SIG looks at A), later drifts to -50°
      - {t_s: 0.0, x_m: 2.100, y_m: 0.595}    # -60°, 2.2 m
      - {t_s: 13.0, x_m: 2.100, y_m: 0.595}
      - {t_s: 16.0, x_m: 2.414, y_m: 0.815}   # -50°, 2.2 m
    speaking:               # t6 at 10.0 s; the pause after t8 (guess: 2.2 s)
      - {start_s: 10.0, end_s: 12.8}
      - {start_s: 15.0, end_s: 19.5}
    looking_away: []
    arm_out: []

body_yaw:                   # open-loop attention: turn to A's voice, track A, turn to B, track B
  - {t_s: 0.0, yaw_deg: 0}
  - {t_s: 1.5, yaw_deg: 0}      # ~0.5 s to react to t1
  - {t_s: 3.0, yaw_deg: 60}     # as far as it goes; A (100°) is still out of the 60° view
  - {t_s: 6.0, yaw_deg: 40}     # following A as he walks in front
  - {t_s: 10.5, yaw_deg: 30}
  - {t_s: 12.5, yaw_deg: -45}   # t6 → t8: turn to B
  - {t_s: 16.0, yaw_deg: -50}   # following B
  - {t_s: 20.0, yaw_deg: -50}

occluders: []
