//! A [`Scene`] on the GPU: one vertex, one shading-field and one index buffer for all meshes of
//! the scene, the textures, and a descriptor set and push-constant block per material; and the meshes added
//! since ([`GpuScene::add_mesh`]), each with buffers of its own.
//!
//! The shading field (a second vertex stream: the shading normal and curvature the G-buffer
//! shades with, smoothed by the style's `shading.smoothing`, see [`crate::scene::smoothing`]) is apart
//! from the vertices, so a new smoothing replaces it alone ([`GpuScene::upload_shading`]).
//!
//! Meshes come and go between frames without touching a pipeline or a descriptor set: a mesh is
//! a [`Draw`] in a list the G-buffer pass walks. Removing one hands back the buffers it owned
//! (if any), for the renderer to destroy once no pending frame can read them.

use ash::vk;

use crate::error::{Error, Result};
use crate::gpu::types::{slice_bytes, InstanceData, MaterialUniforms};
use glam::{DMat4, Vec3};

use crate::scene::closure::{Closure, Eye};
use crate::scene::progress::{Preparation, Stage};
use crate::scene::{Bounds, Filter, Mesh, Scene, Vertex};
use crate::style::Style;
use crate::vk::context::Context;
use crate::vk::descriptors::{self, Resource};
use crate::vk::memory::{Buffer, Image, ImageDesc};

/// A mesh of the renderer's scene: one of [`crate::Scene::meshes`] given to
/// [`crate::Renderer::set_scene`] or one added by [`crate::Renderer::add_mesh`]. Never reused
/// within one renderer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MeshId(pub(crate) u64);

/// One indexed draw of one mesh.
pub struct Draw {
    /// The mesh drawn.
    pub mesh: MeshId,
    /// The buffer holding its vertices.
    pub vertex_buffer: vk::Buffer,
    /// The buffer holding its vertices' shading field (`[f32; 4]` each: normal, curvature), at
    /// the same indices as the vertices.
    pub shading_buffer: vk::Buffer,
    /// The buffer holding its indices.
    pub index_buffer: vk::Buffer,
    /// The bounds of its vertices.
    pub bounds: Bounds,
    /// The first index in the shared index buffer.
    pub first_index: u32,
    /// How many indices.
    pub index_count: u32,
    /// Added to each index: where the mesh's vertices start.
    pub vertex_offset: i32,
    /// Index into [`GpuScene::materials`].
    pub material: usize,
    /// Whether any of its vertices has a colour other than white (else the G-buffer draws it
    /// with a pipeline that does not read the colour).
    pub coloured: bool,
    /// Its instances ([`Mesh::instances`]); `None` for a mesh drawn once as it is.
    pub instances: Option<Instances>,
    /// What decides, per view, whether its back faces are hidden ([`Backs::faces`]); `None`
    /// when its surface does not close around a volume (they are always drawn).
    pub backs: Option<Backs>,
    /// Its caps' vertices, for a test of them ([`BackFaces::Tested`]); `None` for a mesh
    /// without holes or with instances.
    pub caps: Option<Caps>,
}

impl Draw {
    /// How many indices at the end of its range are the triangles its closure leaves out
    /// ([`Backs::open`]): drawn with both sides in every view.
    pub fn open_indices(&self) -> u32 {
        self.backs.as_ref().map_or(0, |b| 3 * b.open)
    }
}

/// A mesh's [`Closure`] and its placements: what decides, per view, whether its back faces can
/// be left undrawn ([`crate::scene::closure`]).
#[derive(Clone, Debug)]
pub struct Backs {
    /// The caps of the mesh's holes, in its own coordinates ([`Closure::open`] empty: those
    /// triangles are the draw's last `open`).
    closure: Closure,
    /// Each instance's world → mesh map; empty for a mesh drawn once as it is.
    to_mesh: Vec<DMat4>,
    /// How many triangles at the end of the draw's index range the closed surface leaves out
    /// ([`Closure::open`]): both their sides are drawn in every view.
    pub open: u32,
}

/// The most cap tests ([`Closure::hides_backs`]) a draw's decision may take a frame: beyond it
/// (a holed mesh at thousands of instances) its back faces are drawn.
const MAX_CAP_TESTS: usize = 1 << 16;

impl Backs {
    /// The closure of `mesh`'s triangles in the order `order` (its index list, reordered)
    /// draws them, at its placements; `None` when it has none. The triangles the closed surface
    /// leaves out are moved to the end of `order`, keeping their order and the others'.
    pub fn of(mesh: &Mesh, order: &mut Vec<u32>) -> Option<Backs> {
        let positions: Vec<Vec3> = mesh.vertices.iter().map(|v| Vec3::from(v.position)).collect();
        let mut closure = crate::scene::closure::closure(&positions, order)?;
        let open = std::mem::take(&mut closure.open);
        if !open.is_empty() {
            let mut is_open = vec![false; order.len() / 3];
            for &k in &open {
                is_open[k as usize] = true;
            }
            let (mut closed, mut left) = (Vec::with_capacity(order.len()), Vec::new());
            for (k, t) in order.chunks_exact(3).enumerate() {
                if is_open[k] { &mut left } else { &mut closed }.extend_from_slice(t);
            }
            closed.extend(left);
            *order = closed;
        }
        let to_mesh = mesh.instances.iter().map(|m| m.as_dmat4().inverse()).collect();
        Some(Backs { closure, to_mesh, open: open.len() as u32 })
    }

    /// What `camera` needs of the back faces of the mesh that lies within `bounds`: all when
    /// the near plane may cut it (a ray could start inside); none ([`BackFaces::Hidden`]) when
    /// it lies wholly beyond the near plane and at no placement does a cap face the eye; else,
    /// for a mesh drawn once (no instances), a test of its caps ([`BackFaces::Tested`]), and
    /// all for one with instances.
    pub fn faces(&self, bounds: &Bounds, camera: &crate::scene::camera::Camera) -> BackFaces {
        let eye = camera.eye.as_dvec3();
        let forward = (camera.target.as_dvec3() - eye).normalize();
        // A margin over the near plane for the clipper's rounding.
        let near = f64::from(camera.near) * 1.001;
        if !crate::scene::camera::corners(bounds).all(|c| forward.dot(c.as_dvec3() - eye) > near) {
            return BackFaces::Drawn;
        }
        if self.closure.caps.is_empty() {
            return BackFaces::Hidden;
        }
        let view = match camera.is_orthographic() {
            true => Eye::Direction(forward),
            false => Eye::Point(eye),
        };
        if self.to_mesh.is_empty() {
            return match self.closure.hides_backs(view) {
                true => BackFaces::Hidden,
                false => BackFaces::Tested,
            };
        }
        let hidden = self.to_mesh.len() * self.closure.caps.len() <= MAX_CAP_TESTS
            && self.to_mesh.iter().all(|m| self.closure.hides_backs(view.local(m)));
        match hidden {
            true => BackFaces::Hidden,
            false => BackFaces::Drawn,
        }
    }

    /// The caps' triangles, three corners each, for the G-buffer's test of them.
    pub fn cap_vertices(&self) -> impl Iterator<Item = [f32; 3]> + '_ {
        self.closure.caps.iter().flatten().map(|p| p.as_vec3().to_array())
    }
}

/// What a view needs of a draw's back faces ([`Backs::faces`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BackFaces {
    /// All of them (a surface that does not close, a view into a hole or through the near
    /// plane).
    Drawn,
    /// None: culled.
    Hidden,
    /// Culled, then drawn only if a front-facing cap of the mesh's holes shows in front of the
    /// fronts drawn ([`crate::passes::gbuffer`]): where none shows, every ray meets a front
    /// face of the mesh first. Where one shows (a view into a hole), the mesh's triangles are
    /// drawn twice over, fronts then backs: on the bunny at 1080p, about 5 ms more than
    /// drawing both sides at once.
    Tested,
}

/// Where a draw's caps lie in a vertex buffer (their corners' positions, three a triangle).
#[derive(Clone, Copy, Debug)]
pub struct Caps {
    /// The buffer.
    pub buffer: vk::Buffer,
    /// The first vertex.
    pub first: u32,
    /// How many vertices.
    pub count: u32,
}

/// The instances of one [`Draw`]: a range of an instance buffer ([`InstanceData`] each),
/// those that do not mirror first.
#[derive(Clone, Copy, Debug)]
pub struct Instances {
    /// The buffer.
    pub buffer: vk::Buffer,
    /// The first instance in it.
    pub first: u32,
    /// How many instances do not mirror (drawn first, counter-clockwise fronts).
    pub direct: u32,
    /// How many mirror (drawn after them, clockwise fronts).
    pub mirrored: u32,
}

/// The instance data of `mesh` (none without instances), those that do not mirror first, and
/// how many do not.
fn instance_data(mesh: &Mesh) -> (Vec<InstanceData>, u32) {
    let (mut direct, mut mirrored): (Vec<_>, Vec<_>) =
        mesh.instances.iter().map(|&t| InstanceData::of(t)).partition(|(_, m)| !m);
    let count = direct.len() as u32;
    direct.append(&mut mirrored);
    (direct.into_iter().map(|(d, _)| d).collect(), count)
}

/// The bounds of `mesh` at every placement.
fn mesh_bounds(mesh: &Mesh) -> Option<Bounds> {
    Bounds::of_points(mesh.placed_positions())
}

/// `mesh`'s indices in the order they are drawn ([`crate::scene::geometry::locality_order`]).
pub fn draw_order(mesh: &Mesh) -> Vec<u32> {
    let positions: Vec<Vec3> = mesh.vertices.iter().map(|v| Vec3::from(v.position)).collect();
    crate::scene::geometry::locality_order(&positions, &mesh.indices)
}

/// Whether any vertex of `mesh` has a colour other than white.
fn coloured(mesh: &crate::scene::Mesh) -> bool {
    mesh.vertices.iter().any(|v| v.color != crate::scene::WHITE)
}

/// A material's GPU state.
pub struct GpuMaterial {
    /// Its descriptor set (diffuse, ambient textures).
    pub set: vk::DescriptorSet,
    /// Its push constants.
    pub uniforms: MaterialUniforms,
}

/// The uploaded scene.
pub struct GpuScene {
    /// Every mesh's vertices.
    pub vertices: Buffer,
    /// Every mesh's shading field, at the vertices' indices.
    pub shading: Buffer,
    /// The smoothing ([`crate::style::Shading::smoothing`]) the shading fields hold. A style
    /// of smoothing 0 does not read them (the G-buffer then shades from the vertices' own
    /// normals), so switching between it and this one uploads nothing.
    pub smoothing: f32,
    /// Every mesh's indices.
    pub indices: Buffer,
    /// Every instanced mesh's instances (none when no mesh has instances).
    pub instances: Option<Buffer>,
    /// The caps of the holes of the meshes drawn once ([`Caps`]; none when no such mesh has a
    /// hole).
    pub caps: Option<Buffer>,
    /// The draws, one per non-empty mesh.
    pub draws: Vec<Draw>,
    /// The materials.
    pub materials: Vec<GpuMaterial>,
    /// The buffers of meshes added after creation, by mesh.
    added: Vec<(MeshId, MeshBuffers)>,
    textures: Vec<Image>,
    white: Image,
    samplers: [vk::Sampler; 2],
    pool: vk::DescriptorPool,
}

/// The buffers of one added mesh.
pub struct MeshBuffers {
    /// Its vertices.
    pub vertices: Buffer,
    /// Its vertices' shading field.
    pub shading: Buffer,
    /// Its indices.
    pub indices: Buffer,
    /// Its instances, if it has any.
    pub instances: Option<Buffer>,
    /// Its holes' caps ([`Caps`]), if it has any and no instances.
    pub caps: Option<Buffer>,
}

impl MeshBuffers {
    /// Destroys the buffers. The GPU must be done with them.
    pub fn destroy(self, ctx: &Context) {
        ctx.destroy_buffer(self.vertices);
        ctx.destroy_buffer(self.shading);
        ctx.destroy_buffer(self.indices);
        self.instances.into_iter().chain(self.caps).for_each(|b| ctx.destroy_buffer(b));
    }
}

/// The caps' vertices of the draws (their [`Backs`], and whether each is drawn once), one
/// after the other, and each draw's range of them (`None`: no caps, or instances). Its buffer
/// is filled in once it exists.
fn cap_vertices<'a>(
    draws: impl Iterator<Item = (&'a Option<Backs>, bool)>,
) -> (Vec<[f32; 3]>, Vec<Option<Caps>>) {
    let mut vertices = Vec::new();
    let ranges = draws
        .map(|(backs, once)| {
            let backs = backs.as_ref().filter(|_| once)?;
            let first = vertices.len() as u32;
            vertices.extend(backs.cap_vertices());
            let count = vertices.len() as u32 - first;
            let buffer = vk::Buffer::null();
            (count > 0).then_some(Caps { buffer, first, count })
        })
        .collect();
    (vertices, ranges)
}

/// A shading field uploaded by [`GpuScene::upload_shading`], not yet drawn with.
pub struct NewShading {
    shared: Buffer,
    added: Vec<(MeshId, Buffer)>,
    smoothing: f32,
}

impl NewShading {
    /// Destroys the buffers (when they will not be used after all).
    pub fn destroy(self, ctx: &Context) {
        ctx.destroy_buffer(self.shared);
        self.added.into_iter().for_each(|(_, b)| ctx.destroy_buffer(b));
    }
}

/// The usage of a shading-field buffer.
const SHADING_USAGE: vk::BufferUsageFlags = vk::BufferUsageFlags::VERTEX_BUFFER;

/// The most materials a scene may have: the G-buffer stores the id in a half float.
pub const MAX_MATERIALS: usize = 2048;

pub use crate::gpu::validate::{validate, validate_lights, validate_mesh};

impl GpuScene {
    /// For each draw, what `camera` needs of its back faces ([`Backs::faces`]), so the
    /// G-buffer may cull them.
    pub fn back_faces(&self, camera: &crate::scene::camera::Camera) -> Vec<BackFaces> {
        let faces = |d: &Draw| match (&d.backs, d.caps) {
            (Some(backs), caps) => match backs.faces(&d.bounds, camera) {
                BackFaces::Tested if caps.is_none() => BackFaces::Drawn,
                faces => faces,
            },
            (None, _) => BackFaces::Drawn,
        };
        self.draws.iter().map(faces).collect()
    }

    /// What the G-buffer pass must read to draw `draw`: its material's textures, its vertex
    /// colours.
    pub fn features(&self, draw: &Draw) -> DrawFeatures {
        let uniforms = self.materials.get(draw.material).map(|m| m.uniforms);
        let textured =
            uniforms.is_some_and(|u| u.has_diffuse_texture != 0 || u.has_ambient_texture != 0);
        DrawFeatures { textured, coloured: draw.coloured, instanced: draw.instances.is_some() }
    }

    /// Uploads `scene`; `material_layout` is the G-buffer pass's material set layout. The
    /// meshes with triangles get the ids `first_id`, `first_id + 1`, … in scene order (empty
    /// meshes get none). Also returns each drawn mesh's shading field as uploaded (smoothed by
    /// the style's `shading.smoothing`), in draw order, for the caller's other per-mesh work
    /// (the interior lines' curvature) so that it is not smoothed twice. Reports the
    /// smoothing, ordering and upload stages to `prep`, and stops with [`Error::Cancelled`]
    /// once it is cancelled (what was made is destroyed).
    pub fn new(
        ctx: &Context,
        scene: &Scene,
        style: &Style,
        (material_layout, first_id): (vk::DescriptorSetLayout, MeshId),
        prep: &Preparation<'_>,
    ) -> Result<(Self, Vec<Vec<[f32; 4]>>)> {
        validate(scene)?;
        let mut vertices = Vec::new();
        let mut drawn = Vec::new();
        let mut index_count = 0;
        let mut instances = Vec::new();
        let mut draws = Vec::new();
        for mesh in scene.meshes.iter().filter(|m| !m.indices.is_empty()) {
            let Some(bounds) = mesh_bounds(mesh) else { continue };
            let (data, direct) = instance_data(mesh);
            let placed = (!data.is_empty()).then(|| Instances {
                // Filled in once the buffer exists.
                buffer: vk::Buffer::null(),
                first: instances.len() as u32,
                direct,
                mirrored: data.len() as u32 - direct,
            });
            instances.extend(data);
            draws.push(Draw {
                mesh: MeshId(first_id.0 + draws.len() as u64),
                // Filled in once the shared buffers exist.
                vertex_buffer: vk::Buffer::null(),
                shading_buffer: vk::Buffer::null(),
                index_buffer: vk::Buffer::null(),
                bounds,
                first_index: index_count,
                index_count: mesh.indices.len() as u32,
                vertex_offset: vertices.len() as i32,
                material: mesh.material,
                coloured: coloured(mesh),
                instances: placed,
                // Found with the shading field, below.
                backs: None,
                caps: None,
            });
            index_count += mesh.indices.len() as u32;
            vertices.extend_from_slice(&mesh.vertices);
            drawn.push(mesh);
        }
        if draws.is_empty() {
            return Err(Error::invalid("scene", "no triangles to draw"));
        }
        let max_dimension = ctx.info().max_image_dimension_2d;
        for texture in &scene.textures {
            if texture.width > max_dimension || texture.height > max_dimension {
                return Err(Error::unsupported(format!(
                    "a {}x{} texture ({}; the device allows {max_dimension})",
                    texture.width, texture.height, texture.name
                )));
            }
        }

        // Built step by step; on any failure `partial` destroys what exists. The shading field
        // is smoothed and the triangles ordered (their draw order, then the closure's) on
        // other threads meanwhile; both are uploaded last.
        let mut partial = Partial::default();
        let smoothing = style.shading.smoothing;
        let result = std::thread::scope(|scope| {
            let fields = scope
                .spawn(|| crate::scene::smoothing::smooth_meshes_with(&drawn, smoothing, prep));
            let ordered = scope.spawn(|| {
                let mut indices = Vec::with_capacity(index_count as usize);
                let mut backs = Vec::with_capacity(drawn.len());
                prep.report(Stage::Ordering, 0.0);
                for (k, mesh) in drawn.iter().enumerate() {
                    if prep.cancelled() {
                        return None;
                    }
                    let mut order = draw_order(mesh);
                    backs.push(Backs::of(mesh, &mut order));
                    indices.extend(order);
                    prep.report(Stage::Ordering, (k + 1) as f32 / drawn.len() as f32);
                }
                Some((indices, backs))
            });
            let parts = (&vertices[..], &instances[..]);
            prep.report(Stage::Upload, 0.0);
            let uploaded = upload_parts(ctx, scene, material_layout, parts, &mut partial);
            let fields = match fields.join() {
                Ok(fields) => fields,
                Err(panic) => std::panic::resume_unwind(panic),
            };
            let ordered = match ordered.join() {
                Ok(ordered) => ordered,
                Err(panic) => std::panic::resume_unwind(panic),
            };
            let materials = uploaded?;
            let (Some(fields), Some((indices, backs))) = (fields, ordered) else {
                return Err(Error::Cancelled);
            };
            let shading: Vec<[f32; 4]> = fields.iter().flatten().copied().collect();
            partial.shading =
                Some(ctx.upload_buffer("shading field", slice_bytes(&shading), SHADING_USAGE)?);
            let index_usage = vk::BufferUsageFlags::INDEX_BUFFER;
            partial.indices =
                Some(ctx.upload_buffer("indices", slice_bytes(&indices), index_usage)?);
            let once = draws.iter().map(|d| d.instances.is_none());
            let (vertices, caps) = cap_vertices(backs.iter().zip(once));
            if !vertices.is_empty() {
                let usage = vk::BufferUsageFlags::VERTEX_BUFFER;
                partial.caps = Some(ctx.upload_buffer("caps", slice_bytes(&vertices), usage)?);
            }
            prep.report(Stage::Upload, 1.0);
            Ok((materials, backs, caps, fields))
        });
        let buffers = (partial.vertices.take(), partial.shading.take(), partial.indices.take());
        match (result, buffers, partial.white.take()) {
            (
                Ok((materials, backs, caps, fields)),
                (Some(vertices), Some(shading), Some(indices)),
                Some(white),
            ) => {
                let instances = partial.instances.take();
                let instance_buffer = instances.as_ref().map_or(vk::Buffer::null(), |b| b.raw);
                let cap_buffer = partial.caps.take();
                let cap_raw = cap_buffer.as_ref().map_or(vk::Buffer::null(), |b| b.raw);
                let scene = GpuScene {
                    draws: draws
                        .into_iter()
                        .zip(backs.into_iter().zip(caps))
                        .map(|(d, (backs, caps))| Draw {
                            vertex_buffer: vertices.raw,
                            shading_buffer: shading.raw,
                            index_buffer: indices.raw,
                            instances: d
                                .instances
                                .map(|i| Instances { buffer: instance_buffer, ..i }),
                            backs,
                            caps: caps.map(|c| Caps { buffer: cap_raw, ..c }),
                            ..d
                        })
                        .collect(),
                    vertices,
                    shading,
                    caps: cap_buffer,
                    smoothing: style.shading.smoothing,
                    indices,
                    instances,
                    materials,
                    added: Vec::new(),
                    textures: std::mem::take(&mut partial.textures),
                    white,
                    samplers: [partial.samplers[0], partial.samplers[1]],
                    pool: partial.pool,
                };
                Ok((scene, fields))
            }
            (result, (vertices, shading, indices), white) => {
                partial.vertices = vertices;
                partial.shading = shading;
                partial.indices = indices;
                partial.white = white;
                partial.destroy(ctx);
                Err(result.err().unwrap_or_else(|| Error::invalid("scene", "upload incomplete")))
            }
        }
    }

    /// Sets material `index`'s colour (push constants; no upload; its ambient factor is the
    /// material table's, made each frame). Its textures stay the ones it was uploaded with:
    /// the caller checks they did not change.
    pub fn set_material(&mut self, index: usize, material: &crate::scene::Material) -> Result<()> {
        let gpu = self
            .materials
            .get_mut(index)
            .ok_or_else(|| Error::invalid("material", format!("{index} does not exist")))?;
        let [r, g, b] = material.diffuse;
        if ![r, g, b, material.ambient_factor].iter().all(|v| v.is_finite()) {
            return Err(Error::invalid(
                format!("material {index} ({})", material.name),
                "diffuse colour and ambient factor must be finite",
            ));
        }
        gpu.uniforms.diffuse = [r, g, b, 1.0];
        Ok(())
    }

    /// Uploads `mesh` (already validated, with triangles) into buffers of its own, its
    /// shading field smoothed as the scene's ([`GpuScene::smoothing`]), and draws it from the
    /// next frame on, as mesh `id`.
    pub fn add_mesh(&mut self, ctx: &Context, mesh: &Mesh, id: MeshId) -> Result<()> {
        let bounds = mesh_bounds(mesh)
            .filter(|_| !mesh.indices.is_empty())
            .ok_or_else(|| Error::invalid(format!("mesh {}", mesh.name), "no triangles"))?;
        let name = |what: &str| format!("mesh {} {what}", mesh.name);
        let field = crate::scene::smoothing::smooth_shading(mesh, self.smoothing);
        let mut order = draw_order(mesh);
        let backs = Backs::of(mesh, &mut order);
        let vertices = ctx.upload_buffer(
            &name("vertices"),
            slice_bytes(&mesh.vertices),
            vk::BufferUsageFlags::VERTEX_BUFFER,
        )?;
        let shading =
            match ctx.upload_buffer(&name("shading field"), slice_bytes(&field), SHADING_USAGE) {
                Ok(shading) => shading,
                Err(e) => {
                    ctx.destroy_buffer(vertices);
                    return Err(e);
                }
            };
        let indices = match ctx.upload_buffer(
            &name("indices"),
            slice_bytes(&order),
            vk::BufferUsageFlags::INDEX_BUFFER,
        ) {
            Ok(indices) => indices,
            Err(e) => {
                ctx.destroy_buffer(vertices);
                ctx.destroy_buffer(shading);
                return Err(e);
            }
        };
        let (data, direct) = instance_data(mesh);
        let instances = match data.is_empty() {
            true => None,
            false => match ctx.upload_buffer(
                &name("instances"),
                slice_bytes(&data),
                vk::BufferUsageFlags::VERTEX_BUFFER,
            ) {
                Ok(instances) => Some(instances),
                Err(e) => {
                    let caps = None;
                    MeshBuffers { vertices, shading, indices, instances: None, caps }.destroy(ctx);
                    return Err(e);
                }
            },
        };
        self.draws.push(Draw {
            mesh: id,
            vertex_buffer: vertices.raw,
            shading_buffer: shading.raw,
            index_buffer: indices.raw,
            bounds,
            first_index: 0,
            index_count: mesh.indices.len() as u32,
            vertex_offset: 0,
            material: mesh.material,
            coloured: coloured(mesh),
            instances: instances.as_ref().map(|b| Instances {
                buffer: b.raw,
                first: 0,
                direct,
                mirrored: data.len() as u32 - direct,
            }),
            backs,
            caps: None,
        });
        let mut buffers = MeshBuffers { vertices, shading, indices, instances, caps: None };
        let draw = self.draws.len() - 1;
        let once = data.is_empty();
        let (corners, caps) = cap_vertices(std::iter::once((&self.draws[draw].backs, once)));
        if !corners.is_empty() {
            let usage = vk::BufferUsageFlags::VERTEX_BUFFER;
            match ctx.upload_buffer(&name("caps"), slice_bytes(&corners), usage) {
                Ok(b) => {
                    self.draws[draw].caps = caps[0].map(|c| Caps { buffer: b.raw, ..c });
                    buffers.caps = Some(b);
                }
                Err(e) => {
                    self.draws.pop();
                    buffers.destroy(ctx);
                    return Err(e);
                }
            }
        }
        self.added.push((id, buffers));
        Ok(())
    }

    /// Uploads a new shading field for the meshes in `fields` (each mesh's field, one value per
    /// vertex, smoothed by `smoothing`), for [`GpuScene::use_shading`]. The scene's shared buffer is
    /// made anew whole: a mesh of it that `fields` leaves out (a removed one) gets zeros.
    pub fn upload_shading(
        &self,
        ctx: &Context,
        fields: &[(MeshId, &[[f32; 4]])],
        smoothing: f32,
    ) -> Result<NewShading> {
        let field_of = |id: MeshId| fields.iter().find(|(m, _)| *m == id).map(|(_, f)| *f);
        let shared_len = self.shading.size as usize / std::mem::size_of::<[f32; 4]>();
        let mut shared = vec![[0.0f32; 4]; shared_len];
        for draw in self.draws.iter().filter(|d| d.shading_buffer == self.shading.raw) {
            if let Some(field) = field_of(draw.mesh) {
                let start = (draw.vertex_offset as usize).min(shared_len);
                let end = (start + field.len()).min(shared_len);
                shared[start..end].copy_from_slice(&field[..end - start]);
            }
        }
        let shared = ctx.upload_buffer("shading field", slice_bytes(&shared), SHADING_USAGE)?;
        let mut made = NewShading { shared, added: Vec::new(), smoothing };
        for (id, _) in &self.added {
            let Some(field) = field_of(*id) else { continue };
            match ctx.upload_buffer("mesh shading field", slice_bytes(field), SHADING_USAGE) {
                Ok(buffer) => made.added.push((*id, buffer)),
                Err(e) => {
                    made.destroy(ctx);
                    return Err(e);
                }
            }
        }
        Ok(made)
    }

    /// Draws with the shading field of [`GpuScene::upload_shading`] from the next frame on, and
    /// returns the buffers it replaces, for the caller to destroy once no pending frame reads
    /// them.
    pub fn use_shading(&mut self, new: NewShading) -> Vec<Buffer> {
        self.smoothing = new.smoothing;
        let previous = std::mem::replace(&mut self.shading, new.shared);
        for draw in self.draws.iter_mut().filter(|d| d.shading_buffer == previous.raw) {
            draw.shading_buffer = self.shading.raw;
        }
        let mut old = vec![previous];
        for (id, buffer) in new.added {
            let Some((_, buffers)) = self.added.iter_mut().find(|(m, _)| *m == id) else {
                old.push(buffer);
                continue;
            };
            let previous = std::mem::replace(&mut buffers.shading, buffer);
            for draw in self.draws.iter_mut().filter(|d| d.mesh == id) {
                draw.shading_buffer = buffers.shading.raw;
            }
            old.push(previous);
        }
        old
    }

    /// Stops drawing mesh `id`. Returns `None` for an unknown mesh, else the buffers the mesh
    /// owned (`Some(None)` for a mesh of the scene's shared buffers, which stay until the scene
    /// goes), for the caller to destroy once no pending frame reads them.
    pub fn remove_mesh(&mut self, id: MeshId) -> Option<Option<MeshBuffers>> {
        let at = self.draws.iter().position(|d| d.mesh == id)?;
        self.draws.remove(at);
        let owned = self.added.iter().position(|(m, _)| *m == id);
        Some(owned.map(|at| self.added.remove(at).1))
    }

    /// Destroys the scene's GPU objects. The GPU must be done with them.
    pub fn destroy(self, ctx: &Context) {
        for (_, buffers) in self.added {
            buffers.destroy(ctx);
        }
        Partial {
            vertices: Some(self.vertices),
            shading: Some(self.shading),
            indices: Some(self.indices),
            instances: self.instances,
            caps: self.caps,
            textures: self.textures,
            white: Some(self.white),
            samplers: self.samplers.to_vec(),
            pool: self.pool,
        }
        .destroy(ctx);
    }
}

#[derive(Default)]
struct Partial {
    vertices: Option<Buffer>,
    shading: Option<Buffer>,
    indices: Option<Buffer>,
    instances: Option<Buffer>,
    caps: Option<Buffer>,
    textures: Vec<Image>,
    white: Option<Image>,
    samplers: Vec<vk::Sampler>,
    pool: vk::DescriptorPool,
}

impl Partial {
    fn destroy(self, ctx: &Context) {
        // SAFETY: created on this device; the GPU is done with them (callers' contract).
        unsafe {
            ctx.device().destroy_descriptor_pool(self.pool, None);
            for sampler in self.samplers {
                ctx.device().destroy_sampler(sampler, None);
            }
        }
        self.textures.into_iter().chain(self.white).for_each(|t| ctx.destroy_image(t));
        let buffers = self.vertices.into_iter().chain(self.shading).chain(self.indices);
        buffers.chain(self.instances).chain(self.caps).for_each(|b| ctx.destroy_buffer(b));
    }
}

/// The scene's vertices, instances, textures, samplers and material sets, into `partial` (which
/// destroys them if a later step fails); the materials' GPU state.
fn upload_parts(
    ctx: &Context,
    scene: &Scene,
    material_layout: vk::DescriptorSetLayout,
    (vertices, instances): (&[Vertex], &[InstanceData]),
    partial: &mut Partial,
) -> Result<Vec<GpuMaterial>> {
    let vertex_usage = vk::BufferUsageFlags::VERTEX_BUFFER;
    partial.vertices = Some(ctx.upload_buffer("vertices", slice_bytes(vertices), vertex_usage)?);
    if !instances.is_empty() {
        let data = slice_bytes(instances);
        partial.instances = Some(ctx.upload_buffer("instances", data, vertex_usage)?);
    }
    partial.white =
        Some(upload_texture(ctx, "white", vk::Format::R8G8B8A8_UNORM, 1, 1, &[255; 4])?);
    // The same texel data may serve as sRGB colour (map_Kd) and as linear data (map_Ka):
    // each use gets an image of the right format.
    let mut uses: Vec<(usize, vk::Format)> = Vec::new();
    for m in &scene.materials {
        if let Some(t) = m.diffuse_texture {
            uses.push((t, vk::Format::R8G8B8A8_SRGB));
        }
        if let Some(t) = m.ambient_texture {
            uses.push((t, vk::Format::R8G8B8A8_UNORM));
        }
    }
    uses.sort_by_key(|&(t, f)| (t, f.as_raw()));
    uses.dedup();
    for &(t, format) in &uses {
        let texture = &scene.textures[t];
        let image = upload_texture(
            ctx,
            &texture.name,
            format,
            texture.width,
            texture.height,
            &texture.rgba8,
        )?;
        partial.textures.push(image);
    }
    for filter in [vk::Filter::LINEAR, vk::Filter::NEAREST] {
        partial.samplers.push(create_sampler(ctx.device(), filter)?);
    }
    let count = scene.materials.len().max(1) as u32;
    partial.pool = descriptors::pool(ctx.device(), &MATERIAL_BINDINGS, count)?;
    let sets =
        descriptors::allocate(ctx.device(), partial.pool, material_layout, scene.materials.len())?;
    let white = partial.white.as_ref().map(|w| w.view).unwrap_or_default();
    let mut materials = Vec::new();
    for (index, (material, set)) in scene.materials.iter().zip(sets).enumerate() {
        let binding = |texture: Option<usize>, format: vk::Format| match texture {
            Some(t) => {
                let slot = uses.iter().position(|&u| u == (t, format)).unwrap_or(0);
                let sampler = match scene.textures[t].filter {
                    Filter::Linear => partial.samplers[0],
                    Filter::Nearest => partial.samplers[1],
                };
                Resource::SampledImage(partial.textures[slot].view, sampler)
            }
            None => Resource::SampledImage(white, partial.samplers[1]),
        };
        descriptors::write(
            ctx.device(),
            set,
            &[
                (0, binding(material.diffuse_texture, vk::Format::R8G8B8A8_SRGB)),
                (1, binding(material.ambient_texture, vk::Format::R8G8B8A8_UNORM)),
            ],
        );
        let [r, g, b] = material.diffuse;
        materials.push(GpuMaterial {
            set,
            uniforms: MaterialUniforms {
                diffuse: [r, g, b, 1.0],
                _pad: 0.0,
                has_diffuse_texture: material.diffuse_texture.is_some() as u32,
                has_ambient_texture: material.ambient_texture.is_some() as u32,
                index: index as u32,
            },
        });
    }
    Ok(materials)
}

fn upload_texture(
    ctx: &Context,
    name: &str,
    format: vk::Format,
    width: u32,
    height: u32,
    rgba8: &[u8],
) -> Result<Image> {
    ctx.require_format(
        format,
        vk::FormatFeatureFlags::SAMPLED_IMAGE | vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR,
        "textures",
    )?;
    ctx.upload_image(name, ImageDesc::new_2d(format, vk::Extent2D { width, height }), rgba8)
}

fn create_sampler(device: &ash::Device, filter: vk::Filter) -> Result<vk::Sampler> {
    let info = vk::SamplerCreateInfo::default()
        .mag_filter(filter)
        .min_filter(filter)
        .mipmap_mode(vk::SamplerMipmapMode::NEAREST)
        .address_mode_u(vk::SamplerAddressMode::REPEAT)
        .address_mode_v(vk::SamplerAddressMode::REPEAT)
        .address_mode_w(vk::SamplerAddressMode::REPEAT)
        .max_lod(0.0);
    // SAFETY: a valid create info.
    unsafe { device.create_sampler(&info, None) }
        .map_err(|result| Error::Vulkan { call: "vkCreateSampler", result })
}
/// What a draw makes the G-buffer pass read besides positions and normals: its material's
/// textures (and so the texture coordinates), its vertex colours, its instances. A pipeline
/// that reads less is a CPU driver's saving (every interpolated input and texture read costs
/// each fragment); one that reads more textures or colours draws the same. Instanced draws
/// have pipelines of their own (another vertex shader, a third vertex binding, a dynamic front
/// face for mirroring instances).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DrawFeatures {
    /// The material has a diffuse or an ambient texture.
    pub textured: bool,
    /// Some vertex colour is not white.
    pub coloured: bool,
    /// The mesh is drawn at its instances ([`crate::scene::Mesh::instances`]).
    pub instanced: bool,
}

impl DrawFeatures {
    /// Everything a mesh drawn once reads: draws any mesh without instances.
    pub const ALL: DrawFeatures = DrawFeatures { textured: true, coloured: true, instanced: false };

    /// Whether a pipeline for these features draws a mesh of `other`'s: it reads at least as
    /// much, and is instanced alike.
    pub fn covers(self, other: DrawFeatures) -> bool {
        (self.textured || !other.textured)
            && (self.coloured || !other.coloured)
            && self.instanced == other.instanced
    }
}

/// The bindings of a material's set.
pub const MATERIAL_BINDINGS: [descriptors::Binding; 2] = [
    (0, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, vk::ShaderStageFlags::FRAGMENT),
    (1, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, vk::ShaderStageFlags::FRAGMENT),
];
