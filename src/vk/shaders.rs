//! The SPIR-V of every shader in `glsl/`, compiled by `build.rs`, and the constants of
//! `glsl/shared.h`.

#![allow(missing_docs)]

/// The SPIR-V modules, one constant per `glsl/` file.
pub mod spirv {
    include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
}

/// The numeric `#define`s of `glsl/shared.h`.
pub mod shared {
    include!(concat!(env!("OUT_DIR"), "/shared.rs"));
}
