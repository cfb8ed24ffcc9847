# sig-stereo: lengthwise objects (people) from a disparity map (paper 2, 3.4).
# Numbers from the papers cite their place; the others say they are ours, and why.
# Any key can be overridden on the command line: sig-stereo --stereo.disparity.algorithm sgbm
node:
  name: stereo
  cycle_ms: 50                 # paper 2, Table 2: a stereo vision event every 50 ms
  status_interval_ms: 1000     # ours
  deployment: deployment.yaml

# Where the pairs come from (`--input` on the command line wins over source.input).
source:
  # input: pair:left.avi,right.avi   # or pair:LEFT_DIR,RIGHT_DIR, sim:scenes/x.yaml
  fps: 0                       # 0: the recording's own rate (image folders: 10/s, sources' default)

stereo:
  # D_l(i) = Median_j D(i, j): each column of the disparity map reduced to its median (Eq. 9),
  # then segments of similar disparity in that 1-D map are the bodies, localised by epipolar
  # geometry at their centre of gravity.
  column_statistic: median     # paper 2, Eq. (9); `mean` only to show why the median (an arm)
  localise_at: centre_of_gravity   # paper 2; `segment_centre` = the middle of the run

  rig:
    # A file written by `sig-stereo calibrate` (chessboard or affine), relative to this file.
    # Without one: the ideal rig below, with the paper's affine alignment of the right image
    # (identity = none). For sim: inputs the scene's own cameras are used.
    # calibration_file: rig.yaml
    hfov_deg: 60               # ours, the bundled scenes' guess (the papers give no optics)
    baseline_m: 0.12           # ours, the bundled scenes' guess (eye spacing of SIG's head)
    affine_right: [1, 0, 0, 0, 1, 0]   # paper 2: "calibrated by affine transformation in advance"
    body_origin: midpoint      # ours: the body frame sits between the cameras (the head centre)

  # DM_2D (Eq. 8) by area correlation. Paper 2: "intensity based area-correlation" computed with
  # running sums [7], which is StereoBM; sgbm is OpenCV's semi-global matcher (slower, denser).
  disparity:
    algorithm: bm
    min_disparity_px: 0
    num_disparities: 96        # ours: f·B/d with f = 554 px, B = 0.12 m reaches 0.7 m (64: 1.04 m)
    bm_block_size_px: 11       # ours: small enough that a 5 cm gap between two people survives
    sgbm_block_size_px: 5      # ours: SGBM's smoothing fills a 5 cm gap with larger blocks
    uniqueness_ratio_percent: 10   # ours (OpenCV's samples use 5..15)
    speckle_window_px: 100     # ours (OpenCV's samples): blobs under 100 px are dropped
    speckle_range_px: 2        # ours (OpenCV's samples)
    disp12_max_diff_px: 1      # ours: left-right check, drops occlusion shadows
    prefilter_cap: 31          # OpenCV's default
    bm_texture_threshold: 10   # OpenCV's default
    sgbm_p1_per_pixel: 8       # OpenCV's samples: P1 = 8 · channels · block²
    sgbm_p2_per_pixel: 32      # OpenCV's samples: P2 = 32 · channels · block²
    sgbm_mode: sgbm            # sgbm (5 paths), sgbm_3way, hh (8 paths, slow)
    min_texture_sigma: 2.0     # ours: grey levels; flatter blocks are masked (any match is a guess)

  columns:
    min_valid_fraction: 0.25   # ours: a column needs a quarter of its pixels valid for D_l(i)

  # "segmentation of a region with similar disparity in DM_1D" (paper 2). Ours: similar =
  # within max(similar_px, similar_fraction · d) of the run's mean (6 % of d is 6 % of depth),
  # runs may bridge max_gap_px columns without a value. A step is max(edge_step_px,
  # edge_step_fraction · d) between a run's last edge_probe_px values and the next ones beyond it;
  # a run stands out when it steps down (to something farther) at one end at least, and at the
  # other end too or meets the border, a blank stretch or something nearer hiding it, never a
  # smooth continuation (a wall's piece cut off by the border or by people is behind all of them).
  segments:
    similar_px: 1.0
    similar_fraction: 0.06
    max_gap_px: 4
    edge_step_px: 2.0
    edge_step_fraction: 0.12
    edge_probe_px: 3

  # What counts as a lengthwise object (ours: the paper gives a minimum width but no number).
  objects:
    min_width_m: 0.2           # a torso seen from the side is still ~20 cm
    max_width_m: 1.2           # wider is a wall or furniture, not a person
    min_width_px: 8
    min_distance_m: 0.5
    max_distance_m: 4.0        # ours: beyond, 1 px of disparity is > 10 % of the distance

  # `sig-stereo calibrate` (cv::stereoCalibrate, cv::stereoRectify).
  calibration:
    board_inner_corners: [9, 6]   # OpenCV's sample boards (opencv-doc left*.jpg/right*.jpg)
    square_size_m: 0.025       # ours: set it to your board's square
    rectify_alpha: 0           # stereoRectify: 0 = only valid pixels, 1 = every source pixel
    subpixel_window_px: 11     # OpenCV's stereo_calib sample
    rational_model: false      # k1..k6 (OpenCV's sample) or the 5-coefficient model
    affine:                    # `calibrate --affine` (the paper's alignment from any textured pair)
      max_features: 2000
      min_matches: 30
      ransac_threshold_px: 1.0
