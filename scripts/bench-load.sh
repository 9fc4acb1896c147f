#!/usr/bin/env bash
# Load time against file size (issue 19): the project-made spheres scene at four sizes
# (about 12k, 125k, 1.2M and 12.7M triangles) as OBJ (examples/write_obj.rs) and as binary
# glTF (examples/write_gltf.rs), each loaded once by `gongbi bench FILE --frames 1` at 64x64,
# one JSON line each into docs/bench-load.jsonl (or $1) with the file's bytes and format, then
# the plot beside it (docs/bench-load.png, by examples/plot_scaling.rs --load). Needs about
# 2 GB of disk in $TMPDIR (or /tmp) and 4 GB of memory for the largest.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-docs/bench-load.jsonl}"
tmp="${TMPDIR:-/tmp}"
cargo build --release --quiet --bin gongbi --example write_obj --example write_gltf --example plot_scaling
: > "$out"
for triangles in 10000 100000 1000000 10000000; do
  obj="$tmp/gongbi-load-$triangles.obj"
  glb="$tmp/gongbi-load-$triangles.glb"
  ./target/release/examples/write_obj "$obj" "$triangles" >&2
  ./target/release/examples/write_gltf --triangles "$triangles" "$glb" >&2
  for file in "$obj" "$glb"; do
    echo "bench: loading $file" >&2
    bytes=$(stat -c %s "$file")
    format="${file##*.}"
    json=$(./target/release/gongbi bench "$file" --frames 1 --width 64 --height 64 --style paper --json)
    echo "{\"format\":\"$format\",\"bytes\":$bytes,\"bench\":$json}" >> "$out"
    rm -f "$file"
  done
done
echo "bench: wrote $out" >&2
./target/release/examples/plot_scaling --load "$out" "${out%.jsonl}.png"
