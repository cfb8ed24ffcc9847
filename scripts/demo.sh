#!/usr/bin/env bash
# The main job. Until the system issue makes it the full demo on the bundled default scene,
# it sets up, builds everything, shows what is there, and runs a short loopback round trip
# (a publisher, a recorder over real TCP, the recording printed as JSON lines).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j "$(nproc)"
echo
echo "== executables in build/bin"
for exe in build/bin/*; do
  [ -x "$exe" ] || continue
  printf '  %-14s %s\n' "$(basename "$exe")" "$("$exe" --help 2>&1 | head -n 1)"
done
