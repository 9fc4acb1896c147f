//! One file per pass of the frame, in frame order: G-buffer → stepped shading → edge detection
//! → distance field (when the style needs it) → object-space contours (when the style asks for
//! them) → composite.

pub mod composite;
pub mod contours;
pub mod distance;
pub mod edges;
pub mod gbuffer;
pub mod shading;
