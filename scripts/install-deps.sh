#!/usr/bin/env bash
# Installs Debian packages, only those that are missing: by default the ones Talus builds
# with; given package names (make bench: the peer codes), those instead.
set -euo pipefail
pkgs=(cmake make g++ pkg-config libeigen3-dev liblua5.4-dev libhdf5-dev doctest-dev libedit-dev gnuplot-nox)
[ $# -gt 0 ] && pkgs=("$@")
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "installing missing packages: ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "error: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo=sudo
fi
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
