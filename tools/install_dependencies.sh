#!/usr/bin/env bash
# Installs the Debian 12 packages flumen needs (as root), only if some are missing.
set -euo pipefail
packages=(cmake make g++ libeigen3-dev libboost-dev libboost-program-options-dev libboost-filesystem-dev
          libtbb-dev nlohmann-json3-dev libspdlog-dev libgtest-dev python3-matplotlib python3-numpy)
missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
