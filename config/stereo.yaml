# sig-stereo: lengthwise objects (people) from a disparity map (paper 2, 3.4).
# Numbers from the papers cite their place; the others say they are ours, and why.
node:
  name: stereo
  cycle_ms: 50                 # paper 2, Table 2: a stereo vision event every 50 ms
  status_interval_ms: 1000     # ours
  deployment: deployment.yaml

stereo:
  # D_l(i) = Median_j D(i, j): each column of the disparity map reduced to its median (Eq. 9),
  # then segments of similar disparity in that 1-D map are the bodies, localised by epipolar
  # geometry at their centre of gravity.
  column_statistic: median
  localise_at: centre_of_gravity
