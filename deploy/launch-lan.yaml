# Launch file: the papers' three-host layout (config/deployment-lan.yaml), started from any one
# machine (typically sig-core) over ssh:
#   sig-launch --launch deploy/launch-lan.yaml plan
#   sig-launch --launch deploy/launch-lan.yaml up
# Every node runs on the host its deployment entry names; the ssh client of each one is
# supervised here like a local node (restart with back-off, logs in the run folder). Stopping
# closes the ssh channel: the remote side stops its node (SIGTERM, then SIGKILL after
# stop_timeout_ms), see launch/remote/include/sigtrack/launch/node_command.hpp.
#
# On each host: the sigtrack package installed (`cpack -G DEB`, then apt install ./sigtrack_*.deb)
# or a build tree (set bin_dir to its bin/ and config_dir to its source config/); the same
# deployment file and secret key at the paths below; the launching user's ssh key in the
# sigtrack user's ~/.ssh/authorized_keys (BatchMode: ssh never asks for a password).
# For a robot that boots into the system without a launcher, see deploy/systemd/.

deployment: ../config/deployment-lan.yaml

supervisor:
  restart: on-failure
  restart_initial_ms: 500
  restart_factor: 2.0
  restart_max_ms: 30000
  max_restarts: 10
  stable_after_ms: 60000
  stop_timeout_ms: 5000
  status_interval_ms: 10000
  no_restart_exit_codes: [2]

# `address` is the host as the deployment file writes it. ServerAlive: a dead link is noticed in
# about 15 s, ssh exits 255 and the supervisor reconnects with back-off.
hosts:
  - address: 192.168.10.11                       # sig-audition: sound, speaker
    ssh: sigtrack@192.168.10.11
    ssh_options: [-o, BatchMode=yes, -o, ConnectTimeout=5, -o, ServerAliveInterval=5,
                  -o, ServerAliveCountMax=3]
    bin_dir: /usr/bin
    config_dir: /usr/share/sigtrack/config
    deployment: /etc/sigtrack/deployment-lan.yaml
  - address: 192.168.10.12                       # sig-vision: face, stereo
    ssh: sigtrack@192.168.10.12
    ssh_options: [-o, BatchMode=yes, -o, ConnectTimeout=5, -o, ServerAliveInterval=5,
                  -o, ServerAliveCountMax=3]
    bin_dir: /usr/bin
    config_dir: /usr/share/sigtrack/config
    deployment: /etc/sigtrack/deployment-lan.yaml
  - address: 192.168.10.10                       # sig-core: the rest
    ssh: sigtrack@192.168.10.10                  # or `local: true` when launching from sig-core
    ssh_options: [-o, BatchMode=yes, -o, ConnectTimeout=5, -o, ServerAliveInterval=5,
                  -o, ServerAliveCountMax=3]
    bin_dir: /usr/bin
    config_dir: /usr/share/sigtrack/config
    deployment: /etc/sigtrack/deployment-lan.yaml

# The robot's own sensors (config/alsa/asoundrc-dsnoop shares the microphones between sound and
# speaker; ALSA_CONFIG_PATH must name it on sig-audition, e.g. in the sigtrack user's
# ~/.asoundrc). The bag recorder of the deployment is not started here (sig-bag record is a tool).
nodes:
  sound:       {args: [--input, "alsa:sigtrack_mics:CARD=0"]}
  speaker:     {args: [--input, "alsa:sigtrack_mics:CARD=0"]}
  face:        {args: [--input, "v4l2:/dev/video0"]}
  # A live stereo pair of cameras: see sig-stereo --help for the input your pair needs.
  stereo:      {args: [--input, "pair:v4l2:/dev/video1,v4l2:/dev/video2"]}
  association: {}
  attention:   {}
  motor:       {}
  viewer:      {enable: false}                   # the window needs a display on sig-core
