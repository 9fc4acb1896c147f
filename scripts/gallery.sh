#!/usr/bin/env bash
# Renders the README's gallery into docs/gallery/: the built-in scene in each preset, a contact
# sheet of every debug view, the real models in ../shared/models (fandisk, spot) when that
# folder is there (GONGBI_MODELS names another), and two glTF files the project writes with
# examples/write_gltf.rs: spot with its texture, and the built-in scene four times under a
# node hierarchy; and the embed example's host frame with its own depth buffer. Every picture is
# 640x360, the contact sheet 3x3 of them.
#
#   scripts/gallery.sh            # from the repository root, after scripts/setup.sh
set -euo pipefail
cd "$(dirname "$0")/.."

models_dir=${GONGBI_MODELS:-../shared/models}
models=()
for model in "$models_dir/fandisk/fandisk.obj" "$models_dir/spot/spot_triangulated.obj"; do
  if [ -f "$model" ]; then
    models+=(--model "$model")
  else
    echo "gallery: $model is not here; skipping it" >&2
  fi
done

# Two glTF files, written by the project (target/gallery-gltf/).
gltf_dir=target/gallery-gltf
mkdir -p "$gltf_dir"
cargo build --release --quiet --example write_gltf
write_gltf=target/release/examples/write_gltf
spot_dir="$models_dir/spot"
if [ -f "$spot_dir/spot_triangulated.obj" ]; then
  "$write_gltf" "$spot_dir/spot_triangulated.obj" "$gltf_dir/spot-textured.glb" \
    --texture "$spot_dir/spot_texture.png"
  models+=(--model "$gltf_dir/spot-textured.glb")
fi
"$write_gltf" assets/default_scene.obj "$gltf_dir/vases-2x2.glb" --grid 2
models+=(--model "$gltf_dir/vases-2x2.glb")

# The embed example's host frame: its box through the scene, gongbi tested against its depth.
cargo run --release --quiet --example embed -- --width 640 --height 360 \
  --host-depth docs/gallery/embed-host-depth.png

# --turn 225: both models face away from the camera that frames them; 5/8 of a turn shows
# fandisk's creases and spot's face.
cargo run --release --quiet -- gallery docs/gallery --width 640 --height 360 --turn 225 "${models[@]}"
