#!/usr/bin/env bash
# Renders the README's gallery into docs/gallery/: the built-in scene in each preset, a contact
# sheet of every debug view, and the real models in ../shared/models (fandisk, spot) when that
# folder is there (GONGBI_MODELS names another). Every picture is 640x360, the contact sheet
# 3x3 of them.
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

# --turn 225: both models face away from the camera that frames them; 5/8 of a turn shows
# fandisk's creases and spot's face.
cargo run --release --quiet -- gallery docs/gallery --width 640 --height 360 --turn 225 "${models[@]}"
