#!/usr/bin/env bash
# Installs the Debian packages safe-rl-bench builds against, only those missing.
# Idempotent: a second run installs nothing. Works as root; uses sudo otherwise.
#   scripts/setup.sh            what the build and the tests need
#   scripts/setup.sh --plots    also matplotlib, for benchmarks/plot_curves.py
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config git time
  libeigen3-dev libmujoco-dev libnlopt-dev libnlopt-cxx-dev libboost-dev python3-numpy strace
  nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev
  clang libclang-rt-14-dev  # libFuzzer (only recommended by clang), for scripts/fuzz.sh
  clang-format  # scripts/format.sh --check
  libegl-dev libegl-mesa0 libgl1-mesa-dri ffmpeg  # render: MuJoCo offscreen through EGL, encoded by ffmpeg
  slurmctld slurmd slurm-client munge  # the Slurm backend's tests start a one-node cluster (tests/slurm)
)

case "${1:-}" in
  "") ;;
  --plots) packages+=(python3-matplotlib) ;;
  *) echo "setup: unknown option '$1' (known: --plots)" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: not root and no sudo; install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi

echo "setup: installing ${missing[*]}"
"${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
"${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
