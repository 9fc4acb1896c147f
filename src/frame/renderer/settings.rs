//! The style and the view: the pipelines a style or a view needs (built in the call that changes it, never in a frame), the silk image, the composite's descriptor set.

use super::*;

/// The style's silk image on the GPU (or one white texel when it names none).
pub(super) struct SilkImage {
    pub(super) path: Option<std::path::PathBuf>,
    pub(super) image: Image,
    pub(super) sampler: vk::Sampler,
    pub(super) size: (u32, u32),
    /// The mean colour, linear.
    pub(super) mean: [f32; 3],
}

impl SilkImage {
    pub(super) fn load(ctx: &Context, path: Option<&std::path::Path>) -> Result<Self> {
        let (rgba, size) = match path {
            Some(path) => {
                let cannot =
                    |e: String| Error::asset(path, format!("cannot read the silk image: {e}"));
                let limit = crate::scene::files::LoadLimits::default().max_image_bytes;
                let raise = crate::scene::files::IMAGE_LIMIT;
                let bytes = crate::scene::files::read_regular(path, limit, raise)
                    .map_err(|e| cannot(e.into()))?;
                let image =
                    image::load_from_memory(&bytes).map_err(|e| cannot(e.to_string()))?.to_rgba8();
                let size = image.dimensions();
                (image.into_raw(), size)
            }
            None => (vec![255; 4], (1, 1)),
        };
        let texels = (size.0 as usize * size.1 as usize).max(1);
        let mut mean = [0f64; 3];
        for texel in rgba.chunks_exact(4) {
            for c in 0..3 {
                mean[c] += srgb_to_linear(texel[c] as f32 / 255.0) as f64 / texels as f64;
            }
        }
        let desc = ImageDesc::new_2d(
            vk::Format::R8G8B8A8_SRGB,
            vk::Extent2D { width: size.0, height: size.1 },
        );
        let image = ctx.upload_image("silk image", desc, &rgba)?;
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(vk::Filter::LINEAR)
            .min_filter(vk::Filter::LINEAR)
            .address_mode_u(vk::SamplerAddressMode::REPEAT)
            .address_mode_v(vk::SamplerAddressMode::REPEAT)
            .address_mode_w(vk::SamplerAddressMode::REPEAT)
            .max_lod(0.0);
        // SAFETY: a valid create info.
        match unsafe { ctx.device().create_sampler(&info, None) } {
            Ok(sampler) => Ok(SilkImage {
                path: path.map(|p| p.to_path_buf()),
                image,
                sampler,
                size,
                mean: mean.map(|m| m as f32),
            }),
            Err(result) => {
                ctx.destroy_image(image);
                Err(Error::Vulkan { call: "vkCreateSampler", result })
            }
        }
    }

    pub(super) fn destroy(self, ctx: &Context) {
        // SAFETY: ours; the GPU is done with it (callers wait first).
        unsafe { ctx.device().destroy_sampler(self.sampler, None) };
        ctx.destroy_image(self.image);
    }
}

/// The composite pipeline a frame of `view` with `style` at `extent` needs, for materials that
/// differ as `differ` says ([`materials_differ`]).
pub(super) fn composite_variant(
    view: View,
    style: &Style,
    extent: vk::Extent2D,
    differ: Differ,
) -> Variant {
    let radius = ink_radius([style.widest_line(extent.height), 0.0, 0.0]);
    let object_lines = style.lines.method == LineMethod::Object;
    Variant::new(view, radius, Layers::of(style), object_lines)
        .interior(style.lines.any_interior())
        .per_material(differ.paint, differ.lines)
        .water_radius(water_radius(style, extent.height))
}

impl Renderer {
    /// The composite variant of the renderer's next frames with `style` at `extent`.
    pub(super) fn composite_variant(
        &self,
        view: View,
        style: &Style,
        extent: vk::Extent2D,
        differ: Differ,
        shade: shading::Variant,
    ) -> Variant {
        composite_variant(view, style, extent, differ)
            .classes(self.composite_classes)
            .shading(shade)
    }

    /// Whether the composite draws in classes (the default: see [`crate::passes::classes`]),
    /// or every pixel with one pipeline that computes everything. The picture is the same bit
    /// for bit (`tests/classes.rs`); off is for checking that, and for measuring what the
    /// classes save (`gongbi bench --no-classes`). The first frame after a change builds the
    /// pipelines it needs.
    pub fn set_composite_classes(&mut self, classes: bool) -> Result<()> {
        let previous = std::mem::replace(&mut self.composite_classes, classes);
        if let Err(e) = self.prepare_composite(self.view, &self.style.clone(), self.extent) {
            self.composite_classes = previous;
            return Err(e);
        }
        Ok(())
    }

    /// Whether the G-buffer culls the back faces of a mesh where the view cannot see them (the
    /// default): where the mesh's surface closes around a volume, capped at its holes, and it
    /// lies wholly beyond the near plane, when no cap faces the eye, or (a mesh drawn once)
    /// when none of its caps shows in front of its fronts, which the G-buffer pass tests on the
    /// GPU ([`crate::scene::closure`], [`crate::passes::gbuffer`]). The picture is the same
    /// (`tests/hidden_backs.rs`); off is for checking that, and for measuring what it saves
    /// (`gongbi bench --no-culling`).
    pub fn set_cull_hidden_backs(&mut self, cull: bool) {
        self.cull_hidden_backs = cull;
    }

    /// Whether frames time the stroke stages on their own ([`PassTimings::strokes_ms`];
    /// default off, `gongbi bench` on): two timestamps inside each object-space line pass,
    /// which on a CPU driver wait for the work before them (about 1–2 ms a frame on the
    /// bunny with lavapipe). Off, `strokes_ms` is 0 and the strokes are in their passes' times.
    pub fn set_stroke_timings(&mut self, on: bool) {
        self.stroke_timings = on;
    }
}

/// The entries of the material table for `materials` as `style` paints them on an output
/// `height` pixels high: each material's style (the style with its overrides) and `m.k_a`.
pub(super) fn material_table_of(
    style: &Style,
    materials: &[Material],
    height: u32,
) -> Vec<MaterialStyle> {
    materials
        .iter()
        .take(MAX_MATERIALS)
        .map(|material| {
            let mut entry = material_style(&style.resolve(&material.name), height);
            entry.factors[0] = style.ambient_factor(material).clamp(0.0, 1.0);
            if style.pigment.enabled && !material.painted {
                // The style's pigment, washed as it says.
                let [r, g, b] = style.pigment.color.map(srgb_to_linear);
                entry.pigment = [r, g, b, 1.0];
                entry.wash[1] = style.pigment.wash;
            }
            entry
        })
        .collect()
}

/// How `materials` differ as `style` paints them (their entries of the material table,
/// compared at 1080 p): in their painting (steps, wash, `k_a`), and in their lines (ink, width,
/// profile). Where they differ, the passes read each pixel's or line's entry, a gather per
/// vec4 on a CPU driver, instead of the frame's one entry; lines alone cost only the ink's
/// reads, near the lines.
pub(super) fn materials_differ(style: &Style, materials: &[Material]) -> Differ {
    let table = material_table_of(style, materials, 1080);
    let paint = |e: &MaterialStyle| MaterialStyle {
        ink: [[0.0; 4]; 3],
        factors: [e.factors[0], 0.0, 0.0, 0.0],
        interior_ink: [[0.0; 4]; 3],
        interior_profiles: [0.0; 4],
        ..*e
    };
    let lines = |e: &MaterialStyle| {
        (e.ink, [e.factors[1], e.factors[2], e.factors[3]], e.interior_ink, e.interior_profiles)
    };
    let Some(first) = table.first() else { return Differ::default() };
    Differ {
        paint: table.iter().any(|e| paint(e) != paint(first)),
        lines: table.iter().any(|e| lines(e) != lines(first)),
    }
}

/// How the materials of a frame differ ([`materials_differ`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) struct Differ {
    /// In their steps, wash or ambient factor.
    pub paint: bool,
    /// In their lines' ink, width or profile.
    pub lines: bool,
}

/// The most levels of the step function of `style` and of any of `materials`' overrides.
pub(super) fn step_levels(style: &Style, materials: &[Material]) -> usize {
    let levels = materials.iter().map(|m| style.resolve(&m.name).steps.levels.len());
    levels.fold(style.steps.levels.len(), usize::max)
}

impl Renderer {
    /// The shading variant a frame of `style` lit by `scene_lights` (the scene's, unless the
    /// style has its own rig) with `materials` needs.
    pub(super) fn shading_variant(
        style: &Style,
        scene_lights: Option<&Lights>,
        materials: &[Material],
    ) -> shading::Variant {
        // The point and directional intensities, in slot order.
        let (points, directional): (Vec<f32>, Vec<f32>) = match (&style.lights, scene_lights) {
            (Some(rig), _) => (
                rig.point.iter().map(|l| l.intensity).collect(),
                rig.directional.iter().map(|l| l.intensity).collect(),
            ),
            (None, Some(lights)) => (
                lights.point.iter().map(|l| l.intensity).collect(),
                lights.directional.iter().map(|l| l.intensity).collect(),
            ),
            (None, None) => (Vec::new(), Vec::new()),
        };
        // The slots up to the last lit one (as the frame uniforms fill them).
        let used = |intensities: Vec<f32>, max: u32| {
            let lit = &intensities[..intensities.len().min(max as usize)];
            lit.iter().rposition(|&i| i > 0.0).map_or(0, |j| j + 1)
        };
        shading::Variant {
            step_input: style.step_input,
            points: used(points, shared::MAX_POINT_LIGHTS),
            directional: used(directional, shared::MAX_DIRECTIONAL_LIGHTS),
            levels: step_levels(style, materials),
            per_material: materials_differ(style, materials).paint,
        }
    }

    /// Builds the shading pipeline a frame of `style` lit by `scene_lights` with `materials`
    /// needs, if it is new.
    pub(super) fn prepare_shading(
        &mut self,
        style: &Style,
        scene_lights: Option<&Lights>,
        materials: &[Material],
    ) -> Result<()> {
        let variant = Self::shading_variant(style, scene_lights, materials);
        if let Some(shading) = &mut self.shading {
            shading.prepare(self.ctx.device(), variant)?;
        }
        // The composite computes the same shading.
        self.prepare_composite_for(self.view, style, self.extent, materials, scene_lights)
    }

    /// Changes the style for the next frame. Only a pipeline not built before is built (once):
    /// a composite for line widths that need a wider ink window than any used before or for
    /// other layers, a shading pass for another step input or more point lights.
    ///
    /// A new silk image is loaded here (an unreadable one is an error naming it, and the style
    /// in use is kept), and then the device is waited for while the composite is pointed at it.
    pub fn set_style(&mut self, style: Style) -> Result<()> {
        style.validate()?;
        // The stroke stage's pipelines, the first time a style chains strokes (kept after).
        if self.strokes.is_none() && crate::passes::strokes::needed(&style) {
            self.strokes = Some(crate::passes::strokes::StrokeStage::new(&self.ctx)?);
        }
        self.prepare_composite(self.view, &style, self.extent)?;
        let lights = self.scene.as_ref().map(|s| s.lights.clone());
        let materials = self.materials().to_vec();
        self.prepare_shading(&style, lights.as_ref(), &materials)?;
        // A change to the object-space method makes the scene's contour records first.
        let method_changed = style.lines.method != self.style.lines.method;
        let records = match (&self.scene, method_changed, style.lines.method) {
            (Some(scene), true, LineMethod::Object) => edge_records(&self.ctx, &scene.geometry)?,
            _ => None,
        };
        // A smoothing the shading fields do not hold makes them anew (a style without
        // smoothing does not read them).
        let smoothing = style.shading.smoothing;
        let shading = match &self.scene {
            Some(scene) if smoothing > 0.0 && smoothing != scene.gpu.smoothing => {
                match smoothed_fields(&self.ctx, scene, style.shading.smoothing) {
                    Ok(made) => Some(made),
                    Err(e) => {
                        if let Some(records) = records {
                            records.destroy(&self.ctx);
                        }
                        return Err(e);
                    }
                }
            }
            _ => None,
        };
        let current = self.silk.as_ref().and_then(|s| s.path.clone());
        if style.silk.image != current {
            let silk =
                SilkImage::load(&self.ctx, style.silk.image.as_deref()).and_then(|silk| match self
                    .wait_idle()
                {
                    Ok(()) => Ok(silk),
                    Err(e) => {
                        silk.destroy(&self.ctx);
                        Err(e)
                    }
                });
            let silk = match silk {
                Ok(silk) => silk,
                Err(e) => {
                    if let Some(records) = records {
                        records.destroy(&self.ctx);
                    }
                    if let Some((shading, _)) = shading {
                        shading.destroy(&self.ctx);
                    }
                    return Err(e);
                }
            };
            if let Some(old) = self.silk.replace(silk) {
                old.destroy(&self.ctx);
            }
            self.write_composite_set();
        }
        let mut fields = None;
        if let Some(scene) = &mut self.scene {
            warn_unknown_materials(&style, &scene.materials);
            if let Some((shading, smoothed)) = shading {
                let old = scene.gpu.use_shading(shading);
                self.retire(Retired::Buffers(old));
                fields = Some(smoothed);
            }
        }
        if method_changed {
            let old = self
                .scene
                .as_mut()
                .and_then(|scene| std::mem::replace(&mut scene.contours, records));
            if let Some(old) = old {
                self.retire(Retired::Contours(old));
            }
        }
        // The interior lines' data is the curvature on the shading field smoothed as the style
        // shades; kept while a style draws none, so that switching back makes nothing.
        let smoothing = style.shading.smoothing;
        let stale = self.scene.as_ref().is_some_and(|scene| match &scene.interior {
            Some(records) => records.smoothing != smoothing,
            None => !scene.geometry.is_empty(),
        });
        let rebuild = style.lines.any_interior() && stale;
        self.style = style;
        if rebuild {
            // The fields just smoothed for the shading, where the smoothing changed.
            self.refresh_interior(fields.as_deref())?;
        }
        Ok(())
    }

    /// Points the composite at the passes' current images and the silk image.
    pub(super) fn write_composite_set(&self) {
        let buffers = self.frame_buffers();
        if let (
            Some(g),
            Some(e),
            Some(d),
            Some(k),
            Some(i),
            Some(c),
            Some(silk),
            Some(ground),
            Some(classes),
        ) = (
            &self.gbuffer,
            &self.edges,
            &self.distance,
            &self.contours,
            &self.interior,
            &self.composite,
            &self.silk,
            &self.ground,
            &self.classes,
        ) {
            let inputs = CompositeInputs {
                gbuffer: &g.images,
                edges: e,
                distance: d,
                contours: k,
                interior: i,
                silk: (silk.image.view, silk.sampler),
                ground,
                classes,
                buffers,
            };
            c.write_set(self.ctx.device(), &inputs);
        }
    }

    /// The frame uniforms and the material table.
    pub(super) fn frame_buffers(&self) -> FrameBuffers {
        FrameBuffers {
            frame_uniforms: self.frame_uniforms.as_ref().map(|b| b.raw).unwrap_or_default(),
            materials: self.materials.as_ref().map(|b| b.raw).unwrap_or_default(),
            material_texels: self.materials.as_ref().map(|b| b.texels).unwrap_or_default(),
        }
    }

    /// Chooses what the next frames show. The first use of a debug view builds its pipeline.
    pub fn set_view(&mut self, view: View) -> Result<()> {
        self.prepare_composite(view, &self.style.clone(), self.extent)?;
        self.view = view;
        Ok(())
    }

    /// Builds the composite pipeline a frame with these settings needs, if it is new.
    pub(super) fn prepare_composite(
        &mut self,
        view: View,
        style: &Style,
        extent: vk::Extent2D,
    ) -> Result<()> {
        let materials = self.materials().to_vec();
        let lights = self.scene.as_ref().map(|s| s.lights.clone());
        self.prepare_composite_for(view, style, extent, &materials, lights.as_ref())
    }

    /// [`Renderer::prepare_composite`] for a scene of `materials` lit by `scene_lights`.
    pub(super) fn prepare_composite_for(
        &mut self,
        view: View,
        style: &Style,
        extent: vk::Extent2D,
        materials: &[Material],
        scene_lights: Option<&Lights>,
    ) -> Result<()> {
        let differ = materials_differ(style, materials);
        let shade = Self::shading_variant(style, scene_lights, materials);
        let variant = self.composite_variant(view, style, extent, differ, shade);
        match &mut self.composite {
            Some(composite) => composite.prepare(self.ctx.device(), variant),
            None => Ok(()),
        }
    }
}
