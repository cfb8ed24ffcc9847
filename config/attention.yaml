# sig-attention: focus-of-attention control (paper 1, 4.4; paper 2, 3.6).
# Numbers from the papers cite their place; the others say they are ours, and why.
node:
  name: attention
  cycle_ms: 100                # ours: the papers give no cycle; association's 100 ms sync grid
  status_interval_ms: 1000     # ours
  deployment: deployment.yaml

attention:
  # "An auditory stream has the highest priority, an associated stream has the second priority,
  # and a visual stream has the third priority."
  priority: [sound, associated, visual]
  # Rule 3: when a side of the focused association stream is gone "for a particular time, say
  # 3 seconds, the focus of attention may change".
  focus_hold_ms: 3000
  # Rule 4: "In turning the body ... focus of attention keeps the same even if a new associated
  # stream is generated."
  keep_focus_while_turning: true
