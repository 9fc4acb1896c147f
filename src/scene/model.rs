//! A model file of any format gongbi reads, by its name: `.gltf` and `.glb` are glTF 2.0
//! (`gongbi::gltf`, with the cargo feature `gltf`), anything else is Wavefront OBJ
//! ([`crate::scene::obj`]). A file whose first bytes are binary glTF's magic is read as glTF whatever
//! its name.

use std::path::Path;

use crate::error::Result;
use crate::scene::files::LoadLimits;
use crate::scene::obj::LoadReport;
use crate::scene::Scene;

/// The formats [`load_model`] reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Wavefront OBJ with its MTL libraries.
    Obj,
    /// glTF 2.0, JSON (`.gltf`) or binary (`.glb`).
    Gltf,
}

impl Format {
    /// The format of the file at `path`, by its extension (case-blind) and, for a name without
    /// a glTF extension, by binary glTF's magic at its start.
    pub fn of(path: &Path) -> Format {
        let extension = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
        if matches!(extension.as_deref(), Some("gltf" | "glb")) {
            return Format::Gltf;
        }
        // Only a regular file is opened to look (a named pipe would block the open).
        let mut magic = [0u8; 4];
        let glb = std::fs::metadata(path).is_ok_and(|m| m.is_file())
            && std::fs::File::open(path)
                .and_then(|mut f| std::io::Read::read_exact(&mut f, &mut magic))
                .is_ok_and(|()| is_glb(&magic));
        if glb {
            Format::Gltf
        } else {
            Format::Obj
        }
    }
}

/// Whether `bytes` start as a binary glTF (its `glTF` magic).
pub(crate) fn is_glb(bytes: &[u8]) -> bool {
    bytes.starts_with(b"glTF")
}

/// Loads the model at `path` within `limits`, in the format [`Format::of`] says.
///
/// Errors: those of [`crate::scene::obj::load_obj_with_limits`] or
/// `gltf::load_gltf_with_limits`; a glTF file in a build without the `gltf` feature
/// is an [`crate::Error::Asset`] saying so.
pub fn load_model(path: &Path, limits: &LoadLimits) -> Result<(Scene, LoadReport)> {
    match Format::of(path) {
        Format::Obj => crate::scene::obj::load_obj_with_limits(path, limits),
        #[cfg(feature = "gltf")]
        Format::Gltf => crate::scene::gltf::load_gltf_with_limits(path, limits),
        #[cfg(not(feature = "gltf"))]
        Format::Gltf => Err(crate::Error::asset(
            path,
            "a glTF file, and this build of gongbi has no glTF loader (cargo feature `gltf`)",
        )),
    }
}
