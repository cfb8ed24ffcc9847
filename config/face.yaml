# sig-face: multiple face detection, localisation and identification (paper 1, 4.2; paper 2, 3.2).
# Numbers from the papers cite their place; the others say they are ours, and why.
node:
  name: face
  cycle_ms: 150                # paper 2, Table 2: a face event every 150 ms (paper 1: vision 200 ms)
  status_interval_ms: 1000     # ours
  deployment: deployment.yaml

face:
  frame_rate_hz: 30            # paper 1, 2.2: "The frame rate of vision is 30 Hz"
  # "a list of 5-best Face ID (Name) with its reliability and position" per face. The reliability
  # is P_v, the chi-square survival of d^2 with L degrees of freedom, L = the number of registered
  # faces (paper 1, Eq. 4; paper 2, Eq. 5): nothing to set.
  n_best_ids: 5
  # Position r = C1/w, azimuth = asin((x - X/2)/(C2 r)) (paper 2, Eq. 4): C1 and C2 come from the
  # camera's calibration, not from this file.
