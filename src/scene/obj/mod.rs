//! Wavefront OBJ + MTL loading into a [`Scene`], on `tobj` and `image`.
//!
//! One way to fill a [`Scene`]; callers with their own data build it directly (or through
//! [`crate::scene::geometry::build_mesh`]).
//!
//! - **Meshes.** One [`Mesh`](crate::scene::Mesh) per `tobj` model, which is one per (object or group, material):
//!   `tobj` starts a new model at every `o`, `g` and material change. Each is preprocessed by
//!   [`build_mesh`] at [`DEFAULT_SMOOTH_ANGLE_DEG`] (welding, normals, curvature); smoothing
//!   groups (`s`) are ignored in favour of that angle. Points and lines (`p`, `l`, faces with
//!   fewer than three corners) are not drawn; a file with nothing else is an error.
//! - **Polygons** are triangulated here, not by `tobj` (whose fan is wrong for concave
//!   polygons): ear clipping in the polygon's plane, falling back to a fan for polygons without
//!   an ear (self-intersecting or of zero area), see [`triangulate_polygon`].
//! - **Normals and uvs per corner.** `tobj` fills a corner that has no `vn` (or `vt`) with some
//!   other corner's; the loader instead notes from its own scan of the file which corners name
//!   one, so a corner without a normal gets a generated one.
//! - **Materials** (SPEC §3): `diffuse` = `Kd` (linear RGB, clamped to [0, 1]; 0.8 grey when
//!   absent; `Kd r` alone means grey r); `ambient_factor` = the mean of `Ka` when `Ka` is present
//!   and not all zero, else 1, clamped to [0, 1]; `map_Kd` and `map_Ka` become [`Texture`]s
//!   (paths relative to the MTL file's folder, `\` read as `/`, spaces allowed, texture options
//!   such as `-s 1 1 1` skipped). A texture file used twice is loaded once. Only the materials
//!   that a mesh uses are kept, in order of first use; meshes without one (no `usemtl`, or a name
//!   no MTL file defines) get [`Material::unpainted`] (the default's grey, which a style's
//!   pigment may paint). `Ks`, `Ke`, `Ns`, `d` and the other maps
//!   are read and ignored.
//! - **Lights** are [`Lights::default`]; OBJ has none.
//!
//! **Fallbacks, each with a warning in the [`LoadReport`]** (and on `log::warn!`): a missing or
//! unreadable `mtllib` (its meshes get the default material); a missing, unreadable or
//! undecodable texture (the material is used without it); an unknown `usemtl`; a `usemtl`
//! without a name (the faces after it get the default material, as other loaders do); a
//! `newmtl` without a name, as Blender writes an unnamed material (its statements are dropped:
//! no `usemtl` can name it, and a bare `usemtl` takes the default material); an OBJ
//! or MTL file in UTF-16 with a byte-order mark (decoded; a UTF-8 byte-order mark is dropped
//! without a warning); degenerate triangles (dropped); zero or NaN normals (regenerated);
//! ignored points and lines.
//!
//! **Errors** are [`Error::Asset`] naming the file, with its line where it is known: a file that
//! cannot be read, binary data, a malformed `v`/`vt`/`vn`/`f` line, an index out of range
//! (including 0 and relative indices before the first element), non-finite coordinates, a
//! malformed `Ka`/`Kd` in an MTL file, and a file with no faces. `tobj` reports no line
//! numbers, so a cheap scan of the text before `tobj` runs finds the offending line for every
//! error it knows of; the few `tobj` errors outside that scan come without a line. No input makes
//! the loader panic (`tobj`'s own panics on malformed MTL colours are avoided by that scan).

mod mtl;

#[cfg(feature = "gltf")]
pub(crate) use mtl::decode_texture;
use mtl::*;
use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Component, Path, PathBuf};

use glam::{Vec2, Vec3};

use crate::error::{Error, Result};
use crate::scene::files::{
    read_regular, LoadLimits, ReadError, ReadFile, IMAGE_LIMIT, MODEL_LIMIT,
};
use crate::scene::geometry::{
    build_mesh, triangulate_polygon, Corner, IndexedMesh, DEFAULT_SMOOTH_ANGLE_DEG,
};
use crate::scene::{Filter, Lights, Material, Scene, Texture, MAX_COORDINATE, MIN_EXTENT};

/// What the loader had to work around: one line per problem, each naming the file. Also logged
/// with `log::warn!` as it happens. And the cameras the file holds (glTF; OBJ has none).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadReport {
    /// The warnings, in the order they arose.
    pub warnings: Vec<String>,
    /// The file's cameras, in its order (see the `gltf` module); empty for OBJ.
    pub cameras: Vec<crate::Camera>,
}

impl LoadReport {
    pub(crate) fn warn(&mut self, message: String) {
        log::warn!("{message}");
        self.warnings.push(message);
    }
}

/// Loads an OBJ file, its MTL libraries and their textures (paths relative to the OBJ and MTL
/// files), and preprocesses every mesh (see the module docs).
///
/// Errors: [`Error::Asset`] naming the file (and line where known) for a file that cannot be
/// read or parsed, an index out of range, non-finite coordinates, or a file without faces.
pub fn load_obj(path: &Path) -> Result<(Scene, LoadReport)> {
    load_obj_with_limits(path, &LoadLimits::default())
}

/// [`load_obj`] within `limits` (see [`LoadLimits`]): only regular files are read (a device,
/// pipe, socket or folder, as the model, a material library or a texture, is an error naming
/// its path), each within its byte limit (a model or library over it is an error, a texture a
/// warning), textures within the pixel limit (a warning), the model within the triangle limit
/// (an error).
pub fn load_obj_with_limits(path: &Path, limits: &LoadLimits) -> Result<(Scene, LoadReport)> {
    let bytes = read_regular(path, limits.max_model_bytes, MODEL_LIMIT)
        .map_err(|e| Error::asset(path, format!("cannot read the file: {e}")))?;
    let read = |p: &Path, limit: u64, raise: &str| read_regular(p, limit, raise);
    load(path, &bytes, &read, limits)
}

/// Loads an OBJ file held in memory (the crate's built-in scene is embedded this way).
///
/// `name` is used in messages and as the OBJ's path: files it refers to (`mtllib`, then
/// `map_Kd`/`map_Ka` inside an MTL) are asked of `files` by their path relative to `name`'s
/// folder, with `/` separators and `./` removed, e.g. `"scene.mtl"` for `name = "scene.obj"`.
/// `files` returns `None` for a file it does not have, which is then handled like a missing
/// file on disk (a warning and a fallback). Errors as for [`load_obj`].
pub fn load_obj_from_memory(
    name: &str,
    obj: &[u8],
    files: impl Fn(&str) -> Option<Vec<u8>>,
) -> Result<(Scene, LoadReport)> {
    load_obj_from_memory_with_limits(name, obj, files, &LoadLimits::default())
}

/// [`load_obj_from_memory`] within `limits`, which it applies to the bytes it is given as
/// [`load_obj_with_limits`] applies them to files.
pub fn load_obj_from_memory_with_limits(
    name: &str,
    obj: &[u8],
    files: impl Fn(&str) -> Option<Vec<u8>>,
    limits: &LoadLimits,
) -> Result<(Scene, LoadReport)> {
    crate::scene::files::check_model_size(name, obj.len(), limits)?;
    let read = crate::scene::files::in_memory(files);
    load(Path::new(name), obj, &read, limits)
}

/// What the MTL callback learns while `tobj` runs (the callback is a `Fn`, hence the cell).
#[derive(Default)]
struct MtlState {
    /// The first fatal error in an MTL file.
    error: Option<Error>,
    /// The MTL file each material came from, in `tobj`'s order of materials.
    sources: Vec<PathBuf>,
    warnings: Vec<String>,
}

fn load(
    obj_path: &Path,
    bytes: &[u8],
    read: &ReadFile,
    limits: &LoadLimits,
) -> Result<(Scene, LoadReport)> {
    let at = |line: Option<usize>, reason: String| Error::Asset {
        path: obj_path.to_path_buf(),
        line,
        reason,
    };
    let mut report = LoadReport::default();
    let scan = scan_obj(bytes).map_err(|(line, reason)| at(line, reason))?;
    if scan.faces == 0 {
        let what = if scan.non_faces > 0 {
            format!(" ({} point or line element(s), which are not drawn)", scan.non_faces)
        } else {
            String::new()
        };
        return Err(at(None, format!("no faces{what}")));
    }
    // Each face of n corners is n - 2 triangles.
    let triangles = scan.corner_flags.len().saturating_sub(2 * scan.faces) as u64;
    if triangles > limits.max_triangles {
        return Err(at(
            None,
            format!(
                "{triangles} triangles, over the limit of {} (raise it with --max-triangles, or \
                 LoadLimits::max_triangles)",
                limits.max_triangles
            ),
        ));
    }
    for (line, message) in &scan.warnings {
        report.warn(format!("{}:{line}: {message}", obj_path.display()));
    }
    if scan.non_faces > 0 {
        report.warn(format!(
            "{}: ignored {} point or line element(s) (only faces are drawn)",
            obj_path.display(),
            scan.non_faces
        ));
    }

    let dir = obj_path.parent().unwrap_or(Path::new(""));
    let state = RefCell::new(MtlState::default());
    let options = tobj::LoadOptions {
        single_index: false,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let load_mtl =
        |name: &Path| load_mtl_libraries(dir, name, (read, limits), &mut state.borrow_mut());
    // The scan removes every input known to make tobj panic; this is the last line of defence
    // for a backend that must not bring its host down.
    let parsed = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        tobj::load_obj_buf(&mut scan.text.as_bytes(), &options, load_mtl)
    }))
    .map_err(|_| at(None, "the OBJ parser failed on this file".into()))?;
    let state = state.into_inner();
    if let Some(error) = state.error {
        return Err(error);
    }
    for warning in state.warnings {
        report.warn(warning);
    }
    let (models, materials) = parsed.map_err(|e| at(None, format!("cannot parse: {e}")))?;
    let materials = materials.unwrap_or_default();

    for (name, line) in &scan.usemtl {
        if !materials.iter().any(|m| &m.name == name) {
            report.warn(format!(
                "{}:{line}: usemtl {name}: no mtllib defines this material; using the default \
                 material",
                obj_path.display()
            ));
        }
    }

    // The scan's per-corner flags line up with tobj's faces when both saw the same faces in the
    // same order, which they do unless the two parsers disagree somewhere; then tobj's data is
    // used as it is.
    let corners: usize = models.iter().map(|m| m.mesh.indices.len()).sum();
    let faces: usize = models.iter().map(|m| face_count(&m.mesh)).sum();
    let flags = (corners == scan.corner_flags.len() && faces == scan.faces)
        .then_some(scan.corner_flags.as_slice());
    if flags.is_none() {
        log::debug!("{}: face scan and tobj disagree; using tobj's corners", obj_path.display());
    }

    let mut scene = Scene { lights: Lights::default(), ..Scene::default() };
    let mut material_of: HashMap<Option<usize>, usize> = HashMap::new();
    let mut textures = TextureCache::new(*limits);
    let mut first_corner = 0;
    let stem = obj_path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    for model in &models {
        let mesh = &model.mesh;
        let model_flags = flags.map(|f| &f[first_corner..first_corner + mesh.indices.len()]);
        first_corner += mesh.indices.len();
        if mesh.indices.is_empty() {
            continue;
        }
        let name = if model.name == "unnamed_object" { stem.as_str() } else { &model.name };
        let id = mesh.material_id.filter(|&i| i < materials.len());
        let material = match material_of.get(&id) {
            Some(&m) => m,
            None => {
                let m = match id {
                    Some(i) => convert_material(
                        &materials[i],
                        state.sources.get(i).map_or(dir, |p| p.parent().unwrap_or(dir)),
                        read,
                        &mut textures,
                        &mut scene.textures,
                        &mut report,
                    ),
                    // Vertex colours are the diffuse colour where no material says otherwise.
                    None if has_colors(mesh) => Material {
                        name: "vertex colours".into(),
                        diffuse: [1.0; 3],
                        ..Material::default()
                    },
                    None => Material::unpainted(),
                };
                scene.materials.push(m);
                material_of.insert(id, scene.materials.len() - 1);
                scene.materials.len() - 1
            }
        };
        let indexed = indexed_mesh(mesh, model_flags, id.is_none());
        let (built, stats) = build_mesh(name, &indexed, material, DEFAULT_SMOOTH_ANGLE_DEG)
            .map_err(|e| at(None, e.to_string()))?;
        let label = format!("{}: object {name}", obj_path.display());
        if stats.degenerate_triangles > 0 {
            report.warn(format!(
                "{label}: dropped {} degenerate triangle(s)",
                stats.degenerate_triangles
            ));
        }
        if stats.replaced_normals > 0 {
            report.warn(format!(
                "{label}: {} corner normal(s) zero or NaN; generated instead",
                stats.replaced_normals
            ));
        }
        if !built.indices.is_empty() {
            scene.meshes.push(built);
        }
    }
    if scene.meshes.is_empty() {
        return Err(at(None, "no faces with any area (every triangle is degenerate)".into()));
    }
    let extent = scene.bounds().map_or(0.0, |b| b.diagonal());
    if extent < MIN_EXTENT {
        return Err(at(
            None,
            format!("the model is {extent:e} across; gongbi draws models from {MIN_EXTENT:e}"),
        ));
    }
    Ok((scene, report))
}

/// Whether a `tobj` mesh has a colour for each vertex.
fn has_colors(mesh: &tobj::Mesh) -> bool {
    !mesh.vertex_color.is_empty() && mesh.vertex_color.len() == mesh.positions.len()
}

/// The number of faces of a `tobj` mesh (`face_arities` is empty when all are triangles).
fn face_count(mesh: &tobj::Mesh) -> usize {
    if mesh.face_arities.is_empty() {
        mesh.indices.len() / 3
    } else {
        mesh.face_arities.len()
    }
}

/// Turns one `tobj` model into [`IndexedMesh`] triangles. `flags` (from the scan, one per
/// corner) says which corners name a uv ([`HAS_UV`]) and a normal ([`HAS_NORMAL`]); the
/// file's vertex colours are kept with `use_colors`.
fn indexed_mesh(mesh: &tobj::Mesh, flags: Option<&[u8]>, use_colors: bool) -> IndexedMesh {
    let vec3s = |v: &[f32]| v.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect();
    let positions: Vec<Vec3> = vec3s(&mesh.positions);
    let normals: Vec<Vec3> = vec3s(&mesh.normals);
    let uvs: Vec<Vec2> = mesh.texcoords.chunks_exact(2).map(|c| Vec2::new(c[0], c[1])).collect();
    let corner_count = mesh.indices.len();
    let has_normals = mesh.normal_indices.len() == corner_count && !normals.is_empty();
    let has_uvs = mesh.texcoord_indices.len() == corner_count && !uvs.is_empty();
    let corner = |k: usize| {
        let flag = flags.map_or(HAS_UV | HAS_NORMAL, |f| f[k]);
        Corner {
            position: mesh.indices[k],
            normal: (has_normals && flag & HAS_NORMAL != 0).then(|| mesh.normal_indices[k]),
            uv: (has_uvs && flag & HAS_UV != 0).then(|| mesh.texcoord_indices[k]),
        }
    };
    let mut triangles = Vec::with_capacity(corner_count / 3);
    let arities: Box<dyn Iterator<Item = usize>> = if mesh.face_arities.is_empty() {
        Box::new(std::iter::repeat(3).take(corner_count / 3))
    } else {
        Box::new(mesh.face_arities.iter().map(|&a| a as usize))
    };
    let mut start = 0;
    let mut points = Vec::new();
    for arity in arities {
        let end = (start + arity).min(corner_count);
        match end - start {
            0..=2 => {}
            3 => triangles.push([corner(start), corner(start + 1), corner(start + 2)]),
            _ => {
                points.clear();
                points.extend((start..end).map(|k| {
                    positions.get(mesh.indices[k] as usize).copied().unwrap_or(Vec3::ZERO)
                }));
                for t in triangulate_polygon(&points) {
                    triangles.push(t.map(|i| corner(start + i)));
                }
            }
        }
        start = end;
    }
    let colors = match mesh.vertex_color.len() == mesh.positions.len() && use_colors {
        true => vec3s(&mesh.vertex_color),
        false => Vec::new(),
    };
    IndexedMesh { positions, normals, uvs, colors, triangles }
}

/// Scan flag: the corner names a texture coordinate.
const HAS_UV: u8 = 1;
/// Scan flag: the corner names a normal.
const HAS_NORMAL: u8 = 2;

/// What [`scan_obj`] learns about an OBJ file before `tobj` parses it.
struct ObjScan {
    /// The text handed to `tobj`: the file with `l` lines blanked and keyword separators
    /// normalised (same line numbers).
    text: String,
    /// [`HAS_UV`] | [`HAS_NORMAL`] per corner of every face with at least three corners.
    corner_flags: Vec<u8>,
    /// The number of faces with at least three corners.
    faces: usize,
    /// Points, lines and faces with fewer than three corners (none are drawn).
    non_faces: usize,
    /// Each `usemtl` name with its first line.
    usemtl: Vec<(String, usize)>,
    /// Line-numbered warnings.
    warnings: Vec<(usize, String)>,
}

/// One kind of indexed element (`v`, `vt`, `vn`) as the scan counts it.
struct Elements {
    name: &'static str,
    count: usize,
    /// Positive indices beyond the count at their line, as (line, index): valid only if the
    /// file defines that many by its end (rare; most files define elements before use).
    forward: Vec<(usize, usize)>,
}

impl Elements {
    fn new(name: &'static str) -> Self {
        Elements { name, count: 0, forward: Vec::new() }
    }

    /// Checks one index of a face corner at `line`, the way `tobj` resolves it (negative =
    /// relative to the elements defined so far).
    fn check(&mut self, index: &str, line: usize) -> std::result::Result<(), String> {
        let i: i64 =
            index.parse().map_err(|_| format!("malformed {} index '{index}'", self.name))?;
        if i == 0 {
            return Err(format!("{} index 0 is invalid (OBJ indices start at 1)", self.name));
        }
        if i < 0 && i.unsigned_abs() > self.count as u64 {
            return Err(format!(
                "{} index {i} is out of range ({} defined before this line)",
                self.name, self.count
            ));
        }
        if i > 0 && i as u64 > self.count as u64 {
            self.forward.push((line, i as usize));
        }
        Ok(())
    }

    /// The first forward reference that the whole file does not satisfy, as an error.
    fn first_unresolved(&self) -> Option<(usize, String)> {
        self.forward.iter().find(|&&(_, i)| i > self.count).map(|&(line, i)| {
            (line, format!("{} index {i} is out of range (the file has {})", self.name, self.count))
        })
    }
}

/// Parses the first `n` words as finite-or-not `f32`s, or `None`.
fn floats<const N: usize>(words: &mut std::str::SplitWhitespace) -> Option<[f32; N]> {
    let mut out = [0.0; N];
    for x in &mut out {
        *x = words.next()?.parse().ok()?;
    }
    Some(out)
}

/// The `usemtl` line a bare `usemtl` becomes: a material name no real MTL file defines, so
/// that tobj gives the faces after it no material.
const NO_MATERIAL: &str = "usemtl \tgongbi: no material";

/// A text file's bytes as UTF-8: a UTF-8 byte-order mark dropped, UTF-16 with a byte-order
/// mark (either order) decoded (and which order, for a warning); anything else as it is.
fn decode_text(bytes: &[u8]) -> (std::borrow::Cow<'_, [u8]>, Option<&'static str>) {
    use std::borrow::Cow;
    let utf16 = |order: &'static str, unit: fn([u8; 2]) -> u16| {
        let units = bytes[2..].chunks_exact(2).map(|c| unit([c[0], c[1]]));
        let text: String =
            char::decode_utf16(units).map(|c| c.unwrap_or(char::REPLACEMENT_CHARACTER)).collect();
        (Cow::Owned(text.into_bytes()), Some(order))
    };
    match bytes {
        [0xEF, 0xBB, 0xBF, rest @ ..] => (Cow::Borrowed(rest), None),
        [0xFF, 0xFE, ..] => utf16("little-endian", u16::from_le_bytes),
        [0xFE, 0xFF, ..] => utf16("big-endian", u16::from_be_bytes),
        _ => (Cow::Borrowed(bytes), None),
    }
}

/// Checks every line the loader relies on and returns what `tobj` will need; an error is
/// (line, reason).
fn scan_obj(bytes: &[u8]) -> std::result::Result<ObjScan, (Option<usize>, String)> {
    let (bytes, utf16) = decode_text(bytes);
    let bytes = &bytes[..];
    if let Some(at) = bytes.iter().position(|&b| b == 0) {
        let line = bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        return Err((Some(line), "binary data (a NUL byte), not an OBJ text file".into()));
    }
    // Invalid UTF-8 (say a Latin-1 group name) is replaced rather than rejected: only keywords
    // and numbers matter, and those are ASCII.
    let source = String::from_utf8_lossy(bytes);
    let mut scan = ObjScan {
        text: String::with_capacity(source.len() + 16),
        corner_flags: Vec::new(),
        faces: 0,
        non_faces: 0,
        usemtl: Vec::new(),
        warnings: Vec::new(),
    };
    if let Some(order) = utf16 {
        scan.warnings.push((1, format!("UTF-16 text ({order}, with a byte-order mark), decoded")));
    }
    // A colour on any vertex (`v x y z r g b`) makes every vertex carry one.
    let any_colors = source.lines().any(|line| {
        let mut words = line.split_whitespace();
        words.next() == Some("v") && words.count() == 6
    });
    let mut v = Elements::new("vertex");
    let mut vt = Elements::new("texture coordinate");
    let mut vn = Elements::new("normal");
    for (number, line) in source.lines().enumerate() {
        let number = number + 1;
        let err = |reason: String| (Some(number), reason);
        let mut words = line.split_whitespace();
        let keyword = words.next().unwrap_or("");
        let rest = line.trim_start().get(keyword.len()..).unwrap_or("").trim();
        let mut copy = true;
        match keyword {
            "v" => {
                let [x, y, z] = floats::<3>(&mut words)
                    .ok_or_else(|| err("malformed vertex: expected `v x y z`".into()))?;
                let extra: Vec<&str> = words.collect();
                let w = match extra.len() {
                    0 | 3 => 1.0,
                    1 => extra[0]
                        .parse::<f32>()
                        .map_err(|_| err("malformed vertex weight".into()))?,
                    _ => return Err(err("malformed vertex: expected 3, 4 or 6 numbers".into())),
                };
                if w == 0.0 {
                    return Err(err("vertex weight w is 0".into()));
                }
                if !(x / w).is_finite() || !(y / w).is_finite() || !(z / w).is_finite() {
                    return Err(err(format!("vertex coordinate not finite: {rest}")));
                }
                if [x / w, y / w, z / w].iter().any(|c| c.abs() > MAX_COORDINATE) {
                    return Err(err(format!(
                        "vertex coordinate beyond ±{MAX_COORDINATE:e}, the largest gongbi draws: \
                         {rest}"
                    )));
                }
                if any_colors {
                    // tobj needs a colour on every vertex or none: those without get white.
                    let parsed: Option<Vec<f32>> = extra.iter().map(|c| c.parse().ok()).collect();
                    let rgb = match (extra.len(), parsed) {
                        (3, Some(c)) if c.iter().all(|x| x.is_finite()) => [c[0], c[1], c[2]],
                        (3, _) => {
                            return Err(err(
                                "malformed vertex colour: expected 3 finite numbers".into()
                            ))
                        }
                        _ => [1.0; 3],
                    };
                    let [r, g, b] = rgb.map(|c| c.clamp(0.0, 1.0));
                    let (x, y, z) = (x / w, y / w, z / w);
                    scan.text.push_str(&format!("v {x} {y} {z} {r} {g} {b}"));
                    copy = false;
                }
                v.count += 1;
            }
            "vt" => {
                let [s, t] = floats::<2>(&mut words)
                    .ok_or_else(|| err("malformed texture coordinate: expected `vt u v`".into()))?;
                if !s.is_finite() || !t.is_finite() {
                    return Err(err(format!("texture coordinate not finite: {rest}")));
                }
                vt.count += 1;
            }
            "vn" => {
                // Non-finite normals are allowed: they are regenerated like zero ones.
                floats::<3>(&mut words)
                    .ok_or_else(|| err("malformed normal: expected `vn x y z`".into()))?;
                vn.count += 1;
            }
            "f" => {
                let start = scan.corner_flags.len();
                let mut corners = 0;
                for word in words {
                    let mut parts = word.split('/');
                    let position = parts.next().unwrap_or("");
                    let uv = parts.next().filter(|s| !s.is_empty());
                    let normal = parts.next().filter(|s| !s.is_empty());
                    if parts.next().is_some() || position.is_empty() {
                        return Err(err(format!("malformed face corner '{word}'")));
                    }
                    v.check(position, number).map_err(err)?;
                    let mut flag = 0;
                    if let Some(uv) = uv {
                        vt.check(uv, number).map_err(err)?;
                        flag |= HAS_UV;
                    }
                    if let Some(normal) = normal {
                        vn.check(normal, number).map_err(err)?;
                        flag |= HAS_NORMAL;
                    }
                    scan.corner_flags.push(flag);
                    corners += 1;
                }
                if corners < 3 {
                    // Not handed to tobj, which would count an empty `f` as a face.
                    scan.corner_flags.truncate(start);
                    scan.non_faces += 1;
                    copy = false;
                } else {
                    scan.faces += 1;
                }
            }
            "l" | "p" => {
                // tobj would read a polyline of three or more points as a polygon.
                scan.non_faces += 1;
                copy = false;
            }
            "mtllib" | "usemtl" | "o" | "g" => {
                // tobj splits these at the first space only; a tab would lose the name.
                if rest.is_empty() {
                    match keyword {
                        "usemtl" => {
                            // What other loaders do: the faces after it get the default
                            // material, under a name no MTL line can define (it has a tab).
                            scan.warnings.push((
                                number,
                                "usemtl without a material name; the default material".into(),
                            ));
                            scan.text.push_str(NO_MATERIAL);
                            copy = false;
                        }
                        "mtllib" => {
                            scan.warnings.push((number, "mtllib without a file name".into()));
                            copy = false;
                        }
                        _ => {}
                    }
                } else {
                    if keyword == "usemtl" && !scan.usemtl.iter().any(|(n, _)| n == rest) {
                        scan.usemtl.push((rest.to_owned(), number));
                    }
                    scan.text.push_str(keyword);
                    scan.text.push(' ');
                    scan.text.push_str(rest);
                    copy = false;
                }
            }
            _ => {}
        }
        if copy {
            scan.text.push_str(line);
        }
        scan.text.push('\n');
    }
    let unresolved = [&v, &vt, &vn].into_iter().filter_map(Elements::first_unresolved);
    match unresolved.min_by_key(|(line, _)| *line) {
        Some((line, reason)) => Err((Some(line), reason)),
        None => Ok(scan),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Mesh, WHITE};

    fn load_str(obj: &str) -> Result<(Scene, LoadReport)> {
        load_obj_from_memory("test.obj", obj.as_bytes(), |_| None)
    }

    fn load_with(obj: &str, files: &[(&str, Vec<u8>)]) -> Result<(Scene, LoadReport)> {
        load_obj_from_memory("test.obj", obj.as_bytes(), |name| {
            files.iter().find(|(n, _)| *n == name).map(|(_, b)| b.clone())
        })
    }

    /// The line of an [`Error::Asset`], failing the test for any other result.
    fn asset_line(result: Result<(Scene, LoadReport)>) -> (PathBuf, Option<usize>, String) {
        match result {
            Err(Error::Asset { path, line, reason }) => (path, line, reason),
            Err(e) => panic!("expected an Asset error, got {e}"),
            Ok(_) => panic!("expected an Asset error, got a scene"),
        }
    }

    fn png(rgba: [u8; 4]) -> Vec<u8> {
        let image = image::RgbaImage::from_pixel(2, 1, image::Rgba(rgba));
        let mut bytes = Vec::new();
        image::DynamicImage::ImageRgba8(image)
            .write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
            .unwrap();
        bytes
    }

    fn triangle_area_z(mesh: &Mesh) -> f32 {
        mesh.indices
            .chunks(3)
            .map(|t| {
                let [a, b, c] =
                    [t[0], t[1], t[2]].map(|i| Vec3::from(mesh.vertices[i as usize].position));
                (b - a).cross(c - a).z / 2.0
            })
            .sum()
    }

    #[test]
    fn quad_without_mtl() {
        let (scene, report) = load_str("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n").unwrap();
        assert!(report.warnings.is_empty(), "{:?}", report.warnings);
        assert_eq!(scene.meshes.len(), 1);
        assert_eq!(scene.triangle_count(), 2);
        assert_eq!(scene.meshes[0].vertices.len(), 4);
        assert_eq!(scene.meshes[0].name, "test");
        assert_eq!(scene.materials.len(), 1);
        assert_eq!(scene.materials[0].diffuse, [0.8; 3]);
        assert!(!scene.materials[0].painted, "no material: a style's pigment paints it");
        assert_eq!(scene.lights, Lights::default());
        assert!(scene.meshes[0].vertices.iter().all(|v| v.normal == [0.0, 0.0, 1.0]));
    }

    const CUBE: &str = "mtllib cube.mtl\n\
        v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n\
        vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n\
        o box\nusemtl red\n\
        f 1/1 5/2 7/3 3/4\nf 2/1 4/2 8/3 6/4\nf 1/1 2/2 6/3 5/4\n\
        usemtl blue\n\
        f 3/1 7/2 8/3 4/4\nf 1/1 3/2 4/3 2/4\nf 5/1 6/2 8/3 7/4\n";

    const CUBE_MTL: &str =
        "newmtl red\nKa 0.2 0.4 0.6\nKd 0.9 0.1 0.1\nmap_Kd -s 1 1 1 tex\\a b.png\n\
        newmtl blue\nKd 0.1\nKa 0 0 0\nmap_Kd tex/a b.png\nmap_Ka missing.png\n";

    #[test]
    fn cube_with_materials_and_a_shared_texture() {
        let files =
            [("cube.mtl", CUBE_MTL.as_bytes().to_vec()), ("tex/a b.png", png([255, 0, 0, 255]))];
        let (scene, report) = load_with(CUBE, &files).unwrap();
        assert_eq!(scene.meshes.len(), 2);
        assert_eq!(scene.triangle_count(), 12);
        assert!(scene.meshes.iter().all(|m| m.vertices.len() == 12 && m.name == "box"));
        let [red, blue] = [0, 1].map(|i| &scene.materials[scene.meshes[i].material]);
        assert_eq!(red.name, "red");
        assert_eq!(red.diffuse, [0.9, 0.1, 0.1]);
        assert!(red.painted && blue.painted);
        assert!((red.ambient_factor - 0.4).abs() < 1e-6);
        assert_eq!(blue.diffuse, [0.1; 3], "Kd with one value is grey");
        assert_eq!(blue.ambient_factor, 1.0, "an all-zero Ka means 1");
        assert_eq!(scene.textures.len(), 1, "the texture used twice is loaded once");
        assert_eq!(red.diffuse_texture, Some(0));
        assert_eq!(blue.diffuse_texture, Some(0));
        assert_eq!(scene.textures[0].rgba8, [255, 0, 0, 255, 255, 0, 0, 255]);
        assert_eq!((scene.textures[0].width, scene.textures[0].height), (2, 1));
        assert_eq!(blue.ambient_texture, None);
        assert_eq!(report.warnings.len(), 1, "{:?}", report.warnings);
        assert!(report.warnings[0].contains("missing.png"));
        // uv (u, 1 - v) on the first corner of the first face: vt 1 = (0, 0).
        let first = scene.meshes[0].vertices[scene.meshes[0].indices[0] as usize];
        assert_eq!(first.uv, [0.0, 1.0]);
    }

    #[test]
    fn missing_mtllib_and_unknown_material_are_warnings() {
        let (scene, report) = load_str(&CUBE.replace("usemtl blue\n", "")).unwrap();
        assert_eq!(scene.meshes.len(), 1);
        assert_eq!(scene.materials[0].name, "default");
        assert_eq!(report.warnings.len(), 2, "{:?}", report.warnings);
        assert!(report.warnings[0].contains("cube.mtl"));
        assert!(report.warnings[1].contains("usemtl red"));
    }

    #[test]
    fn an_unnamed_newmtl_is_the_default_material_with_a_warning() {
        // Blender writes `newmtl` with no name for an unnamed material, and `usemtl` bare.
        let obj = "mtllib b.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n\
                   usemtl\nf 1 2 3\nusemtl red\nf 2 4 3\n";
        let mtl = "newmtl\nKd 0 1 0\nmap_Kd missing.png\nnewmtl red\nKd 1 0 0\n";
        let (scene, report) = load_with(obj, &[("b.mtl", mtl.as_bytes().to_vec())]).unwrap();
        let names: Vec<&str> =
            scene.meshes.iter().map(|m| &scene.materials[m.material].name[..]).collect();
        assert_eq!(names, ["default", "red"]);
        assert_eq!(scene.materials[scene.meshes[1].material].diffuse, [1.0, 0.0, 0.0]);
        assert!(!scene.materials[scene.meshes[0].material].painted);
        let unnamed: Vec<_> =
            report.warnings.iter().filter(|w| w.contains("newmtl without a name")).collect();
        assert_eq!(unnamed.len(), 1, "{:?}", report.warnings);
        assert!(unnamed[0].contains("b.mtl:1"), "{unnamed:?}");
        // Its texture is not looked for: nothing names the material.
        assert!(
            !report.warnings.iter().any(|w| w.contains("missing.png")),
            "{:?}",
            report.warnings
        );
    }

    #[test]
    fn concave_polygon_is_ear_clipped() {
        // An L shape whose first corner is the reflex one: tobj's fan would put a triangle over
        // the notch and one facing backwards.
        let obj = "v 1 1 0\nv 1 2 0\nv 0 2 0\nv 0 0 0\nv 2 0 0\nv 2 1 0\nf 1 2 3 4 5 6\n";
        let (scene, _) = load_str(obj).unwrap();
        let mesh = &scene.meshes[0];
        assert_eq!(mesh.indices.len(), 12);
        assert!((triangle_area_z(mesh) - 3.0).abs() < 1e-6);
        assert!(mesh.vertices.iter().all(|v| v.normal == [0.0, 0.0, 1.0]));
    }

    #[test]
    fn corners_without_normals_get_generated_ones() {
        // The file's only normal points down; the first triangle names none, so it must not
        // inherit it (tobj would copy it).
        let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 -7\nf 1 2 3\nf 1//1 2//1 3//1\n";
        let (scene, _) = load_str(obj).unwrap();
        let v = &scene.meshes[0].vertices;
        let idx = &scene.meshes[0].indices;
        assert_eq!(v[idx[0] as usize].normal, [0.0, 0.0, 1.0]);
        assert_eq!(v[idx[3] as usize].normal, [0.0, 0.0, -1.0]);
    }

    #[test]
    fn bare_usemtl_is_the_default_material() {
        let mtl = [("m.mtl", b"newmtl red\nKd 1 0 0\n".to_vec())];
        let obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nusemtl red\nf 1 2 3\n\
                   usemtl\nf 1 3 4\n";
        let (scene, report) = load_with(obj, &mtl).unwrap();
        let names: Vec<&str> =
            scene.meshes.iter().map(|m| &scene.materials[m.material].name[..]).collect();
        assert_eq!(names, ["red", "default"]);
        assert_eq!(report.warnings.len(), 1, "{:?}", report.warnings);
        assert!(
            report.warnings[0].contains(":8: usemtl without a material name"),
            "{:?}",
            report.warnings
        );
    }

    #[test]
    fn utf16_and_utf8_byte_order_marks_are_decoded() {
        let obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nusemtl red\nf 1 2 3\n";
        let mtl = "newmtl red\nKd 1 0 0\n";
        let utf16 = |text: &str, big: bool| -> Vec<u8> {
            let mut bytes = if big { vec![0xFE, 0xFF] } else { vec![0xFF, 0xFE] };
            for unit in text.encode_utf16() {
                bytes.extend(if big { unit.to_be_bytes() } else { unit.to_le_bytes() });
            }
            bytes
        };
        for (obj, mtl) in [
            (utf16(obj, false), utf16(mtl, false)),
            (utf16(obj, true), mtl.as_bytes().to_vec()),
            ([&[0xEF, 0xBB, 0xBF][..], obj.as_bytes()].concat(), mtl.as_bytes().to_vec()),
        ] {
            let (scene, report) =
                load_obj_from_memory("bom.obj", &obj, |n| (n == "m.mtl").then(|| mtl.clone()))
                    .unwrap();
            assert_eq!(scene.triangle_count(), 1);
            assert_eq!(scene.materials[0].diffuse, [1.0, 0.0, 0.0], "{:?}", report.warnings);
            let utf16_warnings = report.warnings.iter().filter(|w| w.contains("UTF-16")).count();
            assert_eq!(utf16_warnings, usize::from(obj[0] != 0xEF) + usize::from(mtl[0] == 0xFF));
        }
    }

    #[test]
    fn negative_indices_tabs_and_crlf() {
        let obj = "v\t0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\ng\tpanel\r\nf -3 -2 -1\r\n";
        let (scene, _) = load_str(obj).unwrap();
        assert_eq!(scene.triangle_count(), 1);
        assert_eq!(scene.meshes[0].name, "panel");
    }

    #[test]
    fn broken_lines_are_errors_with_their_line() {
        let cases = [
            ("v 0 0 0\nv 1 x 0\n", 2),
            ("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 9\n", 4),
            ("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 0\n", 4),
            ("v 0 0 0\nv 1 0 0\nv 1 1 0\nf -4 -2 -1\n", 4),
            ("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1/1 2/1 3/1\n", 4),
            ("v 0 0 0\nv 1 0 0\nv 1 1 0\nvn 0 0 1\nf 1//1 2//2 3//1\n", 5),
            ("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1/2/3/4 2 3\n", 4),
            ("v 0 0 0\nv 1 0 0\nv 1e39 1 0\nf 1 2 3\n", 3),
            ("v 0 0 0\nv 1 0 nan\n", 2),
            ("v 0 0 0\nvt 0 inf\n", 2),
            ("v 0 0 0 0\n", 1),
            ("v 0 0\n", 1),
            ("vn 0 0\n", 1),
            ("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 three\n", 4),
            ("v 0 0 0\nv 1 0 0\n\u{0}v 1 1 0\nf 1 2 3\n", 3),
        ];
        for (obj, line) in cases {
            let (path, at, reason) = asset_line(load_str(obj));
            assert_eq!(path, Path::new("test.obj"));
            assert_eq!(at, Some(line), "{obj:?}: {reason}");
            assert!(!reason.contains('\n'));
        }
    }

    #[test]
    fn vertex_colours_on_some_vertices_only() {
        let obj = "v 0 0 0 1 0 0\nv 1 0 0\nv 1 1 0 0 0 1\nv 0 1 0 2\nf 1 2 3 4\nf\n";
        let (scene, _) = load_str(obj).unwrap();
        assert_eq!(scene.triangle_count(), 2);
        let vertices = &scene.meshes[0].vertices;
        let color_at = |p: [f32; 3]| vertices.iter().find(|v| v.position == p).map(|v| v.color);
        // The `w` of the fourth vertex divides it.
        assert_eq!(color_at([0.0, 0.5, 0.0]), Some(WHITE));
        // The colours are the diffuse colour: the material is white, the vertices carry them
        // sRGB-encoded; a vertex without one is white.
        assert_eq!(color_at([0.0, 0.0, 0.0]), Some([255, 0, 0, 255]));
        assert_eq!(color_at([1.0, 0.0, 0.0]), Some(WHITE));
        assert_eq!(color_at([1.0, 1.0, 0.0]), Some([0, 0, 255, 255]));
        assert_eq!(scene.materials[scene.meshes[0].material].diffuse, [1.0; 3]);
        // Half of linear 1 is sRGB 188; out of range is clamped.
        let (scene, _) = load_str("v 0 0 0 0.5 2 -1\nv 1 0 0\nv 1 1 0\nf 1 2 3\n").unwrap();
        let first = scene.meshes[0].vertices.iter().find(|v| v.position == [0.0; 3]);
        assert_eq!(first.map(|v| v.color), Some([188, 255, 0, 255]));
        // A material says otherwise: its colour, not the vertices'.
        let mtl = [("m.mtl", b"newmtl m\nKd 0.5 0.5 0.5\n".to_vec())];
        let (scene, _) = load_with(&format!("mtllib m.mtl\nusemtl m\n{obj}"), &mtl).unwrap();
        assert!(scene.meshes[0].vertices.iter().all(|v| v.color == WHITE));
        assert_eq!(scene.materials[0].diffuse, [0.5; 3]);
        assert!(load_str("v 0 0 0 1 0 x\nv 1 0 0\nv 1 1 0\nf 1 2 3\n").is_err());
    }

    #[test]
    fn forward_references_resolve_at_the_end() {
        let (scene, _) = load_str("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 1 1 0\n").unwrap();
        assert_eq!(scene.triangle_count(), 1);
    }

    #[test]
    fn files_without_faces_are_errors() {
        for obj in ["", "\n\n# nothing\n", "v 0 0 0\nv 1 0 0\nl 1 2\n", "v 0 0 0\np 1\nf 1 1\n"] {
            let (_, line, reason) = asset_line(load_str(obj));
            assert_eq!(line, None);
            assert!(reason.contains("no faces"), "{reason}");
        }
        let (_, _, reason) = asset_line(load_str("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"));
        assert!(reason.contains("degenerate"), "{reason}");
    }

    #[test]
    fn malformed_mtl_is_an_error_naming_it() {
        for (mtl, line) in [("newmtl red\nKd 1 2\n", Some(2)), ("newmtl red\nKd\n", Some(2))] {
            let files = [("cube.mtl", mtl.as_bytes().to_vec())];
            let (path, at, _) = asset_line(load_with(CUBE, &files));
            assert_eq!(path, Path::new("cube.mtl"));
            assert_eq!(at, line);
        }
        // Unused statements that tobj cannot parse are dropped, not fatal.
        let mtl = "newmtl red\nNs x\nillum 2.5\nKs 1 2\nKd spectral a.rfl\n";
        let files = [("cube.mtl", mtl.as_bytes().to_vec())];
        let (scene, report) = load_with(CUBE, &files).unwrap();
        assert_eq!(scene.materials[0].diffuse, [0.8; 3]);
        assert!(report.warnings.iter().any(|w| w.contains("spectral")));
    }

    #[test]
    fn unreadable_texture_falls_back() {
        let mtl = "newmtl red\nmap_Kd broken.png\n";
        let files = [("cube.mtl", mtl.as_bytes().to_vec()), ("broken.png", b"not a png".to_vec())];
        let (scene, report) = load_with(CUBE, &files).unwrap();
        assert!(scene.textures.is_empty());
        assert_eq!(scene.materials[0].diffuse_texture, None);
        assert!(report.warnings.iter().any(|w| w.contains("broken.png")), "{:?}", report.warnings);
    }

    #[test]
    fn texture_options_are_skipped() {
        assert_eq!(texture_file_name("a.png"), "a.png");
        assert_eq!(texture_file_name("fuze uv.jpg"), "fuze uv.jpg");
        assert_eq!(texture_file_name("-s 1 1 1 -o 0.5 dir\\x y.png"), "dir/x y.png");
        assert_eq!(texture_file_name("-s 2 tex.png"), "tex.png");
        assert_eq!(texture_file_name("-clamp on -bm 0.3 -mm 0 1 t.jpg"), "t.jpg");
        assert_eq!(texture_file_name("-s"), "");
    }

    #[test]
    fn random_bytes_never_panic() {
        // A fixed linear congruential generator: reproducible garbage, binary and text-like.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 33) as u32
        };
        let alphabet = b"vtnf/-0123456789 .e\n\n#lgo";
        for round in 0..300 {
            let len = (next() % 400) as usize;
            let bytes: Vec<u8> = if round % 2 == 0 {
                (0..len).map(|_| next() as u8).collect()
            } else {
                (0..len).map(|_| alphabet[next() as usize % alphabet.len()]).collect()
            };
            if let Err(e) = load_obj_from_memory("random.obj", &bytes, |_| None) {
                assert!(matches!(e, Error::Asset { .. }), "{e}");
            }
            let files = [("m.mtl", bytes.clone())];
            let _ =
                load_with("mtllib m.mtl\nusemtl x\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", &files);
        }
    }

    #[test]
    fn missing_file_is_an_asset_error() {
        let path = Path::new("/nonexistent/gongbi/model.obj");
        match load_obj(path) {
            Err(Error::Asset { path: p, line: None, reason }) => {
                assert_eq!(p, path);
                assert!(reason.contains("cannot read"));
            }
            other => panic!("{:?}", other.map(|_| ())),
        }
    }

    /// The shared third-party models (SPEC's `../shared/models`), when present.
    fn shared_models() -> Option<PathBuf> {
        let dir = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/models"));
        if dir.is_dir() {
            Some(dir)
        } else {
            eprintln!("skipping: {} not found", dir.display());
            None
        }
    }

    fn obj_files(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else { return };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                obj_files(&path, out);
            } else if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("obj")) {
                out.push(path);
            }
        }
    }

    #[test]
    fn every_shared_model_loads_or_fails_cleanly() {
        let Some(dir) = shared_models() else { return };
        let mut files = Vec::new();
        // Every model the manifest lists (the first `.obj` of each table row), and every other
        // OBJ in the folder.
        if let Ok(manifest) = std::fs::read_to_string(dir.join("MANIFEST.md")) {
            for row in manifest.lines().filter(|l| l.starts_with("| ") && l.contains(".obj")) {
                let cell = row.trim_start_matches("| ").split(" |").next().unwrap_or("");
                if let Some(name) = cell.split_whitespace().find(|w| w.ends_with(".obj")) {
                    files.push(dir.join(name));
                }
            }
        }
        assert!(files.len() >= 13, "the manifest lists 13 models");
        obj_files(&dir, &mut files);
        files.sort();
        files.dedup();
        for file in &files {
            match load_obj(file) {
                Ok((scene, report)) => {
                    assert!(scene.triangle_count() > 0);
                    for mesh in &scene.meshes {
                        assert!(mesh.material < scene.materials.len());
                        assert!(mesh.indices.iter().all(|&i| (i as usize) < mesh.vertices.len()));
                        for v in &mesh.vertices {
                            let n = Vec3::from(v.normal);
                            assert!(Vec3::from(v.position).is_finite() && v.curvature.is_finite());
                            assert!(
                                (n.length() - 1.0).abs() < 1e-4,
                                "{}: normal {n}",
                                file.display()
                            );
                        }
                    }
                    eprintln!(
                        "{}: {} triangles, {} meshes, {} materials, {} textures, {} warnings",
                        file.display(),
                        scene.triangle_count(),
                        scene.meshes.len(),
                        scene.materials.len(),
                        scene.textures.len(),
                        report.warnings.len()
                    );
                }
                Err(Error::Asset { path, line, reason }) => {
                    assert_eq!(&path, file, "the error names the file");
                    eprintln!("{}:{line:?}: {reason}", path.display());
                }
                Err(e) => panic!("{}: not an Asset error: {e}", file.display()),
            }
        }
    }

    #[test]
    fn shared_models_match_the_manifest() {
        let Some(dir) = shared_models() else { return };
        let load = |name: &str| load_obj(&dir.join(name));
        let (path, line, _) = asset_line(load("odd/tobj/invalid_index.obj"));
        assert!(path.ends_with("invalid_index.obj"));
        assert_eq!(line, Some(12));
        asset_line(load("odd/tobj/lines.obj"));

        let (scene, report) = load("odd/trimesh/polygonfaces.obj").unwrap();
        assert_eq!(scene.triangle_count(), 3);
        assert!(report.warnings.iter().any(|w| w.contains("surface.mtl")));

        let (scene, report) = load("fuze/fuze.obj").unwrap();
        assert_eq!(scene.textures.len(), 1, "{:?}", report.warnings);
        assert!(scene.textures[0].name.ends_with("fuze uv.jpg"));
        assert!((scene.materials[0].ambient_factor - 0.2).abs() < 1e-6);

        let (scene, _) = load("cornell-box/CornellBox-Original.obj").unwrap();
        assert_eq!(scene.materials.len(), 8);
        // Its MTL names three textures that tobj's repository does not ship: fallbacks.
        let (scene, report) = load("cornell-box/tobj_cornell_box.obj").unwrap();
        assert_eq!(report.warnings.len(), 3, "{:?}", report.warnings);
        assert!(report.warnings.iter().all(|w| w.contains("texture")));
        assert!(report.warnings.iter().any(|w| w.contains("this diffuse texture has spaces.jpg")));
        assert!(scene.materials.iter().all(|m| m.name != "default"));

        let (scene, _) = load("bunny/stanford-bunny.obj").unwrap();
        assert_eq!(scene.triangle_count(), 69_451);
        let (scene, _) = load("odd/tobj/quad.obj").unwrap();
        assert_eq!(scene.triangle_count(), 5);
    }
}
