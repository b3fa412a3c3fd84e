#!/usr/bin/env bash
# Installs what brdfbake needs to build and test (Debian bookworm packages). Idempotent:
# packages already present are not fetched again.
set -euo pipefail
packages=(cmake g++ make pkg-config libflatbuffers-dev flatbuffers-compiler libzstd-dev
          libcli11-dev libspdlog-dev libfmt-dev libgtest-dev libxxhash-dev ninja-build
          libpng-dev libopenexr-dev python3-matplotlib)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -q
  $sudo_cmd apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
