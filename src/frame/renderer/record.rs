//! A frame's recording, top to bottom: the uniforms' update, the G-buffer (with the host's depth drawn in first and written back after), edges, contours, the interior lines, the distance field, the composite's classes and the composite (which computes the stepped shading), each between its timestamps.

use super::*;

impl Renderer {
    /// Checks the host's depth of a frame seen by `camera` and makes what drawing it needs
    /// (once: the host depth's pipelines and sets, a write-back pipeline per format, the
    /// composite that reads it); returns its depth map.
    pub(super) fn prepare_host_depth(
        &mut self,
        host: &HostDepth,
        camera: &Camera,
    ) -> Result<HostDepthMap> {
        let aspect = self.extent.width as f32 / self.extent.height as f32;
        let map = HostDepthMap::new(host.view_proj, camera, aspect)?;
        if self.host_depth.is_none() {
            let depth_format = self
                .gbuffer
                .as_ref()
                .map(|g| g.images.depth.desc.format)
                .ok_or_else(|| Error::invalid("renderer", "not fully created"))?;
            self.host_depth =
                Some(HostDepthPass::new(&self.ctx, self.frames_in_flight, depth_format)?);
        }
        if let Some(pass) = self.host_depth.as_mut() {
            pass.prepare(&self.ctx, host)?;
        }
        let differ = materials_differ(&self.style, self.materials());
        let lights = self.scene.as_ref().map(|s| &s.lights);
        let shade = Self::shading_variant(&self.style, lights, self.materials());
        let variant = self
            .composite_variant(self.view, &self.style, self.extent, differ, shade)
            .host_depth(true);
        if let Some(composite) = self.composite.as_mut() {
            composite.prepare(self.ctx.device(), variant)?;
        }
        Ok(map)
    }

    /// Records a whole frame into `cmd`, drawing into `target`, and returns its number;
    /// submits nothing and waits for nothing.
    ///
    /// The frame's uniforms travel inside the command buffer (`vkCmdUpdateBuffer`), so several
    /// recorded frames may be pending on the queue at once (see the [module docs](crate::renderer)).
    /// Timestamps go to the frame's slot of the query ring, for [`Renderer::timings_of`]; the
    /// slot is reset from the host here (`vkResetQueryPool`), so a read of this frame never
    /// sees an older frame's times. The commands leave `target` in `target.layout_after`, its
    /// writes made available to any later command (`ALL_COMMANDS`, memory read and write), so
    /// the host may record its own work on the image right after; the host's depth the same
    /// way, in its `layout_after`.
    ///
    /// The first frame with a host depth builds the pipelines it needs (once, and once per new
    /// depth format with write-back). Errors besides the target's: a host depth of an unknown
    /// format, with `layout_before` `UNDEFINED`, that the device cannot sample (or write back
    /// into), or whose `view_proj` is not the camera's view ([`Error::Invalid`] or
    /// [`Error::Unsupported`], one line).
    ///
    /// # Safety
    /// - `cmd` is a primary command buffer of this renderer's device, in the recording state,
    ///   outside a render pass, for a queue of [`Context::queue_family`];
    /// - `target.image`/`target.view` are a live 2D colour image and view of this device with
    ///   `COLOR_ATTACHMENT` usage, in `target.layout_before` when the commands execute;
    /// - `target.depth`, if any, is a live depth image and depth-aspect view of this device of
    ///   the renderer's size, as [`crate::passes::host_depth`] describes, in its
    ///   `layout_before` when the commands execute;
    /// - the frame recorded [`Renderer::frames_in_flight`] frames before this one (if any)
    ///   has finished executing on the device;
    /// - the command buffer is submitted (or reset) before [`Renderer::resize`] is called or
    ///   the renderer is dropped, and the renderer outlives its execution.
    pub unsafe fn record(
        &mut self,
        cmd: vk::CommandBuffer,
        target: &Target,
        camera: &Camera,
    ) -> Result<FrameId> {
        // SAFETY: the caller's contract.
        unsafe { self.record_into(cmd, target, camera, None) }
    }

    /// [`Renderer::record`], with the ground copied from `ground` into `target` (which then
    /// has `TRANSFER_DST` usage) instead of drawn, where the style paints one (the offscreen
    /// target of [`Renderer::render`]).
    ///
    /// # Safety
    /// As [`Renderer::record`].
    pub(super) unsafe fn record_into(
        &mut self,
        cmd: vk::CommandBuffer,
        target: &Target,
        camera: &Camera,
        painted_ground: Option<GroundCopy>,
    ) -> Result<FrameId> {
        let start = std::time::Instant::now();
        // SAFETY: the caller's contract.
        let recorded = unsafe { self.record_commands(cmd, target, camera, painted_ground) };
        self.last_record_ms = start.elapsed().as_secs_f64() * 1e3;
        recorded
    }

    /// What [`Renderer::record_into`] records.
    ///
    /// # Safety
    /// As [`Renderer::record`].
    unsafe fn record_commands(
        &mut self,
        cmd: vk::CommandBuffer,
        target: &Target,
        camera: &Camera,
        painted_ground: Option<GroundCopy>,
    ) -> Result<FrameId> {
        camera.validate()?;
        let host = self.style.background == crate::style::Background::Host;
        if host && target.layout_before == vk::ImageLayout::UNDEFINED {
            return Err(Error::invalid(
                "target",
                "the host ground keeps the target's pixels: its layout_before cannot be UNDEFINED",
            ));
        }
        if target.extent != self.extent {
            return Err(Error::invalid(
                "target",
                format!(
                    "extent {}x{} differs from the renderer's {}x{} (call resize first)",
                    target.extent.width,
                    target.extent.height,
                    self.extent.width,
                    self.extent.height
                ),
            ));
        }
        let target_format = self.composite.as_ref().map(|c| c.target_format);
        if target_format != Some(target.format) {
            return Err(Error::invalid(
                "target",
                format!("format {:?} differs from the renderer's {target_format:?}", target.format),
            ));
        }
        let host_map = match &target.depth {
            Some(host) => Some(self.prepare_host_depth(host, camera)?),
            None => None,
        };
        let frame_id = FrameId(self.next_frame);
        // Frames up to this one − N are done (the caller's contract): what they alone read
        // can go, and this frame's query slot is free.
        self.free_retired(Some(frame_id.0));
        let (
            Some(uniforms),
            Some(materials),
            Some(gbuffer),
            Some(edges),
            Some(distance),
            Some(contours),
            Some(interior_pass),
            Some(specks),
            Some(ground),
            Some(composite),
            Some(classes),
        ) = (
            &self.frame_uniforms,
            &self.materials,
            &self.gbuffer,
            &self.edges,
            &self.distance,
            &self.contours,
            &self.interior,
            &self.specks,
            &self.ground,
            &self.composite,
            &self.classes,
        )
        else {
            return Err(Error::invalid("renderer", "not fully created"));
        };
        let device = self.ctx.device();
        let mut frame = self.frame_uniforms(camera);
        let material_table = self.material_table();
        frame.material = material_table[0];
        let first_query = self.first_query(frame_id.0);
        let timestamps = self.ctx.info().timestamps;
        let timestamp = |index: u32| {
            if timestamps {
                // SAFETY: the slot's TIMESTAMPS queries were reset from the host below, and
                // no earlier submitted frame still uses them (the caller's contract).
                unsafe {
                    device.cmd_write_timestamp2(
                        cmd,
                        vk::PipelineStageFlags2::ALL_COMMANDS,
                        self.timestamps,
                        first_query + index,
                    )
                }
            }
        };
        // SAFETY: the caller's contract covers `cmd` and says the frame that last used this
        // query slot (frame − N) has finished; the buffer and pool are ours.
        unsafe {
            device.reset_query_pool(self.timestamps, first_query, TIMESTAMPS);
            // The previous frame's uniform and table reads finish before the updates overwrite
            // them.
            let reads = Access::UNIFORM_READ.and(Access::COMPUTE_READ).and(Access::FRAGMENT_READ);
            sync::memory_barrier(device, cmd, reads, Access::TRANSFER_WRITE);
            device.cmd_update_buffer(cmd, uniforms.raw, 0, bytes_of(&frame));
            // vkCmdUpdateBuffer takes at most 65536 bytes (a multiple of 4) at a time.
            let table = slice_bytes(&material_table);
            for (k, chunk) in table.chunks(65536).enumerate() {
                device.cmd_update_buffer(cmd, materials.raw, (k * 65536) as u64, chunk);
            }
            sync::memory_barrier(device, cmd, Access::TRANSFER_WRITE, reads);
        }
        // Only when the size or the silk changed: not part of a frame's timings.
        ground.record(device, cmd, &frame);
        timestamp(0);
        // The host's depth is drawn in first, and written back after, inside the G-buffer's
        // time.
        let host = match (&target.depth, &self.host_depth, host_map) {
            (Some(host), Some(pass), Some(map)) => {
                let slot = (frame_id.0 % u64::from(self.frames_in_flight)) as usize;
                let view_depth = gbuffer.images.view_depth.view;
                let clip_from_world =
                    Mat4::from_cols_array_2d(&frame.proj) * Mat4::from_cols_array_2d(&frame.view);
                let area = match self.scene.as_ref() {
                    Some(s) => crate::passes::host_depth::area(
                        clip_from_world,
                        crate::scene::camera::corners(&s.bounds),
                        self.extent,
                    ),
                    None => vk::Rect2D::default(),
                };
                Some((host, pass, pass.begin(device, cmd, host, slot, view_depth, (map, area))))
            }
            _ => None,
        };
        let import = host.as_ref().map(|(_, _, import)| move || import.record(device, cmd));
        let first = import.as_ref().map(|f| f as &dyn Fn());
        let gpu_scene = self.scene.as_ref().map(|s| &s.gpu);
        let back_faces = match (gpu_scene, self.cull_hidden_backs) {
            (Some(scene), true) => scene.back_faces(camera),
            _ => Vec::new(),
        };
        gbuffer.record(device, cmd, gpu_scene, &back_faces, first);
        if let Some((host, pass, import)) = &host {
            pass.finish(device, cmd, host, import, self.extent);
        }
        timestamp(1);
        // The slots up to the last lit one are summed: a light of zero intensity (and a slot
        // past the frame's) adds nothing.
        // As the pipelines were prepared (the table at 1080 p: capped widths may meet at
        // other heights).
        let differ = materials_differ(&self.style, self.materials());
        let shade = shading::Variant {
            step_input: self.style.step_input,
            points: point_slots(&frame),
            directional: directional_slots(&frame),
            levels: step_levels(&self.style, self.materials()),
            per_material: differ.paint,
        };
        // The model's pixels lie within its bounds' projection: a CPU driver bins and
        // stencil-tests no tile outside it.
        let model_area = self.scene.as_ref().map(|s| {
            let clip_from_world =
                Mat4::from_cols_array_2d(&frame.proj) * Mat4::from_cols_array_2d(&frame.view);
            let corners = crate::scene::camera::corners(&s.bounds);
            crate::passes::host_depth::area(clip_from_world, corners, self.extent)
        });
        // The composite computes the shading where it paints (no pass writes it for it to
        // read); read_shaded has the shading pass write it for this frame.
        self.shaded_from.set(Some((shade, model_area)));
        timestamp(2);
        let run = self.passes_run();
        let stencil = gbuffer.images.depth.view;
        edges.record(device, cmd, (run.edges, camera.is_orthographic()), model_area, stencil);
        timestamp(3);
        let records = self.scene.as_ref().and_then(|s| s.contours.as_ref());
        let lines_style = &self.style.lines;
        let stage = self.strokes.as_ref();
        // The stroke stages' own timestamps (TIMESTAMPS 9 and 10 the contours', 11 and 12 the
        // interior lines'), written by the stage where a pass runs it with stroke timings on,
        // else here after the pass (a zero time).
        let stamped = [std::cell::Cell::new(false), std::cell::Cell::new(false)];
        let clock = |pass: usize| {
            let stamped = &stamped[pass];
            move |end: bool| {
                stamped.set(true);
                timestamp(9 + 2 * pass as u32 + u32::from(end));
            }
        };
        let (contour_clock, interior_clock) = (clock(0), clock(1));
        let unstamped = |pass: usize| {
            if !stamped[pass].get() {
                timestamp(9 + 2 * pass as u32);
                timestamp(10 + 2 * pass as u32);
            }
        };
        use crate::passes::strokes::Strokes;
        let rules = crate::passes::strokes::StrokeRules {
            min_length_px: lines_style.min_length * self.extent.height as f32 / 1080.0,
            turn_cos: lines_style.stroke_turn_deg.to_radians().cos(),
            alone_only: true,
            smoothing_px: lines_style.stroke_smoothing * self.extent.height as f32 / 1080.0,
        };
        let (lines, seeds) = match run.contours {
            true => {
                let clock = self.stroke_timings.then_some(&contour_clock as &dyn Fn(bool));
                let strokes = Strokes { stage, rules, clock };
                (contours::Lines::Draw(records, strokes, differ.lines), Seeds::Centres)
            }
            false => (contours::Lines::Off, Seeds::Flags),
        };
        contours.record(device, cmd, lines);
        unstamped(0);
        timestamp(4);
        let interior_records = self.scene.as_ref().and_then(|s| s.interior.as_ref());
        let suggestive = self.style.lines.suggestive.enabled;
        let smoothing_px = lines_style.interior_smoothing * self.extent.height as f32 / 1080.0;
        let rules =
            crate::passes::strokes::StrokeRules { alone_only: false, smoothing_px, ..rules };
        let draw = |over| interior::Lines::Draw {
            records: interior_records,
            over,
            suggestive,
            strokes: Strokes {
                stage,
                rules,
                clock: self.stroke_timings.then_some(&interior_clock as &dyn Fn(bool)),
            },
        };
        let (interior_lines, seeds) = match (run.interior, seeds) {
            (false, seeds) => (interior::Lines::Off, seeds),
            (true, Seeds::Flags) => (draw(false), Seeds::Both),
            (true, seeds) => (draw(true), seeds),
        };
        interior_pass.record(device, cmd, interior_lines, &contours.centres, model_area);
        unstamped(1);
        timestamp(5);
        if let Some(area) = model_area {
            let lines = specks::Lines {
                edges: edges.edges(),
                tiles: edges.tiles(),
                contours: &contours.contours,
                interior: &interior_pass.coverage,
                centres: &contours.centres,
            };
            let lines_style = &self.style.lines;
            let [silhouette, crease, material] = lines_style.scaled_widths(self.extent.height);
            let scale = self.extent.height as f32 / 1080.0;
            let interior = lines_style.interior().map(|l| l.width * scale);
            let sources = specks::Sources {
                object_lines: run.contours,
                interior: run.interior,
                widths: [
                    silhouette,
                    crease,
                    crease,
                    material,
                    interior[0],
                    interior[1],
                    interior[2],
                ],
            };
            let length = self.style.lines.min_length_px(self.extent.height);
            specks.record(device, cmd, lines, sources, area, length);
        }
        timestamp(6);
        let reach = self.style.distance_reach(self.extent.height);
        let steps = distance::steps(reach);
        let widths = self.style.washes_by_form().then_some(reach);
        distance.record(device, cmd, edges, seeds, (&steps, widths), (model_area, reach));
        timestamp(7);
        let range = crate::vk::memory::full_range(vk::ImageAspectFlags::COLOR);
        sync::image_barrier(
            device,
            cmd,
            target.image,
            range,
            Access::ANY,
            Access::COLOR_ATTACHMENT,
            target.layout_before,
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
        );
        let variant = self
            .composite_variant(self.view, &self.style, self.extent, differ, shade)
            .host_depth(target.depth.is_some());
        // The composite's classes are part of its time.
        if variant.classified() {
            use crate::passes::classes::MaskSource;
            let source = match (variant.object_lines(), run.interior) {
                (true, _) => MaskSource::Object,
                (false, true) => MaskSource::FlagsAndInterior,
                (false, false) => MaskSource::Flags,
            };
            classes.record(device, cmd, edges, variant.reach(), source);
        }
        let depth = &gbuffer.images.depth;
        let runs = classes.runs();
        let target_view = (target.view, target.extent);
        let painted = painted_ground.map(|g| (g, target.image));
        composite.record(
            device,
            cmd,
            target_view,
            variant,
            (depth, runs, model_area),
            &frame,
            painted,
        );
        sync::image_barrier(
            device,
            cmd,
            target.image,
            range,
            Access::COLOR_ATTACHMENT_WRITE,
            Access::ANY,
            vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            target.layout_after,
        );
        timestamp(8);
        self.next_frame += 1;
        Ok(frame_id)
    }
}
