# Deployment on three hosts, as in paper 1 (Section 3): "three Linux nodes ... the first node for
# Audition, the second for Vision, and the third for the rest", connected by TCP/IP (paper 2 uses
# Gigabit Ethernet). Adapted to paper 2's eight modules:
#   sig-audition (192.168.10.11): sound, speaker   (the microphones: one ALSA device, shared
#                                                   through dsnoop)
#   sig-vision   (192.168.10.12): face, stereo     (the cameras)
#   sig-core     (192.168.10.10): association, attention, motor, viewer, bag
# The addresses are examples: put your hosts' names or addresses here. Start each node on its own
# host with the same file: a node listens on its own entry's port.

# The association host is the time base (DESIGN.md, "Time").
time_master: association

# A secret shared by all hosts: the same file on each, readable by the sigtrack user only, e.g.
#   openssl rand -base64 32 | sudo tee /etc/sigtrack/sigtrack.key >/dev/null
#   sudo chmod 600 /etc/sigtrack/sigtrack.key
# (see sigtrack.key.example), or `key_env: SIGTRACK_KEY` with the key in the environment.
auth:
  key_file: /etc/sigtrack/sigtrack.key

transport:
  max_frame_bytes: 1048576
  max_queue_frames: 256
  max_queue_bytes: 8388608
  heartbeat_interval_ms: 500
  heartbeat_timeout_ms: 2000
  reconnect_min_ms: 100
  reconnect_max_ms: 5000

clock_sync:
  interval_ms: 1000
  window_samples: 8

nodes:
  sound:       {host: 192.168.10.11, port: 7101, subscribes: [motor]}
  speaker:     {host: 192.168.10.11, port: 7103, subscribes: []}
  face:        {host: 192.168.10.12, port: 7102, subscribes: []}
  stereo:      {host: 192.168.10.12, port: 7104, subscribes: []}
  association: {host: 192.168.10.10, port: 7105, subscribes: [sound, face, speaker, stereo, motor]}
  attention:   {host: 192.168.10.10, port: 7106, subscribes: [association, motor]}
  motor:       {host: 192.168.10.10, port: 7107, subscribes: [attention]}
  viewer:
    host: 192.168.10.10
    port: 7108
    subscribes: [sound, face, speaker, stereo, association, attention, motor]
  bag:
    host: 192.168.10.10
    port: 7109
    subscribes: [sound, face, speaker, stereo, association, attention, motor]
