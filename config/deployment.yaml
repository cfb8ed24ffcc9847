# Deployment: every node on this machine (loopback). Read by every sig-* executable and the bag
# tools (sigtrack::config::load_deployment). For the paper's three-host layout see
# deployment-lan.yaml.
#
# Each node listens on host:port and publishes its topics there; a node connects to the nodes it
# `subscribes` to (DESIGN.md, "Wire format and transport"). The picture:
#   association <- sound, face, speaker, stereo, motor     attention <- association, motor
#   motor <- attention      sound <- motor (motor-noise handling)     viewer <- all

# The node whose clock is the shared time base (DESIGN.md, "Time"): the association host, where
# the streams from all sensors are compared.
time_master: association

# Shared key for the HMAC challenge in the hello. dev.key is a PUBLIC development key committed
# with the sources: fine on loopback, worthless on a network. A real deployment points key_file at
# a secret file (see sigtrack.key.example) or uses `key_env: SIGTRACK_KEY`.
# A relative key_file is relative to this file's folder.
auth:
  key_file: dev.key

transport:
  max_frame_bytes: 1048576        # largest payload accepted from a peer (1 MiB; events are small)
  max_queue_frames: 256           # per subscriber; beyond this the oldest frames are dropped
  max_queue_bytes: 8388608        # per subscriber (8 MiB), same rule
  heartbeat_interval_ms: 500
  heartbeat_timeout_ms: 2000      # a peer silent this long is dropped and reconnected
  reconnect_min_ms: 100           # back-off doubles from min to max
  reconnect_max_ms: 5000

clock_sync:
  interval_ms: 50                 # exchanges with the master once synced (20 ms until then); a
                                  # 1 ms error under 0-20 ms jitter needs this rate (clock_sync.hpp)
  window_samples: 1200            # 60 s of exchanges; the lowest-delay ones bound the offset

nodes:
  sound:       {host: 127.0.0.1, port: 7101, subscribes: [motor]}
  face:        {host: 127.0.0.1, port: 7102, subscribes: []}
  speaker:     {host: 127.0.0.1, port: 7103, subscribes: []}
  stereo:      {host: 127.0.0.1, port: 7104, subscribes: []}
  association: {host: 127.0.0.1, port: 7105, subscribes: [sound, face, speaker, stereo, motor]}
  # motor: to know when a turn has ended (paper 1, 4.4 rule 4: keep focus while turning).
  attention:   {host: 127.0.0.1, port: 7106, subscribes: [association, motor]}
  motor:       {host: 127.0.0.1, port: 7107, subscribes: [attention]}
  viewer:
    host: 127.0.0.1
    port: 7108
    subscribes: [sound, face, speaker, stereo, association, attention, motor]
  # The recorder (sig-bag record): not a paper module, a peer like the others.
  bag:
    host: 127.0.0.1
    port: 7109
    subscribes: [sound, face, speaker, stereo, association, attention, motor]
  # The link tester (sig-probe): publishes and receives synthetic events.
  probe:
    host: 127.0.0.1
    port: 7110
    subscribes: []
