//! The frame: the [`renderer`] that owns the passes and the uploaded scene and records a whole
//! frame, top to bottom, into the host's command buffer (its recording in `renderer/record.rs`);
//! and the [`inputs`] the frame's uniforms are made from, which the CPU reference shares.

pub mod inputs;
pub mod renderer;
