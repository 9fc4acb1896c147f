//! The scene and the frame's data as the device holds them, between the CPU scene
//! ([`crate::scene`]) and the passes: the uploaded meshes, materials and instances
//! ([`scene`]), the structs the shaders share with Rust (`glsl/shared.h`'s, [`types`]), and the
//! object-space edge records the contour pass classifies ([`contours`]).

pub mod contours;
pub mod interior;
pub mod scene;
pub mod types;
pub mod validate;
