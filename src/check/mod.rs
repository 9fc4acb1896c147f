//! The checks: what the GPU's frames are measured against. The CPU [`reference`](mod@reference) of SPEC §3's
//! and §4's formulas (on the GPU's own G-buffer readbacks), the object-space [`ground_truth`]
//! of the lines, the plain forward pass the frame's speed is compared with ([`baseline`]), and
//! the bands' figures ([`bands`]).

pub mod bands;
pub mod baseline;
pub mod ground_truth;
pub mod reference;
