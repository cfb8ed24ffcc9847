# sig-viewer: the radar chart and the scrolling stream chart (paper 1, 3 and Fig. 5).
# The papers give the viewer no numbers (Fig. 5 shows screen shots only); everything here is
# ours and says why. Colours are "#rrggbb".
node:
  name: viewer
  cycle_ms: 100                # ours: redraw on association's 100 ms sync grid
  status_interval_ms: 1000     # ours
  deployment: deployment.yaml

viewer:
  # "the radar and scrolling windows": sound directions and the camera's view field on a radar,
  # streams over time in a stream chart.
  charts: [radar, stream]

  colours:
    background: '#ffffff'
    grid: '#c8c8c8'
    text: '#141414'
    camera_field: '#e1f0ff'    # Fig. 5: "a wide-light sector" = the camera's view field
    stereo_field: '#cde1fa'    # stereo's field, drawn only when narrower than the camera's
    sound_sector: '#3c3c3c'    # Fig. 5: "a narrow-dark sector" = a sound source direction
    sound_event: '#969696'     # a raw sound event (before association makes it a stream)
    sound: '#c82828'           # stream kinds: lines in the stream chart, marks on the radar
    face: '#1e78dc'
    speaker: '#963cc8'
    stereo: '#14a050'
    association: '#f08c00'
    body: '#000000'
    focus: '#e60078'
    alive: '#1eaa3c'
    dead: '#d21e1e'

  radar:
    size_px: 480
    margin_px: 28              # room for the direction labels outside the rim
    range_m: 3.0               # ours: a room; paper 2's speakers stand 1-2 m from SIG
    ring_step_m: 0.5
    camera_fov_deg: 60         # = face.yaml camera.hfov_deg (the bundled scenes' guess)
    stereo_fov_deg: 60         # = stereo.yaml hfov_deg
    sound_sector_deg: 6        # ours: about the localization error of IPD+IID near the front
    sound_event_hold_ms: 500   # a raw event stays as long as association's keep-alive (500 ms)
    visual_hold_ms: 500
    no_distance_fraction: 0.9  # streams without a distance (sound) are marked at 0.9 x rim
    mark_radius_px: 7
    association_ring_px: 13
    focus_ring_px: 19
    body_line_px: 3
    focus_line_px: 3
    font_scale: 0.45

  stream:
    width_px: 720
    height_px: 480             # = radar.size_px, side by side
    history_ms: 40000          # ours: the length of paper 1's benchmark scenario (40 s)
    azimuth_min_deg: -180      # world frame: a speaker may be anywhere around the robot
    azimuth_max_deg: 180
    azimuth_grid_deg: 45
    time_grid_ms: 5000
    gap_ms: 600                # association's keep-alive (500 ms) plus a sync cycle
    stream_line_px: 1          # Fig. 5: "a thin line indicates auditory or visual stream"
    association_line_px: 5     # "a thick line indicates an associated stream"
    body_line_px: 2
    focus_dot_px: 2
    focus_mark_ms: 400         # one focus dot per 400 ms: the stream line under it stays visible
    margin_left_px: 44
    margin_bottom_px: 22
    font_scale: 0.4

  status:
    height_px: 150             # a title row, a header row and up to 7 nodes
    row_height_px: 16
    node_timeout_ms: 3000      # 3 status periods without news: "down"
    font_scale: 0.4

output:
  redraw_hz: 10                # live: window and video at association's 100 ms sync grid
  video_fps: 10                # offline: one frame per 100 ms of log time (plays in real time)
  video_fourcc: mp4v           # .mp4: MPEG-4 part 2, written by Debian 12's OpenCV 4.6 + FFmpeg
  fallback_fourcc: MJPG        # .avi, when the first choice has no encoder in this build
  png_every_ms: 0              # live: 0 = PNGs only on SIGUSR1 and at the end
  window_title: sig-viewer
  headless_video: sig-viewer.avi   # live with no DISPLAY and no --video: this file (cwd)
  progress_every_s: 10         # offline: a progress line per 10 s of log time
