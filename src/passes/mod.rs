//! One file per pass of the frame, in frame order: G-buffer → stepped shading → composite.

pub mod composite;
pub mod gbuffer;
pub mod shading;
