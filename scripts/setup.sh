#!/usr/bin/env bash
# Installs the Debian 12 packages Merge Studio needs, and only those that are missing.
# Does nothing (and needs no network) when everything is already installed.
set -euo pipefail
PACKAGES=(
  cmake g++ make pkg-config git
  libimgui-dev libglfw3-dev libosmesa6-dev libeigen3-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev libstb-dev libfontconfig1-dev fonts-dejavu-core xvfb xdotool
  clang libclang-rt-14-dev dpkg-dev
  sumo sumo-tools
  slurm-wlm munge
)
# xvfb and xdotool run the window tests: a GLFW window on a virtual display, driven by real X
# input (tests/gui/gui_test.cpp); clang and libclang-rt-14-dev build the libFuzzer target (scripts/fuzz.sh, docs/hardening.md);
# libfontconfig1-dev finds the fonts of assets/fonts.json; dpkg-dev gives CPack's Debian package
# its library dependencies (dpkg-shlibdeps, scripts/package.sh); sumo (libsumocpp, netconvert)
# and sumo-tools (SUMOConfig.cmake) build the SUMO co-simulation (docs/sumo.md), without them
# the build goes on without it; slurm-wlm (slurmctld, slurmd, the client) and munge run the
# sharded-sweep test on a single-host Slurm cluster that the test starts (docs/cluster.md).
# Optional extras, asked for with MERGE_STUDIO_EXTRAS="ffmpeg".
read -r -a EXTRAS <<< "${MERGE_STUDIO_EXTRAS:-}"
missing=()
for p in "${PACKAGES[@]}" "${EXTRAS[@]}"; do
  [ -n "$p" ] || continue
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
