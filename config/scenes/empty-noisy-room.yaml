# Nobody in the room, loud diffuse background noise and a body that turns now and then (motor
# noise): every sound, face or stereo event a node reports here is a false alarm. Numbers are ours.
duration_s: 20
seed: 404

room:
  size_m: [6.0, 5.0, 2.7]
  rt60_s: 0.6               # a hard-walled room: more diffuse energy
  noise_level_db: 55        # loud fans / air conditioning

robot:
  position_m: [1.0, 2.5]
  head_height_m: 1.2
  yaw_limits_deg: [-60, 60]
  initial_yaw_deg: 0
  head:
    model: sphere           # not the KEMAR data the localizer may be built from
    sphere_radius_m: 0.09
  mics:
    left_ear: [0.0, 0.09, 0.0]
    right_ear: [0.0, -0.09, 0.0]
    inner_left: [-0.04, 0.05, -0.02]
    inner_right: [-0.04, -0.05, -0.02]
  camera:
    width_px: 640
    height_px: 480
    hfov_deg: 60
    fps: 30
  stereo:
    baseline_m: 0.12

people: []

body_yaw:                   # turns so that motor noise is in the recording too
  - {t_s: 0.0, yaw_deg: 0}
  - {t_s: 5.0, yaw_deg: 0}
  - {t_s: 7.0, yaw_deg: 45}
  - {t_s: 12.0, yaw_deg: 45}
  - {t_s: 15.0, yaw_deg: -45}
  - {t_s: 20.0, yaw_deg: -45}

occluders:
  - {kind: box, center_m: [4.0, 1.5], size_m: [0.8, 0.5], height_m: 0.8}   # a table
  - {kind: pole, center_m: [3.0, 3.5], radius_m: 0.05, height_m: 2.0}      # a lamp stand
