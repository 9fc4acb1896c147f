#!/usr/bin/env bash
# The benchmark for a machine with a real GPU (issue 7, part 5), in two halves.
#
# Here, on the development machine, once (downloads the Vulkan loader's packages into .gl/ and
# puts a stripped release binary in .device-bin/, both ignored by git):
#
#   scripts/device-bench.sh prepare
#
# There, through the device tool (its README: carry .gl and .device-bin; no Rust is needed):
#
#   scripts/device-bench.sh run        # writes $OUT/bench.jsonl, $OUT/info.txt, $OUT/log.txt
#
# `run` unpacks the loader, finds the NVIDIA driver's ICD when the loader finds none, prints
# `gongbi info`, then benches the built-in scene and the project-made 100k and 1M-triangle
# scenes at 1920x1080 (the built-in one at 3840x2160 too), each with the gongbi preset and with
# object-space lines, GONGBI_FRAMES frames each (default 200) after the warm-up: one JSON
# object a line, with the run's label. The forward baseline and the bandwidth floors come with
# each (see docs/PERF.md for the method).
set -euo pipefail
cd "$(dirname "$0")/.."

prepare() {
  grep -qx '/.gl/' .git/info/exclude 2>/dev/null || echo '/.gl/' >> .git/info/exclude
  grep -qx '/.device-bin/' .git/info/exclude 2>/dev/null || echo '/.device-bin/' >> .git/info/exclude
  mkdir -p .gl /tmp/amd64/partial .device-bin
  local o='-oAPT::Architecture=amd64 -oAPT::Architectures=amd64 -oDir::State::Lists=/tmp/amd64'
  echo "device-bench: downloading the Vulkan loader's packages into .gl/" >&2
  # shellcheck disable=SC2086
  apt-get $o update >/dev/null
  # shellcheck disable=SC2086
  (cd .gl && apt-get $o download libvulkan1 >/dev/null)
  echo "device-bench: building the release binary into .device-bin/" >&2
  cargo build --release --quiet --bin gongbi
  cp target/release/gongbi .device-bin/gongbi
  strip .device-bin/gongbi
  ls -l .gl .device-bin >&2
}

run() {
  local out=${OUT:-/tmp/device-bench}
  local frames=${GONGBI_FRAMES:-200}
  mkdir -p "$out"
  exec > >(tee "$out/log.txt") 2>&1
  if compgen -G ".gl/*.deb" >/dev/null; then
    for f in .gl/*.deb; do dpkg -x "$f" /; done
    ldconfig
  fi
  local nvidia=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
  if [ -z "${VK_DRIVER_FILES:-}" ] && [ -f "$nvidia" ]; then
    export VK_DRIVER_FILES=$nvidia
  fi
  local gongbi=.device-bin/gongbi
  [ -x "$gongbi" ] || gongbi=target/release/gongbi
  "$gongbi" info | tee "$out/info.txt"
  : > "$out/bench.jsonl"
  local object=assets/styles/object-lines.toml
  bench() {
    local label=$1
    shift
    echo "device-bench: $label" >&2
    local json
    json=$("$gongbi" bench "$@" --frames "$frames" --json)
    printf '{"label": "%s", "result": %s}\n' "$label" "$json" >> "$out/bench.jsonl"
  }
  for style in gongbi "$object"; do
    local name=${style##*/}
    bench "built-in 1080p $name" --style "$style"
    bench "built-in 2160p $name" --width 3840 --height 2160 --style "$style"
    bench "100k 1080p $name" --triangles 100000 --style "$style"
    bench "1M 1080p $name" --triangles 1000000 --style "$style"
  done
  echo "device-bench: done, $(wc -l < "$out/bench.jsonl") runs in $out/bench.jsonl" >&2
}

case "${1:-}" in
  prepare) prepare ;;
  run) run ;;
  *) echo "usage: scripts/device-bench.sh prepare|run" >&2; exit 2 ;;
esac
