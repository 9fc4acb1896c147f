//! One file per pass of the frame, in frame order: G-buffer → stepped shading → edge detection
//! → distance field (when the style needs it) → composite.

pub mod composite;
pub mod distance;
pub mod edges;
pub mod gbuffer;
pub mod shading;
