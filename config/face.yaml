# sig-face: multiple face detection, localisation and identification (paper 1, 4.2; paper 2, 3.2).
# Numbers from the papers cite their place; the others say they are ours, and why.
# Any key can be overridden on the command line: sig-face --face.detection.min_face_width_px 24
node:
  name: face
  cycle_ms: 150                # paper 2, Table 2: a face event every 150 ms (paper 1: vision 200 ms);
                               # 0 = every frame
  status_interval_ms: 1000     # ours
  deployment: deployment.yaml

face:
  frame_rate_hz: 30            # paper 1, 2.2: "The frame rate of vision is 30 Hz" (image folders
                               # are played at it)
  # "a list of 5-best Face ID (Name) with its reliability and position" per face (paper 1, 4.2).
  n_best_ids: 5
  # Enrolment from still images: padded by this share of their smaller side (edge pixels
  # repeated) before detection, so a face filling a portrait is not cut by the border (ours: the
  # cascade finds 362 of the 400 ORL images unpadded, all 400 padded).
  still_padding: 0.2
  # OpenCV's worker threads for detection (ours: 1, the node shares the machine with the others
  # and the speed figures are for one core; 0 = OpenCV's default, all cores).
  opencv_threads: 1
  # What a live camera (camera:N, v4l2:/dev/videoN) is asked for (VideoCapture properties; the
  # driver grants its nearest mode, the log's input line tells which). ~ = the device's current
  # mode. 640x480: the size every figure here is for (ours); 30 fps: paper 1, 2.2.
  capture:
    width_px: 640
    height_px: 480
    fps: 30

  detection:
    # The paper combines skin-colour extraction, correlation-based matching and multiple-scale
    # images (Hidai et al. 2000). Ours: YuNet (a small CNN, cv::FaceDetectorYN) when its model is
    # there, else OpenCV's Viola-Jones cascade. auto | yunet | cascade.
    detector: auto
    yunet:
      model: $SIG_DATA_DIR/models/yunet_320.onnx   # DATA.md; $SIG_DATA_DIR defaults to ../shared
      input_size_px: 320       # the ONNX's fixed input (DATA.md)
      # Its scores are not probabilities (faces score 1-3); the simulator's textured walls make
      # false faces up to 0.82, faces at 3 m score 0.86-1.5 (measured): ours.
      score_threshold: 0.9
      nms_iou: 0.3
      top_k: 50
      # Full-resolution tiles for faces smaller than this (paper: "multiple scale images"): a
      # face 25 px wide at 3 m is 12 px when 640x480 is scaled to 320, too small for YuNet.
      # false: one pass only (about 6x faster, faces beyond about 2.3 m are missed).
      small_face_tiles: true
      # tiles: all six tiles every frame (7 inferences, ~9 fps on one core); tracked_mosaic: one
      # more inference a frame, a 2x2 mosaic of 160 px full-resolution windows, one on each
      # small face of the last frame, the others scanning the frame in turn (all tiles on a
      # stream's first frame). Ours, see vision/README.md. tracked_mosaic is the default: about
      # 3.7x faster than tiles (bench_face, same load), the same faces/frame there, and on the
      # simulated walk (test_vision_sig_face) 258/260 visible frontal faces at 0.5-3 m, 0 false
      # (tiles: 260/260). Its cost: a far face that appears is found within 8-15 frames (the
      # scan); a still (reset()) gets all the tiles. Neither reaches 30 fps on one core.
      small_face_strategy: tracked_mosaic
      small_face_max_px: 64
      # Tiles see bits of textures and of large faces at full resolution (ours: on simulator
      # video, small faces in tiles score 1.6-3, the false ones at most 0.95).
      small_face_score_threshold: 1.2
    cascade:                   # Debian opencv-data (scripts/setup.sh)
      file: /usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml
      scale_factor: 1.1        # OpenCV's defaults
      min_neighbors: 4
      eye_row: 0.38            # where the eyes sit in its box (ours, from the ORL images)
      eye_left_col: 0.30
      eye_right_col: 0.70
    min_face_width_px: 16      # smaller boxes are discarded (ours: about 3.5 m for a 16 cm face
                               # through a 60 deg lens at 640 px)
    min_aspect: 0.9            # box height / width of a face (ours; rejects half faces)
    max_aspect: 1.7
    max_faces: 10
    # The paper's skin-colour extraction, as a check on colour frames: the share of a box's pixels
    # in the YCrCb skin range of Chai & Ngan (1999). Off: the simulator's faces are grey images
    # and a CNN detector does not need it; turn it on for a colour camera in a busy room.
    skin_check:
      enabled: false
      min_fraction: 0.25
      cr: [133, 173]
      cb: [77, 127]

  localization:
    # pinhole (ours): the box centre's ray through the camera and depth from the face's size;
    # paper_eq4: paper 2 Eq. (4) as printed (r = C1/w, theta = asin((x - X/2)/(C2 r)), ...).
    model: pinhole
    intrinsics_file: ~         # OpenCV calibration (camera_matrix, distortion_coefficients,
                               # image_width, image_height); ~ = uncalibrated: hfov_deg below
    hfov_deg: 60               # guess (the papers give no field of view; the bundled scenes use 60)
    # Distance r = C1/w (paper), C1 = f x the size a face box spans. box_height (ours): YuNet's
    # box height varies half as much as its width between frames.
    face_size_from: box_height
    # YuNet's box height is 1.0-1.07 x the width of an ORL image (measured on ORL images 1-5),
    # and the bundled scenes paste ORL images 0.15-0.16 m wide: 0.16 m. On real adult faces the
    # box is taller (about 0.18 m): measure it for a real camera.
    nominal_face_size_m: 0.16
    paper_eq4:
      c1_px_m: ~               # ~ = f x nominal_face_size_m
      c2_px_per_m: ~           # ~ = f / reference_distance_m
      reference_distance_m: 1.5  # ours: Eq. (4) ties the angles to r; it matches the pinhole here

  identification:
    # Aligned crops (ours): eyes put at fixed places by a similarity transform, then histogram
    # equalisation. The numbers were chosen by cross-validation on ORL images 1-5 only (3 to
    # train, 2 to test); images 6-10 are the held-out test.
    crop:
      width_px: 46
      height_px: 56
      eye_distance: 0.36       # of the crop width
      eye_row: 0.42            # of the crop height
      equalize_histogram: true
    # Each enrolled crop is also learnt rotated by +-8 deg and scaled by 1 +- 0.08 about the eyes
    # (ours, by the same cross-validation: 88.75 -> 93.75 % rank-1): the within-class scatter then
    # holds the alignment errors the detector makes.
    virtual_samples:
      rotation_deg: 8
      scale: 0.08
    # Online LDA (paper: Hiraoka et al. 2000; ours: incremental PCA then LDA, online_lda.hpp).
    online_lda:
      max_pca_components: 100  # Fisherfaces keeps N - C; the cap bounds an update's cost
      max_basis_vectors: 160   # the basis is compressed to the components beyond this
      # Floor of the within-class variance along a discriminant axis, as a share of its total
      # (ours). Cross-validation inside images 1-5 ties at 91.25 % for 0.02-0.3 once the virtual
      # samples are on; the smallest is kept.
      min_within_class_fraction: 0.02
    # L of Eq. (4)/(5): paper: "L, the number of registered faces"; discriminant_dimensions (ours):
    # C - 1, what a chi-square of d^2 in a C - 1 dimensional whitened space has.
    degrees_of_freedom: registered_faces
    # Calibration of d (ours, face_identifier.hpp): each new photo of a known person is first
    # identified, before it is learnt; d^2 is divided by the median of those distances over
    # chi-square's (estimated from 5 photos a person, the spread along the discriminant axes is
    # too small, and P_v would be tiny for everybody).
    calibration:
      enabled: true
      window: 200              # the last 200 photos
    # A face matches nobody (unknown) when its best P_v is below unknown_below_p_v, or when its
    # best distance exceeds unknown_above_distance_ratio x its second best (Lowe's ratio test).
    # Both ours, chosen by cross-validation inside ORL images 1-5 (30 people enrolled, 10 others
    # as strangers).
    unknown_below_p_v: 0.001
    unknown_above_distance_ratio: 0.85

  database:
    path: ~                    # --db PATH; relative paths are relative to this file
    poll_interval_ms: 1000     # the node reloads the file this often when it changed (ours)
