//! The built-in scene: a celadon long-necked vase with a lotus bud and leaf on a hexagonal
//! rosewood stand, made by the project (`cargo run --example make_default_scene` writes
//! `assets/default_scene.obj` and `.mtl`) and embedded in the crate, so it renders from
//! anywhere without files.
//!
//! It has what the passes need to show: smooth convex surfaces facing every way (all five
//! step levels under the default lights), hard 90° and 120° creases on the stand and the
//! vase's foot ring, and concave folds (the vase's neck, the inside of its lip, the coves of
//! the stand's waist, the cupped leaf); and what a painter draws: the leaf's veins and the
//! bud's petal divisions (material boundaries), the bud's colour graded by a texture.

use crate::error::Result;
use crate::scene::obj::{load_obj_from_memory, LoadReport};
use crate::scene::Scene;

const OBJ: &[u8] = include_bytes!("../../assets/default_scene.obj");
const MTL: &[u8] = include_bytes!("../../assets/default_scene.mtl");
/// The bud's colour from its base to its tip.
const BUD: &[u8] = include_bytes!("../../assets/default_scene_bud.png");

/// The name the built-in scene goes by in messages.
pub const NAME: &str = "default_scene.obj";

/// Loads the built-in scene.
pub fn load() -> Result<(Scene, LoadReport)> {
    load_obj_from_memory(NAME, OBJ, |path| match path {
        "default_scene.mtl" => Some(MTL.to_vec()),
        "default_scene_bud.png" => Some(BUD.to_vec()),
        _ => None,
    })
}
