//! One file per pass of the frame, in frame order: G-buffer → stepped shading → edge detection
//! (screen-space lines) → object-space contours (object-space lines) → distance field (when the
//! style needs it) → composite.

pub mod composite;
pub mod contours;
pub mod distance;
pub mod edges;
pub mod gbuffer;
pub mod shading;
