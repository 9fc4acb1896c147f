//! Scene input as plain data: what a caller fills, with or without the OBJ loader.
//!
//! Colours are linear RGB. Directions are in the scene's own (world) coordinates, right-handed,
//! any "up" (the camera says which way is up).

pub mod camera;
pub mod closure;
pub mod curvature;
pub mod default_scene;
pub mod files;
pub mod geometry;
#[cfg(feature = "gltf")]
pub mod gltf;
pub mod model;
pub mod obj;
pub mod progress;
pub mod shapes;
pub mod smoothing;

use glam::{DMat3, DMat4, Mat4, Vec3};

/// The largest coordinate magnitude a scene may have. Beyond it the shaders' squares of
/// view-space positions overflow `f32`; within it (and down to [`MIN_EXTENT`]) the frame is
/// the same painting at any scale.
pub const MAX_COORDINATE: f32 = 1e18;

/// The smallest size across (bounding-box diagonal) a scene with triangles may have; below it
/// the shaders' squares underflow `f32`.
pub const MIN_EXTENT: f32 = 1e-18;

/// One vertex of a [`Mesh`], as the G-buffer pass reads it (`#[repr(C)]`, 40 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vertex {
    /// Position in world coordinates.
    pub position: [f32; 3],
    /// Unit shading normal.
    pub normal: [f32; 3],
    /// Texture coordinate; (0, 0) is the top-left texel (Vulkan's convention, so an OBJ `vt`
    /// is stored here as `(u, 1 - v)`).
    pub uv: [f32; 2],
    /// Scale-free mean curvature `H · d` at the vertex (`d` = the mesh's bounding-box diagonal;
    /// positive on convex, negative on concave regions). The renderer maps it to the paper's
    /// curvature weight `k_v` with the style's `curvature_strength` (see [`crate::check::reference::curvature_weight`]).
    pub curvature: f32,
    /// A colour that multiplies the material's diffuse colour `c_d`: sRGB-encoded 8-bit RGB
    /// (alpha unused, 255). White, the default, leaves the material's colour as it is; the
    /// OBJ loader puts a file's vertex colours (`v x y z r g b`) here.
    pub color: [u8; 4],
}

impl Default for Vertex {
    /// At the origin, normal and uv zero, no curvature, white.
    fn default() -> Self {
        Vertex { position: [0.0; 3], normal: [0.0; 3], uv: [0.0; 2], curvature: 0.0, color: WHITE }
    }
}

/// [`Vertex::color`] that leaves the material's colour as it is.
pub const WHITE: [u8; 4] = [255; 4];

/// A triangle mesh drawn with one material, once or at several places.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// A name for error messages and debugging (the OBJ object or group name).
    pub name: String,
    /// The vertices, in the mesh's own coordinates (the world's when it has no instances).
    pub vertices: Vec<Vertex>,
    /// Three indices per triangle, counter-clockwise when seen from the front.
    pub indices: Vec<u32>,
    /// Index into [`Scene::materials`].
    pub material: usize,
    /// Where the mesh is drawn: one affine matrix (world ← mesh) per instance, each drawing
    /// the same uploaded vertices. Empty: once, as it is (the identity). A matrix that mirrors
    /// (negative determinant) keeps the triangles' fronts outside: the renderer turns their
    /// winding over for it.
    pub instances: Vec<Mat4>,
}

impl Mesh {
    /// The matrices the mesh is drawn with: its instances, or the identity once.
    pub fn placements(&self) -> impl Iterator<Item = Mat4> + '_ {
        let once = self.instances.is_empty().then_some(Mat4::IDENTITY);
        once.into_iter().chain(self.instances.iter().copied())
    }

    /// The vertices' positions at every placement, in world coordinates.
    pub fn placed_positions(&self) -> impl Iterator<Item = Vec3> + '_ {
        self.placements().flat_map(move |m| {
            let m = m.as_dmat4();
            self.vertices
                .iter()
                .map(move |v| m.transform_point3(Vec3::from(v.position).as_dvec3()).as_vec3())
        })
    }

    /// The mesh without instances at `transform` (world ← mesh): positions by it, normals by
    /// its inverse transpose, the triangles turned over where it mirrors. `None` when it
    /// flattens a normal to nothing (a singular matrix). The identity leaves every bit as it
    /// is.
    pub fn placed(&self, transform: Mat4) -> Option<Mesh> {
        let mut placed = Mesh { instances: Vec::new(), ..self.clone() };
        if transform == Mat4::IDENTITY {
            return Some(placed);
        }
        let world = transform.as_dmat4();
        let (normals, mirrored) = normal_matrix(world);
        for v in &mut placed.vertices {
            let p = world.transform_point3(Vec3::from(v.position).as_dvec3());
            v.position = p.as_vec3().to_array();
            let n = (normals * Vec3::from(v.normal).as_dvec3()).try_normalize()?.as_vec3();
            v.normal = n.try_normalize()?.to_array();
        }
        if mirrored {
            for t in placed.indices.chunks_exact_mut(3) {
                t.swap(1, 2);
            }
        }
        Some(placed)
    }
}

/// Why `instance` cannot place a mesh ([`Mesh::instances`]), or `None` when it can: it must be
/// finite, affine (its last row 0 0 0 1) and invertible.
pub fn instance_problem(instance: &Mat4) -> Option<&'static str> {
    let det = instance.as_dmat4().determinant();
    if !instance.is_finite() {
        Some("not finite")
    } else if instance.row(3) != glam::Vec4::W {
        Some("not affine (its last row is not 0 0 0 1)")
    } else if det == 0.0 || !det.is_finite() {
        Some("singular")
    } else {
        None
    }
}

/// The matrix that takes a mesh's normals to the world's under `world` (its inverse transpose
/// up to a positive factor), and whether `world` mirrors. It is the cofactor matrix (det · M⁻ᵀ),
/// whose columns are products of two of M's (no inverse to overflow at tiny or huge scales),
/// turned back where det < 0.
pub fn normal_matrix(world: DMat4) -> (DMat3, bool) {
    let m = DMat3::from_mat4(world);
    let mirrored = m.determinant() < 0.0;
    let sign = if mirrored { -1.0 } else { 1.0 };
    let cofactor = DMat3::from_cols(
        m.y_axis.cross(m.z_axis),
        m.z_axis.cross(m.x_axis),
        m.x_axis.cross(m.y_axis),
    );
    (cofactor * sign, mirrored)
}

/// How a texture is sampled.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Filter {
    /// Bilinear filtering with mipmaps off (the default).
    #[default]
    Linear,
    /// Nearest texel: exact texel values, for data textures and tests.
    Nearest,
}

/// An 8-bit RGBA image. How its values are read depends on where a material uses it: a
/// diffuse texture is sRGB-encoded colour, an ambient-factor texture is linear data.
#[derive(Clone, Debug)]
pub struct Texture {
    /// A name for error messages (usually the file it came from).
    pub name: String,
    /// Width in texels (≥ 1).
    pub width: u32,
    /// Height in texels (≥ 1).
    pub height: u32,
    /// `width · height · 4` bytes, rows top to bottom.
    pub rgba8: Vec<u8>,
    /// How the texture is sampled.
    pub filter: Filter,
}

/// A surface's paint: SPEC §3's `c_d` and `k_a`.
#[derive(Clone, Debug)]
pub struct Material {
    /// The material's name (the MTL `newmtl`); styles override `ambient_factor` by it.
    pub name: String,
    /// Diffuse colour `c_d`, linear RGB (MTL `Kd`).
    pub diffuse: [f32; 3],
    /// Diffuse texture (MTL `map_Kd`, sRGB-encoded), index into [`Scene::textures`]; its texel
    /// (decoded to linear) multiplies `diffuse`.
    pub diffuse_texture: Option<usize>,
    /// The material's scalar ambient factor `m.k_a` in [0, 1] (MTL: the mean of `Ka` when
    /// non-zero, else 1).
    pub ambient_factor: f32,
    /// Ambient-factor texture (MTL `map_Ka`), index into [`Scene::textures`]; the luminance of
    /// its texel (linear data, Rec. 709 weights) multiplies `ambient_factor`.
    pub ambient_texture: Option<usize>,
    /// Whether the model gives the surface a colour (true by default). The loaders make it
    /// false for what the file leaves without one: an OBJ's faces with no material and no
    /// vertex colours, a glTF primitive with no material (unless one such primitive has
    /// vertex colours). A style's default pigment ([`crate::style::Pigment`]) paints such a
    /// material in place of `diffuse`.
    pub painted: bool,
}

impl Material {
    /// The material a loader gives what the file leaves unpainted: [`Material::default`]'s
    /// values, `painted` false.
    pub fn unpainted() -> Self {
        Material { painted: false, ..Material::default() }
    }
}

impl Default for Material {
    fn default() -> Self {
        Material {
            name: "default".into(),
            diffuse: [0.8, 0.8, 0.8],
            diffuse_texture: None,
            ambient_factor: 1.0,
            ambient_texture: None,
            painted: true,
        }
    }
}

/// The ambient light: SPEC §3's `l_s` and `c_l`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AmbientLight {
    /// Intensity `l_s` ≥ 0.
    pub intensity: f32,
    /// Colour `c_l`, linear RGB.
    pub color: [f32; 3],
}

/// A directional light: SPEC §3's `l_{s,j}`, `c_{l,j}`, `l_j`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionalLight {
    /// Unit vector from the surface towards the light, world coordinates.
    pub direction: [f32; 3],
    /// Intensity `l_{s,j}` ≥ 0 (radiance-like: the Lambert term divides it by π).
    pub intensity: f32,
    /// Colour `c_{l,j}`, linear RGB.
    pub color: [f32; 3],
}

/// A point light: SPEC §3's optional kind, `l_j` the unit vector from each surface point
/// towards `position`. It does not fade with distance: formula 15 has no attenuation term, and
/// a model's bands must not depend on its scale. So it differs from a directional light only
/// near the model, where the direction to it turns across the surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    /// Where the light is, world coordinates.
    pub position: [f32; 3],
    /// Intensity `l_{s,j}` ≥ 0 (as a directional light's: the Lambert term divides it by π).
    pub intensity: f32,
    /// Colour `c_{l,j}`, linear RGB.
    pub color: [f32; 3],
}

/// The lights of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Lights {
    /// The ambient light.
    pub ambient: AmbientLight,
    /// Directional lights (at most [`crate::MAX_DIRECTIONAL_LIGHTS`]).
    pub directional: Vec<DirectionalLight>,
    /// Point lights (at most [`crate::MAX_POINT_LIGHTS`]); none by default.
    pub point: Vec<PointLight>,
}

impl Default for Lights {
    /// The default rig: a dim white ambient and one white key light from the upper left front,
    /// strong enough that `Lit` exposure spans all five paper levels on a unit-`k_a` surface.
    fn default() -> Self {
        let key = Vec3::new(-0.45, 0.75, 0.5).normalize();
        Lights {
            ambient: AmbientLight { intensity: 0.12, color: [1.0; 3] },
            directional: vec![DirectionalLight {
                direction: key.to_array(),
                intensity: 0.92 * std::f32::consts::PI,
                color: [1.0; 3],
            }],
            point: Vec::new(),
        }
    }
}

/// Everything the renderer draws.
#[derive(Clone, Debug, Default)]
pub struct Scene {
    /// The meshes.
    pub meshes: Vec<Mesh>,
    /// The materials the meshes refer to.
    pub materials: Vec<Material>,
    /// The textures the materials refer to.
    pub textures: Vec<Texture>,
    /// The lights.
    pub lights: Lights,
}

/// An axis-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// The minimum corner.
    pub min: Vec3,
    /// The maximum corner.
    pub max: Vec3,
}

impl Bounds {
    /// The box's centre.
    pub fn center(&self) -> Vec3 {
        self.min * 0.5 + self.max * 0.5
    }

    /// The length of the box's diagonal (in double precision: its square may not fit `f32`).
    pub fn diagonal(&self) -> f32 {
        (self.max.as_dvec3() - self.min.as_dvec3()).length() as f32
    }

    /// The bounds of a set of points, or `None` when there are none.
    pub fn of_points(points: impl IntoIterator<Item = Vec3>) -> Option<Bounds> {
        let mut it = points.into_iter();
        let first = it.next()?;
        let (min, max) = it.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p)));
        Some(Bounds { min, max })
    }
}

impl Scene {
    /// The bounds of every vertex of every mesh at every placement, or `None` for an empty
    /// scene.
    pub fn bounds(&self) -> Option<Bounds> {
        Bounds::of_points(self.meshes.iter().flat_map(Mesh::placed_positions))
    }

    /// The number of triangles the scene draws (each instance's).
    pub fn triangle_count(&self) -> usize {
        self.meshes.iter().map(|m| m.indices.len() / 3 * m.instances.len().max(1)).sum()
    }

    /// The scene with every instance made a mesh of its own in world coordinates (see
    /// [`Mesh::placed`]; a placement that flattens its normals is left out): what code that
    /// reads world positions from the meshes (the CPU references, the forward baseline)
    /// works on. Borrowed when no mesh has instances.
    pub fn flattened(&self) -> std::borrow::Cow<'_, Scene> {
        if self.meshes.iter().all(|m| m.instances.is_empty()) {
            return std::borrow::Cow::Borrowed(self);
        }
        let meshes = self
            .meshes
            .iter()
            .flat_map(|m| m.placements().filter_map(move |t| m.placed(t)))
            .collect();
        std::borrow::Cow::Owned(Scene { meshes, ..self.clone_without_meshes() })
    }

    fn clone_without_meshes(&self) -> Scene {
        Scene {
            meshes: Vec::new(),
            materials: self.materials.clone(),
            textures: self.textures.clone(),
            lights: self.lights.clone(),
        }
    }
}
