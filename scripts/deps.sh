#!/usr/bin/env bash
# Installs the system packages sous builds against (OpenCV 4.6 headers and clang for the
# opencv crate's bindings), with apt-get, only when they are missing. Needs Rust >= 1.88.
# `--tests` adds Chromium, which the viewer's tests drive headless.
set -euo pipefail

packages=(libopencv-dev clang libclang-dev)
if [[ "${1:-}" == "--tests" ]]; then packages+=(chromium); fi
missing=()
for pkg in "${packages[@]}"; do
  dpkg -s "$pkg" >/dev/null 2>&1 || missing+=("$pkg")
done
if ((${#missing[@]})); then
  sudo_cmd=()
  if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq "${missing[@]}"
fi
if ! command -v cargo >/dev/null 2>&1; then
  echo "error: cargo not found: install Rust 1.88 or newer (https://rustup.rs), then run this again" >&2
  exit 2
fi
