#!/usr/bin/env bash
# Installs every Debian 12 package that sigtrack's build, tests and demo need.
# Idempotent: packages already present are skipped; safe to run again.
# Fails with a clear message when a package cannot be installed.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git clang-14 libclang-rt-14-dev clang-format
  # algorithms
  libeigen3-dev libfftw3-dev libopencv-dev libopencv-contrib-dev libboost-math-dev
  libmysofa-dev libsoxr-dev
  # I/O and transport
  libboost-dev libboost-system-dev libasound2-dev alsa-utils libsndfile1-dev libssl-dev
  # serialization, config, command lines, logging
  libprotobuf-dev protobuf-compiler libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev
  nlohmann-json3-dev zlib1g-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # real data used by tests (see ../shared/DATA.md); opencv-data: the face cascades (sig-face)
  opencv-doc opencv-data
  asterisk-core-sounds-en-wav asterisk-core-sounds-it-wav
  # two more voices for paper 1's "four people talking in turn" scene (config/scenes/)
  asterisk-core-sounds-fr-wav asterisk-core-sounds-ru-wav
  # sig-speaker (speaker/): WebRTC's voice activity detector; the fifth voice (Menardi) and
  # Allison in Spanish for speaker identification tests (tests/speaker/)
  libwebrtc-audio-processing-dev asterisk-prompt-it-menardi-wav asterisk-core-sounds-es-wav
  xvfb libx11-dev  # sig-viewer (viewer/): virtual X server + Xlib for the window test (tests/viewer/)
  libgpiod-dev  # sig-motor (motor/): the direction GPIO through libgpiod where /dev/gpiochip* exists
  # sig-launch (launch/): systemd-analyze verify for the unit templates; sshd and ip(8) for the
  # launcher test across network namespaces (tests/launch/)
  systemd openssh-server iproute2
  nftables  # tests/faults/: packet loss (numgen) and redirection through the delay relay
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
  command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
else
  SUDO=
fi

echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
if ! $SUDO apt-get update -qq; then
  echo "setup: 'apt-get update' failed; check the network or /etc/apt/sources.list" >&2
  exit 1
fi
if ! $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"; then
  for p in "${missing[@]}"; do
    apt-cache show "$p" >/dev/null 2>&1 || echo "setup: package '$p' is not available from the configured apt sources" >&2
  done
  echo "setup: apt-get install failed for: ${missing[*]}" >&2
  exit 1
fi
echo "setup: done"
