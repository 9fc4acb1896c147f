#!/usr/bin/env bash
# Frame time against triangles (10k, 100k, 1M project-made spheres at 1920x1080) and against
# pixels (the built-in scene at 720p, 1080p, 4K), one `gongbi bench --json` line each, into
# docs/bench-scaling.jsonl (or $1), then the plot of it beside it (docs/bench-scaling.png, by
# examples/plot_scaling.rs). docs/PERF.md's scaling tables come from it.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-docs/bench-scaling.jsonl}"
frames="${FRAMES:-10}"
cargo build --release --quiet
: > "$out"
for triangles in 10000 100000 1000000; do
  echo "bench: $triangles triangles at 1920x1080" >&2
  ./target/release/gongbi bench --triangles "$triangles" --frames "$frames" --json >> "$out"
done
bunny=../shared/models/bunny/stanford-bunny.obj
if [ -f "$bunny" ]; then
  echo "bench: the Stanford bunny at 1920x1080" >&2
  ./target/release/gongbi bench "$bunny" --frames "$frames" --json >> "$out"
else
  echo "bench: $bunny not found; skipping the bunny" >&2
fi
for size in 1280x720 1920x1080 3840x2160; do
  echo "bench: the built-in scene at $size" >&2
  ./target/release/gongbi bench --width "${size%x*}" --height "${size#*x}" --frames "$frames" --json >> "$out"
done
echo "bench: wrote $out" >&2
cargo run --release --quiet --example plot_scaling -- "$out" "${out%.jsonl}.png"
