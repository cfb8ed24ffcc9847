# Paper 1, section 5: "moving talkers without seeing any talkers", one of the other benchmarks:
# tracking by audition alone. The paper gives no details: every number but the room's (paper 1
# §5.1) is ours. SIG stands in the middle of the room; two people walk round it, one on its left,
# one on its right and behind it, always more than 55° off its nose. SIG's body may turn only
# ±10° here (yaw_limits_deg), so with the camera's ±30° the view never reaches past ±40°: nobody
# is ever in view, in the open-loop truth and in a closed-loop run whatever the motor does.
# Behind the ears' axis a two-microphone array hears a talker at its front image (front-back
# confusion), so the talkers' azimuths cross ±90°.
#
#   A (left)    60° at 0 s, 105° at 4 s, 150° at 8 s (behind), back to 105° at 12 s, 60° at
#               16..20 s; 1.1 m away. Talks 1.0..6.0, 10.0..14.0, 17.0..20.0 s.
#   B (right)   -70° at 0 s, -125° at 5 s, -160° at 10 s, -125° at 15 s, -90° at 20 s; 1.1 m.
#               Talks 4.0..9.0, 12.0..16.0, 18.0..19.5 s: the two overlap 4..6, 12..14, 18..19.5 s.
#
# Material held out from enrolment (sim/README.md): ORL images 6..10; voice files that start
# after the first 5 minutes of their voice in enrolment order (demo-congrats.wav starts at
# ~438 s for ru_RU_f_IvrvoiceRU, demo-instruct.wav at ~492 s for en_US_f_Allison).
duration_s: 20
seed: 2012

room:
  size_m: [3.0, 3.0, 2.0]   # paper 1 §5.1: about 3 m wide and long, 2 m high
  rt60_s: 0.1               # paper 1 §5.1
  noise_level_db: 30        # paper 1 §5.1: 30 dBA on average

robot:
  position_m: [1.5, 1.5]    # the middle of the room
  head_height_m: 1.2        # guess: SIG's head on its upper-torso body
  yaw_limits_deg: [-10, 10] # so that the view never reaches the talkers
  initial_yaw_deg: 0
  head:
    model: sphere           # not the KEMAR data a localizer may be built from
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
  - name: ms_c
    face_images:
      - $SIG_DATA_DIR/data/orl_faces/s26/6.pgm
      - $SIG_DATA_DIR/data/orl_faces/s26/7.pgm
      - $SIG_DATA_DIR/data/orl_faces/s26/8.pgm
      - $SIG_DATA_DIR/data/orl_faces/s26/9.pgm
      - $SIG_DATA_DIR/data/orl_faces/s26/10.pgm
    voice:
      - /usr/share/asterisk/sounds/ru_RU_f_IvrvoiceRU/demo-congrats.wav
    face_width_m: 0.15
    f0_hz: 220              # typical for a woman's voice
    trajectory:
      - {t_s: 0.0, x_m: 2.050, y_m: 2.453}    # 60°
      - {t_s: 4.0, x_m: 1.215, y_m: 2.563}    # 105°
      - {t_s: 8.0, x_m: 0.547, y_m: 2.050}    # 150°
      - {t_s: 12.0, x_m: 1.215, y_m: 2.563}    # 105°
      - {t_s: 16.0, x_m: 2.050, y_m: 2.453}    # 60°
    speaking:
      - {start_s: 1.0, end_s: 6.0}
      - {start_s: 10.0, end_s: 14.0}
      - {start_s: 17.0, end_s: 20.0}
    looking_away: []
    arm_out: []

  - name: ms_d
    face_images:
      - $SIG_DATA_DIR/data/orl_faces/s30/6.pgm
      - $SIG_DATA_DIR/data/orl_faces/s30/7.pgm
      - $SIG_DATA_DIR/data/orl_faces/s30/8.pgm
      - $SIG_DATA_DIR/data/orl_faces/s30/9.pgm
      - $SIG_DATA_DIR/data/orl_faces/s30/10.pgm
    voice:
      - /usr/share/asterisk/sounds/en_US_f_Allison/demo-instruct.wav
    face_width_m: 0.16
    f0_hz: 200
    trajectory:
      - {t_s: 0.0, x_m: 1.876, y_m: 0.466}    # -70°
      - {t_s: 5.0, x_m: 0.869, y_m: 0.599}    # -125°
      - {t_s: 10.0, x_m: 0.466, y_m: 1.124}    # -160°
      - {t_s: 15.0, x_m: 0.869, y_m: 0.599}    # -125°
      - {t_s: 20.0, x_m: 1.500, y_m: 0.400}    # -90°
    speaking:
      - {start_s: 4.0, end_s: 9.0}
      - {start_s: 12.0, end_s: 16.0}
      - {start_s: 18.0, end_s: 19.5}
    looking_away: []
    arm_out: []

body_yaw: []                # SIG stays at 0°

occluders: []
