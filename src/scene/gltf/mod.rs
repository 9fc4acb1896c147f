//! glTF 2.0 loading (`.gltf` with its buffers and images, `.glb`) into a [`Scene`], on the
//! `gltf` crate (cargo feature `gltf`, on by default).
//!
//! One way to fill a [`Scene`], as [`crate::scene::obj`] is another; no glTF type appears in the
//! public API beyond [`load_gltf`] and its variants.
//!
//! **What is read** (SPEC §6):
//! - **The scene**: the file's default scene, else its first, else every root node; its node
//!   hierarchy's world transforms. Each (mesh, primitive) is preprocessed once by
//!   [`build_mesh`] (welding, normals, curvature) into one [`Mesh`] in its own coordinates,
//!   and each node that uses it adds its world matrix to [`Mesh::instances`]: the renderer
//!   uploads the mesh once and draws it once per node (a mesh drawn once where it is has no
//!   instance). A node whose matrix is singular is skipped with a warning.
//! - **Primitives**: every triangle primitive; strips and fans become triangles; points and
//!   lines are skipped, said once. Index types u8, u16 and u32, or none; sparse accessors;
//!   KHR_mesh_quantization's integer positions, normals and texture coordinates (normalised or
//!   not, as gltfpack writes them; a file may require the extension).
//!   EXT_meshopt_compression's compressed buffer views (`gltfpack -c` and `-cc`: the vertex
//!   and index codecs, the octahedral, quaternion and exponential filters), decoded before
//!   anything reads them (`meshopt`), their decoded bytes within [`LoadLimits::max_model_bytes`].
//!   `NORMAL` where given, else generated at [`DEFAULT_SMOOTH_ANGLE_DEG`] as the OBJ path does
//!   (glTF asks for flat normals; the angle rule is flat across every sharp edge and smooth
//!   across a scan's fine facets, which a painting needs). Zero, NaN or infinite normals are
//!   replaced the same way. `COLOR_0` multiplies the base colour.
//! - **Materials**: `baseColorFactor` × `baseColorTexture` (sRGB) is `c_d`, with the texture
//!   coordinate set the material names and the base colour's KHR_texture_transform (offset,
//!   rotation, scale, its own `texCoord`; gltfpack dequantises coordinates with it), applied
//!   to the coordinates at load, so the occlusion texture reads them transformed too; `occlusionTexture`'s R channel, weighted by its
//!   `strength`, is `k_a` (the paper's ambient factor is an occlusion term; the texture is
//!   stored grey, which the ambient texture's luminance reads back as R). A material's name
//!   (else `material N`) is what per-material styles and ambient overrides use. A primitive
//!   without a material gets [`Material::default`], as an OBJ mesh without one does. A
//!   sampler's nearest magnification filter is kept; wrap modes are not (textures repeat).
//! - **Cameras**: the perspective cameras of the scene's nodes, in the order the hierarchy is
//!   walked (depth first), are in [`LoadReport::cameras`]; an infinite far plane becomes one
//!   past the scene. The file's aspect ratio is not used (the output's is).
//!
//! **Ignored**, because a toon painting does not use them: metallic, roughness, normal maps,
//! emission, alpha modes, skins (a skinned mesh is drawn in its bind
//! pose), morph targets and animations, lights (the scene gets [`Lights::default`]), and
//! extensions a file uses without requiring them (named once in a warning). Orthographic
//! cameras are skipped with a warning (gongbi's cameras are perspective). A `POSITION`
//! accessor without the `min` and `max` the format requires, as exporters often write, is read
//! with a warning: gongbi bounds the positions it reads, never by those.
//!
//! **Refused**, each an [`Error::Asset`] naming the file, in one line, never a panic: glTF 1.0;
//! an extension in `extensionsRequired` other than [`IMPLEMENTED_EXTENSIONS`] (Draco,
//! KHR_materials_variants, …, named); a meshopt-compressed view that does not decode, or whose
//! parameters the extension does not allow (named); JSON that is
//! not glTF 2.0 (wrong types, out-of-range references, the `gltf` crate's validation); a
//! missing or short buffer; an accessor or buffer view out of its buffer's range, or of a type
//! its attribute cannot have; an index past the vertices; a node cycle; NaN or infinite
//! positions or node transforms; a URI that is neither a relative path nor base64 data; more
//! triangles than [`LoadLimits::max_triangles`]; a scene with nothing to draw. Every file is
//! read with [`crate::scene::files::read_regular`] within [`LoadLimits`]; every accessor is checked
//! against its buffer's real size before anything is read from it.

mod files;
mod materials;
mod meshopt;

use files::*;
use std::collections::HashMap;
use std::path::Path;

use ::gltf::accessor::{DataType, Dimensions};
use ::gltf::mesh::Mode;
use ::gltf::{Accessor, Document, Semantic};
use base64::Engine as _;
use glam::{Affine2, DMat4, DVec3, Mat2, Vec2, Vec3};

use crate::error::{Error, Result};
use crate::scene::camera::{corners, Camera};
use crate::scene::files::{
    over_limit, read_regular, LoadLimits, ReadFile, IMAGE_LIMIT, MODEL_LIMIT,
};
use crate::scene::geometry::{build_mesh, Corner, IndexedMesh, DEFAULT_SMOOTH_ANGLE_DEG};
use crate::scene::obj::{decode_texture, LoadReport};
use crate::scene::{
    Bounds, Filter, Lights, Material, Mesh, Scene, Texture, MAX_COORDINATE, MIN_EXTENT,
};

/// Loads a `.gltf` or `.glb` file, its buffers and its images (URIs relative to the file), as
/// the module docs say, within the default [`LoadLimits`].
///
/// Errors: [`Error::Asset`] naming the file, for everything the module docs list as refused.
pub fn load_gltf(path: &Path) -> Result<(Scene, LoadReport)> {
    load_gltf_with_limits(path, &LoadLimits::default())
}

/// [`load_gltf`] within `limits`: only regular files are read, the model and its buffers each
/// within [`LoadLimits::max_model_bytes`], images within [`LoadLimits::max_image_bytes`] and
/// [`LoadLimits::max_texture_pixels`] (an image over them is a warning and the material is
/// used without it), the scene within [`LoadLimits::max_triangles`].
pub fn load_gltf_with_limits(path: &Path, limits: &LoadLimits) -> Result<(Scene, LoadReport)> {
    let bytes = read_regular(path, limits.max_model_bytes, MODEL_LIMIT)
        .map_err(|e| Error::asset(path, format!("cannot read the file: {e}")))?;
    let read = |p: &Path, limit: u64, raise: &str| read_regular(p, limit, raise);
    load(path, &bytes, &read, limits)
}

/// Loads a glTF file held in memory. `name` is used in messages and as the file's path: the
/// external files its URIs name are asked of `files` by their path relative to `name`'s
/// folder, with `/` separators (e.g. `"mesh.bin"` for `name = "scene.gltf"`); `files` returns
/// `None` for a file it does not have. Within `limits`, as [`load_gltf_with_limits`].
pub fn load_gltf_from_memory(
    name: &str,
    bytes: &[u8],
    files: impl Fn(&str) -> Option<Vec<u8>>,
    limits: &LoadLimits,
) -> Result<(Scene, LoadReport)> {
    crate::scene::files::check_model_size(name, bytes.len(), limits)?;
    let read = crate::scene::files::in_memory(files);
    load(Path::new(name), bytes, &read, limits)
}

fn load(
    path: &Path,
    bytes: &[u8],
    read: &ReadFile,
    limits: &LoadLimits,
) -> Result<(Scene, LoadReport)> {
    let refuse = |reason: String| Error::asset(path, reason);
    // The `gltf` crate is not known to panic on any input once the checks here have passed;
    // this is the last line of defence for a backend that must not bring its host down.
    let loaded = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let mut report = LoadReport::default();
        let (document, blob) = parse(path, bytes, &mut report)?;
        let dir = path.parent().unwrap_or(Path::new(""));
        let files = Files { dir, read, limits };
        let buffers = load_buffers(&document, blob, &files)?;
        let (document, buffers) = meshopt::decode(document, buffers, limits.max_model_bytes)?;
        let loader = Loader {
            path,
            files,
            document: &document,
            buffers: &buffers,
            report,
            scene: Scene { lights: Lights::default(), ..Scene::default() },
            materials: HashMap::new(),
            textures: HashMap::new(),
            built: HashMap::new(),
            skipped_primitives: 0,
        };
        loader.run()
    }));
    match loaded {
        Ok(result) => result.map_err(refuse),
        Err(_) => Err(refuse("the glTF reader failed on this file".into())),
    }
}

/// A reason for refusing the file, in one line (the caller names the file).
type Refusal = String;

/// The document and its binary chunk, once the version and required extensions are known to
/// be ones gongbi reads; extensions used but not required are a warning.
fn parse(
    path: &Path,
    bytes: &[u8],
    report: &mut LoadReport,
) -> std::result::Result<(Document, Option<Vec<u8>>), Refusal> {
    check_version(bytes)?;
    let not_gltf = |e| format!("not valid glTF 2.0: {e}");
    let ::gltf::Gltf { document, blob } =
        ::gltf::Gltf::from_slice_without_validation(bytes).map_err(not_gltf)?;
    let mut root = document.into_json();
    // Extensions gongbi reads itself, which the `gltf` crate's validation does not know.
    root.extensions_required.retain(|e| !IMPLEMENTED_EXTENSIONS.contains(&e.as_str()));
    root.extensions_used.retain(|e| !IMPLEMENTED_EXTENSIONS.contains(&e.as_str()));
    // gltf-json's validation indexes the accessors by POSITION before it checks the index.
    let mut unbounded = std::collections::BTreeSet::new();
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let position = ::gltf::json::validation::Checked::Valid(Semantic::Positions);
            if let Some(a) = primitive.attributes.get(&position) {
                let Some(accessor) = root.accessors.get(a.value()) else {
                    return Err(format!(
                        "mesh {m} primitive {p}: POSITION names accessor {}, which does not exist",
                        a.value()
                    ));
                };
                if accessor.min.is_none() || accessor.max.is_none() {
                    unbounded.insert(a.value());
                }
            }
        }
    }
    // A POSITION accessor must have its min and max, and often has not (three.js and assimp
    // read such files): gongbi never reads them (it bounds the positions it reads), so the
    // validation is given zeros in their place, and the file a warning.
    for &a in &unbounded {
        let accessor = &mut root.accessors[a];
        let zeros = ::gltf::json::Value::from(vec![0.0f32; 3]);
        accessor.min.get_or_insert_with(|| zeros.clone());
        accessor.max.get_or_insert(zeros);
        report.warn(format!(
            "{}: accessor {a} (POSITION) has no min/max; the bounds are computed from its \
             positions",
            path.display()
        ));
    }
    let document = Document::from_json(root).map_err(|e| match e {
        ::gltf::Error::Validation(errors) => {
            // The crate's validation refuses extensions it does not know; name them as ours.
            let required: Vec<String> = errors
                .iter()
                .filter_map(|(at, _)| {
                    let at = at.to_string();
                    let name = at.strip_prefix("extensionsRequired")?.split('"').nth(1)?;
                    Some(name.to_owned())
                })
                .collect();
            if !required.is_empty() {
                return format!(
                    "requires the extension(s) {}, which gongbi does not implement",
                    required.join(", ")
                );
            }
            let shown: Vec<String> =
                errors.iter().take(3).map(|(at, e)| format!("{at}: {e}")).collect();
            let more = match errors.len() {
                n if n > 3 => format!(" (and {} more)", n - 3),
                _ => String::new(),
            };
            format!("not valid glTF 2.0: {}{more}", shown.join("; "))
        }
        e => not_gltf(e),
    })?;
    let version = &document.as_json().asset.version;
    if !version.starts_with("2.") {
        return Err(format!("glTF {version} is not supported (gongbi reads glTF 2.0)"));
    }
    let required: Vec<&str> = document.extensions_required().collect();
    if !required.is_empty() {
        return Err(format!(
            "requires the extension(s) {}, which gongbi does not implement",
            required.join(", ")
        ));
    }
    let used: Vec<&str> = document.extensions_used().collect();
    if !used.is_empty() {
        report.warn(format!(
            "{}: ignored the extension(s) {} (the file does not require them)",
            path.display(),
            used.join(", ")
        ));
    }
    Ok((document, blob))
}

/// The extensions gongbi implements: a file may require them.
pub const IMPLEMENTED_EXTENSIONS: &[&str] =
    &["KHR_mesh_quantization", meshopt::EXTENSION, "KHR_texture_transform"];

/// One load's state: the document, its buffers, and what has been converted so far.
struct Loader<'a> {
    path: &'a Path,
    files: Files<'a>,
    document: &'a Document,
    buffers: &'a [Vec<u8>],
    report: LoadReport,
    scene: Scene,
    /// Scene material of each glTF material (`None`: the default material), the texture
    /// coordinate set it reads, and its coordinates' KHR_texture_transform.
    materials: HashMap<Option<usize>, (usize, u32, Affine2)>,
    /// Scene texture of each (glTF image, occlusion strength bits or `None` for colour).
    textures: HashMap<(usize, Option<u32>), Option<usize>>,
    /// The scene mesh of each (mesh, primitive), built on its first use, and its bounds in its
    /// own coordinates (`None`: it draws nothing); each node that uses it adds an instance.
    built: HashMap<(usize, usize), Option<(usize, Bounds)>>,
    skipped_primitives: usize,
}

impl<'a> Loader<'a> {
    fn run(mut self) -> std::result::Result<(Scene, LoadReport), Refusal> {
        let placements = self.walk()?;
        let triangles: u64 = placements
            .iter()
            .filter_map(|p| p.mesh)
            .map(|m| self.triangles_of(m))
            .sum::<std::result::Result<u64, Refusal>>()?;
        if triangles > self.files.limits.max_triangles {
            return Err(format!(
                "{triangles} triangles, over the limit of {} (raise it with --max-triangles, or \
                 LoadLimits::max_triangles)",
                self.files.limits.max_triangles
            ));
        }
        let mut cameras = Vec::new();
        for placement in &placements {
            if let Some(mesh) = placement.mesh {
                self.place_mesh(mesh, placement)?;
            }
            if let Some(camera) = placement.camera {
                cameras.push((camera, placement.world));
            }
        }
        // A mesh drawn once where it is needs no instance (and draws with the plain pipeline).
        for mesh in &mut self.scene.meshes {
            if mesh.instances == [glam::Mat4::IDENTITY] {
                mesh.instances.clear();
            }
        }
        if self.skipped_primitives > 0 {
            let message = format!(
                "{}: skipped {} point or line primitive(s) (only triangles are drawn)",
                self.file(),
                self.skipped_primitives
            );
            self.report.warn(message);
        }
        if self.scene.meshes.is_empty() {
            let skipped = match self.skipped_primitives {
                0 => String::new(),
                n => format!("{n} point or line primitive(s) skipped; "),
            };
            return Err(format!(
                "the scene has nothing to draw ({skipped}no triangles with any area)"
            ));
        }
        let extent = self.scene.bounds().map_or(0.0, |b| b.diagonal());
        if extent < MIN_EXTENT {
            return Err(format!(
                "the model is {extent:e} across; gongbi draws models from {MIN_EXTENT:e}"
            ));
        }
        for (camera, world) in cameras {
            self.add_camera(camera, world);
        }
        Ok((self.scene, self.report))
    }

    /// The file, as the report's lines name it.
    fn file(&self) -> String {
        self.path.display().to_string()
    }

    /// The scene's nodes with their world matrices, depth first; a cycle or a node reached
    /// twice is refused.
    fn walk(&self) -> std::result::Result<Vec<Placement>, Refusal> {
        let roots: Vec<usize> =
            match self.document.default_scene().or_else(|| self.document.scenes().next()) {
                Some(scene) => scene.nodes().map(|n| n.index()).collect(),
                None => {
                    let mut child = vec![false; self.document.nodes().len()];
                    for node in self.document.nodes() {
                        for c in node.children() {
                            child[c.index()] = true;
                        }
                    }
                    (0..child.len()).filter(|&i| !child[i]).collect()
                }
            };
        let nodes: Vec<::gltf::Node> = self.document.nodes().collect();
        let mut seen = vec![false; nodes.len()];
        let mut out = Vec::new();
        let mut stack: Vec<(usize, DMat4)> =
            roots.iter().rev().map(|&i| (i, DMat4::IDENTITY)).collect();
        while let Some((i, parent)) = stack.pop() {
            if std::mem::replace(&mut seen[i], true) {
                return Err(format!(
                    "node {i} is reached twice: the node hierarchy has a cycle or a node with two \
                     parents"
                ));
            }
            let node = &nodes[i];
            let local = glam::Mat4::from_cols_array_2d(&node.transform().matrix()).as_dmat4();
            if !local.is_finite() {
                return Err(format!("node {i} has a NaN or infinite transform"));
            }
            let world = parent * local;
            out.push(Placement {
                node: i,
                world,
                mesh: node.mesh().map(|m| m.index()),
                camera: node.camera().map(|c| c.index()),
            });
            for child in node.children().collect::<Vec<_>>().into_iter().rev() {
                stack.push((child.index(), world));
            }
        }
        Ok(out)
    }

    /// The triangles mesh `m` will give (before degenerate ones are dropped).
    fn triangles_of(&self, m: usize) -> std::result::Result<u64, Refusal> {
        let mesh = self.document.meshes().nth(m).ok_or("a mesh index out of range")?;
        Ok(mesh
            .primitives()
            .map(|p| {
                let corners = p
                    .indices()
                    .map(|a| a.count())
                    .or_else(|| p.get(&Semantic::Positions).map(|a| a.count()))
                    .unwrap_or(0) as u64;
                match p.mode() {
                    Mode::Triangles => corners / 3,
                    Mode::TriangleStrip | Mode::TriangleFan => corners.saturating_sub(2),
                    _ => 0,
                }
            })
            .sum())
    }

    /// Adds `placement` as an instance of mesh `m`'s primitives, each built and added to the
    /// scene on its first use.
    fn place_mesh(&mut self, m: usize, placement: &Placement) -> std::result::Result<(), Refusal> {
        let world = placement.world;
        // The renderer's instances are f32: judged as they will be drawn.
        let instance = world.as_mat4();
        match crate::scene::instance_problem(&instance) {
            None => {}
            Some("singular") => {
                let message = format!(
                    "{}: node {} scales its mesh to nothing; it is not drawn",
                    self.file(),
                    placement.node
                );
                self.report.warn(message);
                return Ok(());
            }
            Some(problem) => {
                return Err(format!("node {}'s world matrix is {problem}", placement.node));
            }
        }
        let count = self.document.meshes().nth(m).map_or(0, |mesh| mesh.primitives().len());
        for p in 0..count {
            if !self.built.contains_key(&(m, p)) {
                let built = self.build_primitive(m, p)?.and_then(|mesh| {
                    let positions = mesh.vertices.iter().map(|v| Vec3::from(v.position));
                    let bounds = Bounds::of_points(positions)?;
                    self.scene.meshes.push(mesh);
                    Some((self.scene.meshes.len() - 1, bounds))
                });
                self.built.insert((m, p), built);
            }
            let Some((index, local)) = self.built[&(m, p)] else { continue };
            let far = corners(&local).any(|c| {
                let placed = world.transform_point3(c.as_dvec3());
                !placed.abs().max_element().le(&f64::from(MAX_COORDINATE))
            });
            let mesh = &mut self.scene.meshes[index];
            if far {
                return Err(format!(
                    "node {} places mesh {m} beyond ±{MAX_COORDINATE:e} (gongbi's range)",
                    placement.node
                ));
            }
            mesh.instances.push(instance);
        }
        Ok(())
    }

    /// Primitive `p` of mesh `m` as a mesh in its own coordinates; `None` when it draws
    /// nothing (points, lines, no triangles with any area).
    fn build_primitive(
        &mut self,
        m: usize,
        p: usize,
    ) -> std::result::Result<Option<Mesh>, Refusal> {
        let document = self.document;
        let mesh = document.meshes().nth(m).ok_or("a mesh index out of range")?;
        let primitive = mesh.primitives().nth(p).ok_or("a primitive index out of range")?;
        let name = match mesh.name() {
            Some(name) if mesh.primitives().len() > 1 => format!("{name}/{p}"),
            Some(name) => name.to_owned(),
            None => format!("mesh {m}/{p}"),
        };
        let what = format!("mesh {m} primitive {p}");
        if !matches!(primitive.mode(), Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan) {
            self.skipped_primitives += 1;
            return Ok(None);
        }
        let Some(positions) = primitive.get(&Semantic::Positions) else {
            let message = format!("{}: {what} has no POSITION; it is not drawn", self.file());
            self.report.warn(message);
            return Ok(None);
        };
        let (material, uv_set, uv_transform) = self.material(primitive.material())?;

        let buffers = self.buffers;
        let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| d.as_slice()));
        // Floats, or (KHR_mesh_quantization) integers, normalised or not.
        let integers = [DataType::I8, DataType::U8, DataType::I16, DataType::U16];
        let any = [DataType::F32, DataType::I8, DataType::U8, DataType::I16, DataType::U16];
        self.check(&positions, &[Dimensions::Vec3], &any, "POSITION")?;
        let positions: Vec<Vec3> = if positions.data_type() == DataType::F32 {
            reader.read_positions().ok_or("POSITION has no data")?.map(Vec3::from).collect()
        } else {
            self.read_integers::<3>(&positions)?.into_iter().map(Vec3::from).collect()
        };
        let vertices = positions.len();
        let normals: Vec<Vec3> = match primitive.get(&Semantic::Normals) {
            Some(a) => {
                let types = [DataType::F32, DataType::I8, DataType::I16];
                self.check(&a, &[Dimensions::Vec3], &types, "NORMAL")?;
                match a.data_type() {
                    DataType::F32 => {
                        reader.read_normals().ok_or("NORMAL has no data")?.map(Vec3::from).collect()
                    }
                    _ => self.read_integers::<3>(&a)?.into_iter().map(Vec3::from).collect(),
                }
            }
            None => Vec::new(),
        };
        let uvs: Vec<Vec2> = match primitive.get(&Semantic::TexCoords(uv_set)) {
            Some(a) => {
                self.check(&a, &[Dimensions::Vec2], &any, "TEXCOORD")?;
                // The crate reads floats and normalised u8 and u16; the rest is quantised.
                let uvs: Vec<[f32; 2]> = if a.data_type() == DataType::F32
                    || (a.normalized() && matches!(a.data_type(), DataType::U8 | DataType::U16))
                {
                    let read = reader.read_tex_coords(uv_set).ok_or("TEXCOORD has no data")?;
                    read.into_f32().collect()
                } else {
                    debug_assert!(integers.contains(&a.data_type()));
                    self.read_integers::<2>(&a)?
                };
                // The base colour texture's KHR_texture_transform (gltfpack's dequantisation of
                // the coordinates), then: glTF's (0, 0) is the image's top left; IndexedMesh
                // takes OBJ's bottom left.
                uvs.into_iter()
                    .map(|uv| uv_transform.transform_point2(Vec2::from(uv)))
                    .map(|uv| Vec2::new(uv.x, 1.0 - uv.y))
                    .collect()
            }
            None => Vec::new(),
        };
        let colors: Vec<Vec3> = match primitive.get(&Semantic::Colors(0)) {
            Some(a) => {
                let types = [DataType::F32, DataType::U8, DataType::U16];
                self.check(&a, &[Dimensions::Vec3, Dimensions::Vec4], &types, "COLOR_0")?;
                let read = reader.read_colors(0).ok_or("COLOR_0 has no data")?;
                read.into_rgb_f32().map(Vec3::from).collect()
            }
            None => Vec::new(),
        };
        let indices: Vec<u32> = match primitive.indices() {
            Some(a) => {
                let types = [DataType::U8, DataType::U16, DataType::U32];
                self.check(&a, &[Dimensions::Scalar], &types, "indices")?;
                let read = reader.read_indices().ok_or("the indices have no data")?;
                let indices: Vec<u32> = read.into_u32().collect();
                if let Some(&bad) = indices.iter().find(|&&i| i as usize >= vertices) {
                    return Err(format!("{what}: index {bad} is past its {vertices} vertices"));
                }
                indices
            }
            None => (0..vertices as u32).collect(),
        };
        for (attribute, len) in
            [("NORMAL", normals.len()), ("TEXCOORD", uvs.len()), ("COLOR_0", colors.len())]
        {
            if len != 0 && len != vertices {
                return Err(format!(
                    "{what}: {attribute} has {len} elements, POSITION has {vertices}"
                ));
            }
        }
        if !colors.is_empty() {
            // Vertex colours are a colour: the material-less primitives' material keeps its
            // own (mid-grey times the colours) rather than a style's pigment.
            self.scene.materials[material].painted = true;
        }
        let triangles = triangles(primitive.mode(), &indices);
        let (has_normals, has_uvs) = (!normals.is_empty(), !uvs.is_empty());
        let corner = |i: u32| Corner {
            position: i,
            normal: has_normals.then_some(i),
            uv: has_uvs.then_some(i),
        };
        let indexed = IndexedMesh {
            positions,
            normals,
            uvs,
            colors,
            triangles: triangles.iter().map(|t| t.map(corner)).collect(),
        };
        let (built, stats) = build_mesh(&name, &indexed, material, DEFAULT_SMOOTH_ANGLE_DEG)
            .map_err(|e| e.to_string())?;
        let label = format!("{}: {what}", self.file());
        if stats.degenerate_triangles > 0 {
            let n = stats.degenerate_triangles;
            self.report.warn(format!("{label}: dropped {n} degenerate triangle(s)"));
        }
        if stats.replaced_normals > 0 {
            let n = stats.replaced_normals;
            self.report.warn(format!("{label}: {n} normal(s) zero or NaN; generated instead"));
        }
        Ok((!built.indices.is_empty()).then_some(built))
    }

    /// The elements of an integer accessor (KHR_mesh_quantization), already checked to lie
    /// within its buffer: normalised ones as glTF maps them to [0, 1] or [−1, 1], the others
    /// as their values.
    fn read_integers<const N: usize>(
        &self,
        accessor: &Accessor,
    ) -> std::result::Result<Vec<[f32; N]>, Refusal> {
        let what = format!("accessor {}", accessor.index());
        if accessor.sparse().is_some() {
            return Err(format!("{what}: a sparse integer accessor is not supported"));
        }
        let view = accessor.view().ok_or_else(|| format!("{what} has no buffer view"))?;
        let buffer = &self.buffers[view.buffer().index()];
        let component = accessor.data_type().size();
        let stride = view.stride().unwrap_or(accessor.size());
        let start = view.offset() + accessor.offset();
        let (kind, normalized) = (accessor.data_type(), accessor.normalized());
        let value = |at: usize| -> f32 {
            let b = &buffer[at..at + component];
            match (kind, normalized) {
                (DataType::I8, true) => (f32::from(b[0] as i8) / 127.0).max(-1.0),
                (DataType::I8, false) => f32::from(b[0] as i8),
                (DataType::U8, true) => f32::from(b[0]) / 255.0,
                (DataType::U8, false) => f32::from(b[0]),
                (DataType::I16, n) => {
                    let v = f32::from(i16::from_le_bytes([b[0], b[1]]));
                    if n {
                        (v / 32767.0).max(-1.0)
                    } else {
                        v
                    }
                }
                (DataType::U16, n) => {
                    let v = f32::from(u16::from_le_bytes([b[0], b[1]]));
                    if n {
                        v / 65535.0
                    } else {
                        v
                    }
                }
                _ => f32::NAN,
            }
        };
        Ok((0..accessor.count())
            .map(|i| std::array::from_fn(|c| value(start + i * stride + c * component)))
            .collect())
    }

    /// Checks that `accessor` has one of the `dimensions` and `types`, and lies within its
    /// buffer view and the view within its buffer, before anything is read from it.
    fn check(
        &self,
        accessor: &Accessor,
        dimensions: &[Dimensions],
        types: &[DataType],
        attribute: &str,
    ) -> std::result::Result<(), Refusal> {
        let what = format!("accessor {} ({attribute})", accessor.index());
        if !dimensions.contains(&accessor.dimensions()) || !types.contains(&accessor.data_type()) {
            return Err(format!(
                "{what} is {:?} {:?}, which {attribute} cannot be",
                accessor.dimensions(),
                accessor.data_type()
            ));
        }
        let count = accessor.count();
        if count == 0 {
            return Err(format!("{what} has no elements"));
        }
        let size = accessor.size();
        match accessor.view() {
            Some(view) => self.check_range(&view, accessor.offset(), count, size, &what)?,
            None if accessor.sparse().is_none() => {
                return Err(format!("{what} has neither a buffer view nor sparse values"));
            }
            None => {}
        }
        if let Some(sparse) = accessor.sparse() {
            let n = sparse.count();
            if n == 0 || n > count {
                return Err(format!("{what} has {n} sparse values for {count} elements"));
            }
            let indices = sparse.indices();
            let index_size = indices.index_type().size();
            self.check_range(&indices.view(), indices.offset(), n, index_size, &what)?;
            let values = sparse.values();
            self.check_range(&values.view(), values.offset(), n, size, &what)?;
        }
        Ok(())
    }

    /// Checks that `count` elements of `size` bytes from `offset` lie within `view` (at its
    /// stride) and `view` within its buffer.
    fn check_range(
        &self,
        view: &::gltf::buffer::View,
        offset: usize,
        count: usize,
        size: usize,
        what: &str,
    ) -> std::result::Result<(), Refusal> {
        let stride = view.stride().unwrap_or(size);
        if stride < size {
            return Err(format!(
                "{what}: its view's stride {stride} is under its element size {size}"
            ));
        }
        let end = (count - 1)
            .checked_mul(stride)
            .and_then(|e| e.checked_add(offset))
            .and_then(|e| e.checked_add(size));
        let buffer_len = self.buffers.get(view.buffer().index()).map_or(0, |b| b.len());
        let view_end = view.offset().checked_add(view.length());
        match (end, view_end) {
            (Some(end), Some(view_end)) if end <= view.length() && view_end <= buffer_len => Ok(()),
            _ => Err(format!(
                "{what}: {count} elements from byte {offset} do not fit its buffer view {} \
                 ({} bytes at {} of a {buffer_len}-byte buffer)",
                view.index(),
                view.length(),
                view.offset()
            )),
        }
    }

    /// Adds glTF camera `c` placed at `world` to the report's cameras, or warns why not.
    fn add_camera(&mut self, c: usize, world: DMat4) {
        let Some(camera) = self.document.cameras().nth(c) else { return };
        let ::gltf::camera::Projection::Perspective(p) = camera.projection() else {
            let message = format!(
                "{}: camera {c} is orthographic, which gongbi's cameras are not yet; skipped",
                self.file()
            );
            self.report.warn(message);
            return;
        };
        let eye = world.transform_point3(DVec3::ZERO);
        let forward = world.transform_vector3(-DVec3::Z).normalize_or_zero();
        let up = world.transform_vector3(DVec3::Y).normalize_or_zero();
        let bounds = self.scene.bounds().expect("the scene has meshes");
        let center = bounds.center().as_dvec3();
        let reach =
            corners(&bounds).map(|corner| (corner.as_dvec3() - eye).length()).fold(0.0, f64::max);
        let ahead = (center - eye).dot(forward);
        let distance = if ahead > 0.0 { ahead } else { reach.max(1e-6) };
        let near = f64::from(p.znear());
        let far = p.zfar().map_or(reach * 2.0 + near, f64::from);
        let camera = Camera {
            eye: eye.as_vec3(),
            target: (eye + forward * distance).as_vec3(),
            up: up.as_vec3(),
            fov_y_deg: p.yfov().to_degrees(),
            near: near as f32,
            far: far as f32,
            projection: Default::default(),
        };
        match camera.validate() {
            Ok(()) => self.report.cameras.push(camera),
            Err(e) => {
                let message = format!("{}: camera {c} cannot be used ({e}); skipped", self.file());
                self.report.warn(message);
            }
        }
    }
}

/// A node of the walked hierarchy.
struct Placement {
    node: usize,
    world: DMat4,
    mesh: Option<usize>,
    camera: Option<usize>,
}

/// The triangles of a primitive of `mode` over `indices`, counter-clockwise (glTF §3.7.2.1).
fn triangles(mode: Mode, indices: &[u32]) -> Vec<[u32; 3]> {
    let n = indices.len();
    match mode {
        Mode::Triangles => indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
        Mode::TriangleStrip => (0..n.saturating_sub(2))
            .map(|i| {
                let (a, b, c) = (indices[i], indices[i + 1], indices[i + 2]);
                if i % 2 == 0 {
                    [a, b, c]
                } else {
                    [a, c, b]
                }
            })
            .collect(),
        Mode::TriangleFan => {
            (1..n.saturating_sub(1)).map(|i| [indices[i], indices[i + 1], indices[0]]).collect()
        }
        _ => Vec::new(),
    }
}
