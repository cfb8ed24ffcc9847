# sig-viewer: the radar chart and the scrolling stream chart (paper 1, 3 and Fig. 5).
# The papers give the viewer no numbers; everything here is ours and says why.
node:
  name: viewer
  cycle_ms: 100                # ours: redraw on association's 100 ms sync grid
  status_interval_ms: 1000     # ours
  deployment: deployment.yaml

viewer:
  # "the radar and scrolling windows": sound directions and the camera's view field on a radar,
  # streams over time in a stream chart.
  charts: [radar, stream]
  stream_history_ms: 40000     # ours: the length of paper 1's benchmark scenario (40 s)
