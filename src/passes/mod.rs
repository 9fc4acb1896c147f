//! One file per pass of the frame, in frame order: G-buffer → stepped shading → edge detection
//! → composite.

pub mod composite;
pub mod edges;
pub mod gbuffer;
pub mod shading;
