//! The renderer's copy of the scene besides the GPU's: each mesh's geometry, the lights, the bounds, the object-space edge records; what a change of scene retires and when it is freed; the calls that change the scene between frames.

use super::*;

/// What the renderer keeps of the scene besides its GPU copy.
pub(super) struct SceneState {
    pub(super) gpu: GpuScene,
    pub(super) lights: Lights,
    pub(super) materials: Vec<Material>,
    pub(super) bounds: Bounds,
    pub(super) triangles: usize,
    /// Each drawn mesh's positions and indices, for the object-space contours' edge records.
    pub(super) geometry: Vec<(MeshId, Geometry)>,
    /// The edge records of the meshes drawn, while the style's line method is `Object`.
    pub(super) contours: Option<EdgeRecords>,
    /// The interior lines' data of the meshes drawn, while the style draws any.
    pub(super) interior: Option<InteriorRecords>,
}

/// A mesh's positions, own shading field (normal and curvature), triangle indices and
/// material, kept on the host.
pub(super) struct Geometry {
    pub(super) positions: Vec<[f32; 3]>,
    pub(super) field: Vec<[f32; 4]>,
    pub(super) indices: Vec<u32>,
    pub(super) material: usize,
    /// The mesh's instances ([`Mesh::instances`]): the positions are the mesh's own.
    pub(super) instances: Vec<Mat4>,
}

impl Geometry {
    pub(super) fn of(mesh: &Mesh) -> Geometry {
        Geometry {
            positions: mesh.vertices.iter().map(|v| v.position).collect(),
            field: crate::scene::smoothing::own_field(mesh),
            indices: mesh.indices.clone(),
            material: mesh.material,
            instances: mesh.instances.clone(),
        }
    }

    /// The positions and triangles at every placement, in world coordinates (the contour
    /// pass's edges are the world's), the triangles turned over where a placement mirrors.
    pub(super) fn placed(&self) -> (Vec<[f32; 3]>, Vec<u32>) {
        if self.instances.is_empty() {
            return (self.positions.clone(), self.indices.clone());
        }
        let (mut positions, mut indices) = (Vec::new(), Vec::new());
        for t in &self.instances {
            let base = positions.len() as u32;
            let world = t.as_dmat4();
            positions.extend(self.positions.iter().map(|&p| {
                world.transform_point3(glam::Vec3::from(p).as_dvec3()).as_vec3().to_array()
            }));
            let mirrored = world.determinant() < 0.0;
            for tri in self.indices.chunks_exact(3) {
                let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i + base);
                indices.extend(if mirrored { [a, c, b] } else { [a, b, c] });
            }
        }
        (positions, indices)
    }
}

/// The edge records of `geometry` on the GPU (none without edges).
pub(super) fn edge_records(
    ctx: &Context,
    geometry: &[(MeshId, Geometry)],
) -> Result<Option<EdgeRecords>> {
    let placed: Vec<_> = geometry.iter().map(|(_, g)| (g.placed(), g.material)).collect();
    let meshes = placed.iter().map(|((p, i), m)| (p.iter().copied(), &i[..], *m));
    let edges = crate::gpu::contours::records(meshes).ok_or_else(|| {
        Error::invalid("scene", "too many distinct positions for the contour pass (2^30)")
    })?;
    EdgeRecords::new(ctx, &edges)
}

/// The interior-line data of `geometry` for `style` on the GPU: none when the style draws no
/// interior line (or there is nothing to draw). Each mesh's curvature is estimated on its
/// shading field smoothed as `style` shades ([`crate::scene::smoothing`]), meshes in parallel:
/// `smoothed`'s fields where given (one per mesh of `geometry`, as the scene's upload smoothed
/// them), else smoothed here. Reports [`Stage::Curvature`] to `prep` by meshes done, and
/// stops with [`Error::Cancelled`] before a mesh once it is cancelled.
pub(super) fn interior_records(
    ctx: &Context,
    geometry: &[(MeshId, Geometry)],
    style: &Style,
    smoothed: Option<&[Vec<[f32; 4]>]>,
    prep: &Preparation<'_>,
) -> Result<Option<InteriorRecords>> {
    if !style.lines.any_interior() {
        return Ok(None);
    }
    prep.report(Stage::Curvature, 0.0);
    let done = std::sync::atomic::AtomicUsize::new(0);
    let smoothing = style.shading.smoothing;
    let smoothed = smoothed.filter(|fields| fields.len() == geometry.len());
    let items: Vec<(&Geometry, Option<&Vec<[f32; 4]>>)> =
        geometry.iter().enumerate().map(|(i, (_, g))| (g, smoothed.map(|f| &f[i]))).collect();
    let meshes = crate::scene::smoothing::parallel_map(&items, |&(g, given)| {
        if prep.cancelled() {
            return None;
        }
        let smoothed_here;
        let field = match given {
            Some(field) => field,
            None => {
                smoothed_here = crate::scene::smoothing::smooth_field(
                    &g.positions,
                    &g.field,
                    &g.indices,
                    smoothing,
                );
                &smoothed_here
            }
        };
        let normals: Vec<[f32; 3]> = field.iter().map(|f| [f[0], f[1], f[2]]).collect();
        let mesh = MeshInterior::new(&g.positions, &normals, &g.indices);
        let done = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        prep.report(Stage::Curvature, done as f32 / items.len().max(1) as f32);
        Some(mesh)
    });
    let meshes: Vec<_> = meshes.into_iter().collect::<Option<_>>().ok_or(Error::Cancelled)?;
    let placed =
        meshes.iter().zip(geometry).map(|(m, (_, g))| (m, &g.indices[..], &g.instances[..]));
    let set = InteriorSet::of(placed);
    InteriorRecords::new(ctx, &set, smoothing)
}

/// Warns (the `log` crate) of each `[materials."NAME"]` table of `style` that names none of
/// `materials`: a typo, or a style meant for another model. The `gongbi` preset's tables for
/// the built-in scene ([`Style::built_in_scene_inks`]), as the preset has them, are not warned
/// of: every model rendered in the preset would be.
pub(super) fn warn_unknown_materials(style: &Style, materials: &[Material]) {
    let names: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
    let preset = Style::built_in_scene_inks();
    let from_preset =
        |name: &str| preset.iter().any(|(n, m)| n == name && style.material_style(name) == Some(m));
    for name in style.unknown_materials(&names).into_iter().filter(|n| !from_preset(n)) {
        log::warn!(
            "the style's [materials.{}] names no material of the scene",
            crate::style::file::quote_key(name)
        );
    }
}

/// The shading field of every drawn mesh of `scene` smoothed by `smoothing`, uploaded; with the
/// fields themselves, in `scene.geometry`'s order, for [`Renderer::refresh_interior`].
pub(super) fn smoothed_fields(
    ctx: &Context,
    scene: &SceneState,
    smoothing: f32,
) -> Result<(crate::gpu::scene::NewShading, Vec<Vec<[f32; 4]>>)> {
    let fields: Vec<Vec<[f32; 4]>> =
        crate::scene::smoothing::parallel_map(&scene.geometry, |(_, g)| {
            crate::scene::smoothing::smooth_field(&g.positions, &g.field, &g.indices, smoothing)
        });
    let ids = scene.geometry.iter().map(|(id, _)| *id);
    let uploads: Vec<(MeshId, &[[f32; 4]])> =
        ids.zip(&fields).map(|(id, f)| (id, &f[..])).collect();
    let shading = scene.gpu.upload_shading(ctx, &uploads, smoothing)?;
    Ok((shading, fields))
}

impl SceneState {
    /// Recomputes the bounds and triangle count after meshes came or went (an empty scene
    /// keeps its last bounds, for the depth view's range).
    pub(super) fn refresh(&mut self) {
        let draws = &self.gpu.draws;
        let instances = |d: &crate::gpu::scene::Draw| {
            d.instances.map_or(1, |i| (i.direct + i.mirrored) as usize)
        };
        self.triangles = draws.iter().map(|d| d.index_count as usize / 3 * instances(d)).sum();
        let union = draws
            .iter()
            .map(|d| d.bounds)
            .reduce(|a, b| Bounds { min: a.min.min(b.min), max: a.max.max(b.max) });
        if let Some(bounds) = union {
            self.bounds = bounds;
        }
    }
}

/// GPU objects no frame recorded from now on uses, destroyed once the frames that may are done.
pub(super) enum Retired {
    Scene(Box<GpuScene>),
    Mesh(Box<MeshBuffers>),
    Contours(EdgeRecords),
    Interior(InteriorRecords),
    Buffers(Vec<crate::vk::memory::Buffer>),
}

impl Retired {
    pub(super) fn destroy(self, ctx: &Context) {
        match self {
            Retired::Scene(scene) => scene.destroy(ctx),
            Retired::Mesh(buffers) => buffers.destroy(ctx),
            Retired::Buffers(buffers) => buffers.into_iter().for_each(|b| ctx.destroy_buffer(b)),
            Retired::Contours(records) => records.destroy(ctx),
            Retired::Interior(records) => records.destroy(ctx),
        }
    }
}

/// Whether objects retired when `stamp` frames had been recorded (frames `0..stamp` may read
/// them) are free once frame `frame` is being recorded with `in_flight` frames in flight: by
/// the record contract, frames up to `frame − in_flight` have finished.
pub(super) fn retired_is_free(stamp: u64, frame: u64, in_flight: u64) -> bool {
    stamp == 0 || frame + 1 >= stamp + in_flight
}

impl Renderer {
    /// Uploads a scene, replacing the previous one (and every mesh added to it). Frames
    /// recorded before still draw the old scene; it is destroyed once they are done (see the
    /// [module docs](crate::renderer)). The scene's meshes with triangles get new [`MeshId`]s, in scene
    /// order: [`Renderer::mesh_ids`].
    ///
    /// The renderer keeps a host copy of each mesh's positions and indices (12 bytes a vertex
    /// and 12 a triangle), whatever the style, so that object-space lines
    /// ([`crate::style::LineMethod::Object`]) can be switched on at any time; with them on,
    /// this also builds and uploads the scene's edge records.
    pub fn set_scene(&mut self, scene: &Scene) -> Result<()> {
        self.set_scene_with(scene, &Preparation::default())
    }

    /// [`Renderer::set_scene`], reporting each stage of the preparation to `prep` as it goes
    /// (the smoothing, ordering and upload at once, then the line records and the
    /// curvature; [`crate::scene::progress`]) and stopping with [`Error::Cancelled`] once it
    /// is cancelled: the renderer then keeps the scene it had, and draws it as before.
    pub fn set_scene_with(&mut self, scene: &Scene, prep: &Preparation<'_>) -> Result<()> {
        let bounds = scene.bounds().ok_or_else(|| Error::invalid("scene", "no vertices"))?;
        // The shading pipelines, the composite's with them.
        self.prepare_shading(&self.style.clone(), Some(&scene.lights), &scene.materials)?;
        let layout = self.gbuffer.as_ref().map(|g| g.material_layout).unwrap_or_default();
        let ids = (layout, MeshId(self.next_mesh));
        let (gpu, fields) = GpuScene::new(&self.ctx, scene, &self.style, ids, prep)?;
        let features: Vec<_> = gpu.draws.iter().map(|d| gpu.features(d)).collect();
        if let Err(e) = self.prepare_gbuffer(&features) {
            gpu.destroy(&self.ctx);
            return Err(e);
        }
        // The drawn meshes, in the order GpuScene gave them ids.
        let drawn = scene.meshes.iter().filter(|m| !m.indices.is_empty() && !m.vertices.is_empty());
        let geometry: Vec<_> =
            gpu.draws.iter().zip(drawn).map(|(d, m)| (d.mesh, Geometry::of(m))).collect();
        let contours = match self.style.lines.method {
            LineMethod::Object => match prep.check().and_then(|()| {
                prep.report(Stage::Lines, 0.0);
                let records = edge_records(&self.ctx, &geometry);
                prep.report(Stage::Lines, 1.0);
                records
            }) {
                Ok(records) => records,
                Err(e) => {
                    gpu.destroy(&self.ctx);
                    return Err(e);
                }
            },
            LineMethod::Screen => None,
        };
        let interior = interior_records(&self.ctx, &geometry, &self.style, Some(&fields), prep);
        let interior = match interior {
            Ok(records) => records,
            Err(e) => {
                if let Some(records) = contours {
                    records.destroy(&self.ctx);
                }
                gpu.destroy(&self.ctx);
                return Err(e);
            }
        };
        drop(fields);
        self.next_mesh += gpu.draws.len() as u64;
        if let Some(old) = self.scene.take() {
            self.retire_scene(old);
        }
        warn_unknown_materials(&self.style, &scene.materials);
        self.scene = Some(SceneState {
            gpu,
            lights: scene.lights.clone(),
            materials: scene.materials.clone(),
            bounds,
            triangles: scene.triangle_count(),
            geometry,
            contours,
            interior,
        });
        Ok(())
    }

    /// The meshes drawn, in drawing order: those of [`Renderer::set_scene`] that have
    /// triangles, then those added since.
    pub fn mesh_ids(&self) -> Vec<MeshId> {
        self.scene.as_ref().map_or_else(Vec::new, |s| s.gpu.draws.iter().map(|d| d.mesh).collect())
    }

    /// Adds a mesh to the scene from the next recorded frame on: uploads its vertices and
    /// indices into buffers of its own (waiting for the upload) and returns its id.
    /// `mesh.material` indexes the materials of the scene given to [`Renderer::set_scene`].
    ///
    /// Errors: [`Error::Invalid`] without a scene, or for a mesh without triangles, with an
    /// index out of range, a material that does not exist or a non-finite vertex.
    pub fn add_mesh(&mut self, mesh: &Mesh) -> Result<MeshId> {
        let Some(scene) = self.scene.as_mut() else {
            return Err(Error::invalid("add_mesh", "no scene yet (call set_scene first)"));
        };
        let what = format!("mesh {}", mesh.name);
        crate::gpu::scene::validate_mesh(mesh, &what, scene.materials.len())?;
        let id = MeshId(self.next_mesh);
        scene.gpu.add_mesh(&self.ctx, mesh, id)?;
        self.next_mesh += 1;
        scene.geometry.push((id, Geometry::of(mesh)));
        scene.refresh();
        let features = scene.gpu.draws.last().map(|d| scene.gpu.features(d));
        let prepared = self.prepare_gbuffer(features.as_slice());
        let refreshed = prepared.and_then(|()| self.refresh_contours());
        if let Err(e) = refreshed.and_then(|()| self.refresh_interior(None)) {
            // Back to the scene as it was: the mesh's buffers go once no frame reads them.
            self.remove_mesh(id)?;
            return Err(e);
        }
        Ok(id)
    }

    /// Builds the G-buffer pipelines for draws of `features`, those not built before.
    pub(super) fn prepare_gbuffer(
        &mut self,
        features: &[crate::passes::gbuffer::DrawFeatures],
    ) -> Result<()> {
        let Some(gbuffer) = self.gbuffer.as_mut() else { return Ok(()) };
        for &f in features {
            gbuffer.prepare(self.ctx.device(), f)?;
        }
        Ok(())
    }

    /// Removes a mesh from the scene from the next recorded frame on. Its buffers (if it was
    /// added by [`Renderer::add_mesh`]) are destroyed once no recorded frame can still read
    /// them; a mesh of [`Renderer::set_scene`] shares the scene's buffers, which go with the
    /// scene. Errors: [`Error::Invalid`] for a mesh not in the scene (never added, already
    /// removed, or of a replaced scene).
    pub fn remove_mesh(&mut self, id: MeshId) -> Result<()> {
        let removed = self.scene.as_mut().and_then(|scene| {
            let removed = scene.gpu.remove_mesh(id)?;
            scene.geometry.retain(|(mesh, _)| *mesh != id);
            scene.refresh();
            Some(removed)
        });
        match removed {
            None => return Err(Error::invalid("mesh", format!("{id:?} is not in the scene"))),
            Some(None) => {}
            Some(Some(buffers)) => self.retire(Retired::Mesh(Box::new(buffers))),
        }
        // The mesh is gone whatever happens here; without new records the old ones would
        // still draw its lines, so they go too.
        let contours = self.refresh_contours();
        let interior = self.refresh_interior(None);
        contours.and(interior)
    }

    /// Rebuilds the contour records from the scene's meshes when the line method is `Object`
    /// (and drops them otherwise), retiring the old ones. On failure there are none: the
    /// frames draw no object-space lines until the next successful call.
    pub(super) fn refresh_contours(&mut self) -> Result<()> {
        let Some(scene) = self.scene.as_mut() else { return Ok(()) };
        let old = scene.contours.take();
        let new = match self.style.lines.method {
            LineMethod::Object => edge_records(&self.ctx, &scene.geometry),
            LineMethod::Screen => Ok(None),
        };
        if let Some(old) = old {
            self.retire(Retired::Contours(old));
        }
        if let Some(scene) = self.scene.as_mut() {
            scene.contours = new?;
        }
        Ok(())
    }

    /// Rebuilds the interior lines' data from the scene's meshes when the style draws any
    /// (and drops it otherwise), retiring the old data; `smoothed` are the meshes' shading
    /// fields where the caller has them smoothed as the style shades (see [`interior_records`]).
    /// On failure there is none: the frames draw no interior lines until the next successful
    /// call.
    pub(super) fn refresh_interior(&mut self, smoothed: Option<&[Vec<[f32; 4]>]>) -> Result<()> {
        let Some(scene) = self.scene.as_mut() else { return Ok(()) };
        let old = scene.interior.take();
        let new = interior_records(
            &self.ctx,
            &scene.geometry,
            &self.style,
            smoothed,
            &Preparation::default(),
        );
        if let Some(old) = old {
            self.retire(Retired::Interior(old));
        }
        if let Some(scene) = self.scene.as_mut() {
            scene.interior = new?;
        }
        Ok(())
    }

    /// Retires everything a replaced scene owns on the GPU.
    pub(super) fn retire_scene(&mut self, old: SceneState) {
        self.retire(Retired::Scene(Box::new(old.gpu)));
        if let Some(records) = old.contours {
            self.retire(Retired::Contours(records));
        }
        if let Some(records) = old.interior {
            self.retire(Retired::Interior(records));
        }
    }

    /// Draws mesh `id` with material `material` (an index into the scene's materials) from
    /// the next recorded frame on. With object-space lines this rebuilds the edge records (the
    /// material boundaries move), an upload; on its failure the mesh keeps its material.
    pub fn set_mesh_material(&mut self, id: MeshId, material: usize) -> Result<()> {
        let scene = self.scene.as_mut().ok_or_else(|| Error::invalid("mesh", "no scene yet"))?;
        if material >= scene.materials.len() {
            return Err(Error::invalid("material", format!("{material} does not exist")));
        }
        let draw = scene
            .gpu
            .draws
            .iter_mut()
            .find(|d| d.mesh == id)
            .ok_or_else(|| Error::invalid("mesh", format!("{id:?} is not in the scene")))?;
        let previous = std::mem::replace(&mut draw.material, material);
        if let Some((_, geometry)) = scene.geometry.iter_mut().find(|(mesh, _)| *mesh == id) {
            geometry.material = material;
        }
        if previous == material {
            return Ok(());
        }
        // The object-space material boundaries move with it.
        match self.refresh_contours() {
            Ok(()) => Ok(()),
            Err(e) => {
                // Back to the previous material (and its records: the rebuild made none).
                self.set_mesh_material(id, previous)?;
                Err(e)
            }
        }
    }

    /// Changes material `index` of the scene (its colour, ambient factor and name) from the
    /// next recorded frame on, with no upload (and a pipeline built only the first time the
    /// scene's materials come to be painted differently). Its textures cannot change this way (they are
    /// bound when the scene is uploaded): a `material` whose `diffuse_texture` or
    /// `ambient_texture` differs from the scene's is an [`Error::Invalid`]; use
    /// [`Renderer::set_scene`] for that.
    pub fn set_material(&mut self, index: usize, material: &Material) -> Result<()> {
        let scene =
            self.scene.as_mut().ok_or_else(|| Error::invalid("material", "no scene yet"))?;
        let Some(current) = scene.materials.get(index) else {
            return Err(Error::invalid("material", format!("{index} does not exist")));
        };
        if (current.diffuse_texture, current.ambient_texture)
            != (material.diffuse_texture, material.ambient_texture)
        {
            return Err(Error::invalid(
                format!("material {index} ({})", material.name),
                "its textures change only with set_scene",
            ));
        }
        // The pipelines that read each pixel's material, if the materials now differ and none
        // were built before (once).
        let mut materials = scene.materials.clone();
        materials[index] = material.clone();
        let lights = scene.lights.clone();
        self.prepare_shading(&self.style.clone(), Some(&lights), &materials)?;
        let scene =
            self.scene.as_mut().ok_or_else(|| Error::invalid("material", "no scene yet"))?;
        scene.gpu.set_material(index, material)?;
        scene.materials[index] = material.clone();
        Ok(())
    }

    /// Hands `retired` over for destruction once the frames recorded so far are done.
    pub(super) fn retire(&mut self, retired: Retired) {
        if self.next_frame == 0 {
            retired.destroy(&self.ctx);
        } else {
            self.retired.push((self.next_frame, retired));
        }
    }

    /// Destroys what no pending frame can read while frame `frame` is being recorded (all of
    /// it with `None`: the device is idle).
    pub(super) fn free_retired(&mut self, frame: Option<u64>) {
        let in_flight = self.frames_in_flight as u64;
        let (free, keep): (Vec<_>, Vec<_>) = std::mem::take(&mut self.retired)
            .into_iter()
            .partition(|(stamp, _)| frame.map_or(true, |f| retired_is_free(*stamp, f, in_flight)));
        self.retired = keep;
        for (_, retired) in free {
            retired.destroy(&self.ctx);
        }
    }

    /// Replaces the scene's lights (no upload). While the style has its own rig
    /// ([`Style::lights`](crate::style::Style::lights)), frames are lit by that instead.
    pub fn set_lights(&mut self, lights: &Lights) -> Result<()> {
        crate::gpu::scene::validate_lights(lights)?;
        let materials = self.materials().to_vec();
        self.prepare_shading(&self.style.clone(), Some(lights), &materials)?;
        if let Some(scene) = &mut self.scene {
            scene.lights = lights.clone();
        }
        Ok(())
    }

    /// The scene's materials (none without a scene).
    pub(super) fn materials(&self) -> &[Material] {
        self.scene.as_ref().map_or(&[], |s| &s.materials[..])
    }
}
