# Launch file: the eight nodes of config/deployment.yaml on this machine, supervised by
#   sig-launch up                         (this file is the default: deploy/launch-local.yaml)
#   sig-launch plan                       (what would run, with every command line)
#   sig-launch up --only sound,association --run-dir /tmp/run1
# Read by sigtrack::launch (launch/plan/include/sigtrack/launch/launch_plan.hpp). Unknown keys,
# wrong types and nodes the deployment does not have stop sig-launch with file:line:key.

# Who listens where and subscribes to whom. Relative to this file.
deployment: ../config/deployment.yaml

# The local supervisor (sig-launch up). The numbers are ours (the papers start their modules by
# hand): a crashed node comes back after 0.5 s, then 1, 2, 4 ... s, at most 30 s apart; after 10
# failed restarts in a row it is left down; a minute of running resets the count.
supervisor:
  restart: on-failure            # never | on-failure | always
  restart_initial_ms: 500
  restart_factor: 2.0
  restart_max_ms: 30000
  max_restarts: 10
  stable_after_ms: 60000
  stop_timeout_ms: 5000          # SIGTERM, then SIGKILL after this long
  status_interval_ms: 10000      # a status line in launch.log
  no_restart_exit_codes: [2]     # 2 = a configuration error (node_main.hpp): fix the file first

# No `hosts:`: every node's host is 127.0.0.1, which is this machine. The programs come from the
# folder of sig-launch itself (the build tree's bin/ or /usr/bin of the package).

# Which nodes to start and with which arguments (after --deployment FILE --name NODE, which
# sig-launch always passes). ${CONFIG_DIR}: the config folder the nodes read (the source tree's
# config/, or /usr/share/sigtrack/config when installed). The sensors play the bundled paper-2
# scene in closed loop (the simulated head turns as the motor node drives it); for the robot's
# own microphones and cameras use e.g. --input alsa:sigtrack_mics / --input v4l2:/dev/video0.
# Names: face and speaker start without a database here, so every face and voice is "unknown".
# To have them named, add --db with the databases of the people (sig-face / sig-speaker enroll,
# or those scripts/demo.sh makes for the bundled scene, out/cache/paper2-two-speakers/faces.db
# and speakers.db in the checkout: e.g. [..., --db, "${LAUNCH_DIR}/../out/cache/...", ...]).
nodes:
  sound:       {args: [--input, "sim:${CONFIG_DIR}/scenes/paper2-two-speakers.yaml"]}
  face:        {args: [--input, "sim:${CONFIG_DIR}/scenes/paper2-two-speakers.yaml"]}
  speaker:     {args: [--input, "sim:${CONFIG_DIR}/scenes/paper2-two-speakers.yaml"]}
  stereo:      {args: [--input, "sim:${CONFIG_DIR}/scenes/paper2-two-speakers.yaml"]}
  association: {}
  attention:   {}
  motor:       {}
  viewer:      {}
