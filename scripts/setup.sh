#!/usr/bin/env bash
# Installs what gongbi needs on Debian/Ubuntu and is missing, saying what it does:
# the Vulkan loader, lavapipe (Mesa's CPU Vulkan driver), the validation layers, glslang, a C++
# compiler for meshoptimizer's decoder,
# and for the winit demo and its tests: Xvfb, xdotool and the X11 libraries winit opens at run
# time.
# Safe to run again: it installs nothing that is already there.
set -euo pipefail

packages=(
  libvulkan1          # the Vulkan loader
  mesa-vulkan-drivers # lavapipe: Vulkan 1.3 on the CPU, so no GPU is needed
  vulkan-validationlayers # VK_LAYER_KHRONOS_validation, used by every test
  glslang-tools       # glslangValidator: build.rs compiles glsl/ to SPIR-V with it
  g++                 # the meshopt crate builds meshoptimizer's decoder (glTF's EXT_meshopt_compression)
  xvfb                # a virtual X server: tests/demo.rs runs the demo window under it
  xdotool             # sends the demo's test real mouse and key input under Xvfb
  libx11-6 libx11-xcb1 libxcursor1 libxi6 libxrandr2 libxkbcommon-x11-0 # winit's X11 libraries
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if ! command -v cargo >/dev/null; then
  echo "setup: cargo is missing: install Rust first (https://rustup.rs)" >&2
  exit 1
fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: Vulkan loader, lavapipe, validation layers, glslang, g++, Xvfb, xdotool and X11 libraries are installed"
  exit 0
fi

if ! command -v apt-get >/dev/null; then
  echo "setup: missing ${missing[*]}, and this is not a Debian/Ubuntu system: install them by hand" >&2
  exit 1
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  sudo="sudo"
fi
echo "setup: installing ${missing[*]} (apt-get)"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
