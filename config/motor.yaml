# sig-motor: turns the body towards the focus of attention and reports its direction
# (paper 1, 3 and 4; paper 2, Table 2). Numbers from the papers cite their place.
node:
  name: motor
  cycle_ms: 100                # both papers: a motor event every 100 ms
  status_interval_ms: 1000     # ours
  deployment: deployment.yaml

motor:
  # The only node whose commands are obeyed (DESIGN.md, "Wire format and transport"); it must be
  # in this node's `subscribes` list in the deployment file.
  command_from: attention
