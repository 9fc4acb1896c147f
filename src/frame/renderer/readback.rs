//! What a frame left behind, read back: its GPU times (waiting or not) and its images (the G-buffer, the shading, the edges, the distance field's, the contours'), for tests and pixel checks.

use super::*;

/// Read-back `R32_UINT` texels.
pub(super) fn decode_u32(bytes: &[u8]) -> Vec<u32> {
    bytes.chunks_exact(4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect()
}

impl Renderer {
    /// GPU time per pass of the last recorded frame, waiting for its timestamps (so the frame
    /// must have been submitted: [`Renderer::render`] does it); `None` before the first frame
    /// or where the queue has no timestamps. For frames in flight, [`Renderer::timings_of`]
    /// does not wait.
    pub fn timings(&self) -> Result<Option<PassTimings>> {
        let Some(last) = self.next_frame.checked_sub(1) else {
            return Ok(None);
        };
        if !self.ctx.info().timestamps {
            return Ok(None);
        }
        let mut ticks = [0u64; TIMESTAMPS as usize];
        // SAFETY: our own pool; the slot holds the last recorded frame's queries (reset when
        // it was recorded); WAIT blocks until that frame wrote them.
        unsafe {
            self.ctx
                .device()
                .get_query_pool_results(
                    self.timestamps,
                    self.first_query(last),
                    &mut ticks,
                    vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
                )
                .vk("vkGetQueryPoolResults")?;
        }
        Ok(Some(self.pass_timings(ticks)))
    }

    /// GPU time per pass of frame `frame`, without waiting: `None` until the frame has run
    /// (its timestamps are all available), and `None` once its query slot has gone to a newer
    /// frame (more than [`Renderer::frames_in_flight`] frames later) or where the queue has
    /// no timestamps. Read a frame after its fence has signalled and before recording the
    /// frame that reuses its slot, or poll it: every answer is this frame's or `None`.
    pub fn timings_of(&self, frame: FrameId) -> Result<Option<PassTimings>> {
        let in_flight = self.frames_in_flight as u64;
        let reused = frame.0 + in_flight < self.next_frame;
        if !self.ctx.info().timestamps || frame.0 >= self.next_frame || reused {
            return Ok(None);
        }
        // (value, availability) per query.
        let mut results = [[0u64; 2]; TIMESTAMPS as usize];
        // SAFETY: our own pool and the frame's slot; no WAIT, so this never blocks.
        let read = unsafe {
            self.ctx.device().get_query_pool_results(
                self.timestamps,
                self.first_query(frame.0),
                &mut results,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WITH_AVAILABILITY,
            )
        };
        match read {
            Ok(()) if results.iter().all(|[_, available]| *available != 0) => {
                Ok(Some(self.pass_timings(results.map(|[ticks, _]| ticks))))
            }
            Ok(()) | Err(vk::Result::NOT_READY) => Ok(None),
            Err(result) => Err(result).vk("vkGetQueryPoolResults"),
        }
    }

    /// [`Renderer::timings_of`] the last recorded frame: `None` while it is in flight.
    pub fn try_timings(&self) -> Result<Option<PassTimings>> {
        match self.next_frame.checked_sub(1) {
            Some(last) => self.timings_of(FrameId(last)),
            None => Ok(None),
        }
    }

    /// The first query of frame `frame`'s slot in the ring.
    pub(super) fn first_query(&self, frame: u64) -> u32 {
        (frame % self.frames_in_flight as u64) as u32 * TIMESTAMPS
    }

    pub(super) fn pass_timings(&self, ticks: [u64; TIMESTAMPS as usize]) -> PassTimings {
        let period = self.ctx.info().timestamp_period_ns as f64 * 1e-6;
        let ms = |a: usize, b: usize| ticks[b].saturating_sub(ticks[a]) as f64 * period;
        PassTimings {
            gbuffer_ms: ms(0, 1),
            shading_ms: ms(1, 2),
            edges_ms: ms(2, 3),
            contours_ms: ms(3, 4),
            interior_ms: ms(4, 5),
            specks_ms: ms(5, 6),
            strokes_ms: ms(9, 10) + ms(11, 12),
            distance_ms: ms(6, 7),
            composite_ms: ms(7, 8),
            frame_ms: ms(0, 8),
        }
    }

    /// Reads back the brush strokes of the last completed frame, as its stroke stages chained
    /// and its draw stages widened them (SPEC §5, "Brush strokes"): the outlines' with the
    /// object-space method, the interior lines'. Each is in order along it, on its smoothed
    /// path, its width at each joint the style's for its type and material in its profile, its
    /// specks dropped. Read with the style the frame was drawn with. What the vector ink writes
    /// ([`crate::vector::VectorLines::of_frame`]).
    pub fn read_strokes(&self) -> Result<crate::passes::strokes::FrameStrokes> {
        use crate::passes::strokes::{strokes_of, FrameStrokes};
        let mut strokes = FrameStrokes::default();
        let (Some(scene), Some(_)) = (&self.scene, &self.strokes) else {
            return Ok(strokes);
        };
        let table = self.material_table();
        let entry = |like: u32| table.get((like >> shared::STROKE_MATERIAL_SHIFT) as usize);
        let taper = self.style.lines.stroke_taper * self.extent.height as f32 / 1080.0;
        let widest = (shared::MAX_INK_RADIUS * 2 + 1) as f32;
        if let (LineMethod::Object, Some(records)) = (self.style.lines.method, &scene.contours) {
            let outer = self.style.lines.outer_weight;
            // As glsl/contour.vert widens a line: its material's width for its type's ink,
            // the outer contour's weight, in its profile.
            let style_of = |like: u32| {
                let kind = like & 0xFF;
                let ink = match kind {
                    0 => 0,
                    3 => 2,
                    _ => 1,
                };
                let Some(m) = entry(like) else { return (0.0, shared::PROFILE_EVEN) };
                let weight = if like & shared::STROKE_OUTER != 0 { outer } else { 1.0 };
                ((m.ink[ink][3] * weight).min(widest), m.factors[1 + ink] as u32)
            };
            strokes.contours = strokes_of(&records.strokes().read(&self.ctx)?, style_of, taper);
        }
        if let (true, Some(records)) = (self.style.lines.any_interior(), &scene.interior) {
            // As glsl/interior.vert: its material's width and profile for its type.
            let style_of = |like: u32| {
                let kind = ((like & 0xFF) as usize).min(2);
                match entry(like) {
                    Some(m) => (m.interior_ink[kind][3], m.interior_profiles[kind] as u32),
                    None => (0.0, shared::PROFILE_EVEN),
                }
            };
            let read = records.strokes().read(&self.ctx)?;
            strokes.interior = strokes_of(&read, style_of, taper);
        }
        Ok(strokes)
    }

    /// Reads back the G-buffer of the last completed frame.
    pub fn read_gbuffer(&self) -> Result<GBufferReadback> {
        let Some(gbuffer) = &self.gbuffer else {
            return Err(Error::invalid("renderer", "not fully created"));
        };
        let images = &gbuffer.images;
        let read = |image: &Image, bytes: u32| {
            self.ctx.read_image(
                image,
                bytes,
                Access::COMPUTE_READ.and(Access::FRAGMENT_READ),
                vk::ImageLayout::GENERAL,
            )
        };
        let words = |bytes: Vec<u8>| -> Vec<u32> {
            bytes.chunks_exact(4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect()
        };
        let depth: Vec<f32> =
            words(read(&images.view_depth, 4)?).into_iter().map(f32::from_bits).collect();
        let lines = words(read(&images.lines, 4)?);
        let shading = words(read(&images.shading, 4)?);
        let paint = read(&images.paint, 4)?;
        let table = self.material_table();
        let factors: Vec<f32> = table.iter().map(|m| m.factors[0]).collect();
        let n = depth.len();
        let (mut normal, mut facet, mut facing) =
            (vec![[0.0; 4]; n], vec![[0.0; 4]; n], vec![0.0; n]);
        let (mut surface, mut albedo) = (vec![[0.0; 2]; n], vec![[0.0; 4]; n]);
        for i in 0..n {
            let geometry = depth[i] > 0.0;
            let (n_shading, k_v) = gbuffer::decode_shading(shading[i]);
            let (n_facet, material, away) = gbuffer::decode_lines(lines[i]);
            let p = &paint[i * 4..i * 4 + 4];
            let unorm = |b: u8| f32::from(b) / 255.0;
            let root = [unorm(p[0]), unorm(p[1]), unorm(p[2])];
            let t = unorm(p[3]);
            let m_k_a = factors.get(material as usize).copied().unwrap_or(1.0);
            normal[i] = [n_shading[0], n_shading[1], n_shading[2], k_v];
            facet[i] =
                [n_facet[0], n_facet[1], n_facet[2], if geometry { material as f32 } else { -1.0 }];
            facing[i] = if geometry {
                if away {
                    -1.0
                } else {
                    1.0
                }
            } else {
                0.0
            };
            surface[i] = [depth[i], if geometry { (m_k_a * t).clamp(0.0, 1.0) } else { 0.0 }];
            albedo[i] = match table.get(material as usize).map(|m| m.pigment) {
                // The style's pigment on what the model leaves unpainted, as the shading pass.
                Some([r, g, b, a]) if geometry && a > 0.0 => [r, g, b, t],
                _ => [root[0] * root[0], root[1] * root[1], root[2] * root[2], t],
            };
        }
        Ok(GBufferReadback {
            width: self.extent.width,
            height: self.extent.height,
            normal,
            facet,
            facing,
            surface,
            albedo,
            material_ambient_factors: factors,
        })
    }

    /// Reads back the stepped shading of the last completed frame: rgb `L_o` linear, a the
    /// step level index (−1 background). A frame's composite computes it where it paints; this
    /// has the shading pass write the same from the frame's G-buffer (the same shader code,
    /// `glsl/stepped_shading.glsl`), and waits for it.
    pub fn read_shaded(&self) -> Result<Vec<[f32; 4]>> {
        let (Some(shading), Some(gbuffer)) = (&self.shading, &self.gbuffer) else {
            return Err(Error::invalid("renderer", "not fully created"));
        };
        if let Some((variant, area)) = self.shaded_from.get() {
            let depth = gbuffer.images.depth.view;
            let device = self.ctx.device();
            self.ctx.submit_once(|cmd| shading.record(device, cmd, variant, depth, area))?;
        }
        let bytes = self.ctx.read_image(
            &shading.shaded,
            4,
            Access::FRAGMENT_READ,
            vk::ImageLayout::GENERAL,
        )?;
        Ok(decode_u32(&bytes).into_iter().map(crate::passes::shading::unpack_shaded).collect())
    }

    /// Reads back one of the distance field's `R32_UINT` images (`which`) as it is.
    pub(super) fn read_distance_image(
        &self,
        which: fn(&DistancePass) -> &Image,
    ) -> Result<Vec<u32>> {
        let Some(pass) = &self.distance else {
            return Err(Error::invalid("renderer", "not fully created"));
        };
        let access = Access::FRAGMENT_READ.and(Access::TRANSFER_READ);
        let bytes = self.ctx.read_image(which(pass), 4, access, vk::ImageLayout::GENERAL)?;
        Ok(decode_u32(&bytes))
    }

    /// Reads back the distance field of the last completed frame: per pixel the line pixel
    /// the wash measures its distance to, `(x, y)` — the seed of the pixel's 4 × 4 block (the
    /// line pixel nearest the block's centre, see [`crate::passes::distance`]) — or `None`
    /// beyond the field's reach (or when the style needs no field and the pass did not run).
    pub fn read_nearest_lines(&self) -> Result<Vec<Option<(u32, u32)>>> {
        let seeds = self.read_distance_image(DistancePass::seeds)?;
        let quarter = distance::seeds_extent(self.extent);
        let block = shared::SEED_BLOCK;
        let vk::Extent2D { width, height } = self.extent;
        Ok((0..width * height)
            .map(|i| {
                let (x, y) = (i % width / block, i / width / block);
                let seed = seeds[(y * quarter.width + x) as usize];
                (seed != distance::NO_SEED).then_some((seed & 0xFFFF, seed >> 16))
            })
            .collect())
    }

    /// Reads back the line mask of the last completed frame: per pixel whether it carries a
    /// line the wash and the water line follow (an outline, a material boundary or a valley;
    /// false everywhere when the style needs no field and the pass did not run).
    pub fn read_line_mask(&self) -> Result<Vec<bool>> {
        let words = self.read_distance_image(DistancePass::mask)?;
        let mask = distance::mask_extent(self.extent);
        let (bw, bh) = (shared::LINE_MASK_WIDTH, shared::LINE_MASK_HEIGHT);
        let vk::Extent2D { width, height } = self.extent;
        Ok((0..width * height)
            .map(|i| {
                let (x, y) = (i % width, i / width);
                let word = words[(y / bh * mask.width + x / bw) as usize];
                word >> ((y % bh) * bw + x % bw) & 1 != 0
            })
            .collect())
    }

    /// Which of the optional passes a frame in the current style runs.
    pub fn passes_run(&self) -> PassesRun {
        let screen = self.style.lines.method == LineMethod::Screen;
        PassesRun {
            edges: screen,
            contours: !screen,
            interior: self.style.lines.any_interior(),
            distance: !distance::steps(self.style.distance_reach(self.extent.height)).is_empty(),
        }
    }

    /// Reads back the edge-detection pass's flags of the last completed frame (the `EDGE_*`
    /// bits of `glsl/shared.h`, one `u32` per pixel). Zero everywhere with object-space lines
    /// (the pass does not run then).
    pub fn read_edges(&self) -> Result<Vec<u32>> {
        let Some(edges) = &self.edges else {
            return Err(Error::invalid("renderer", "not fully created"));
        };
        if !self.passes_run().edges {
            let e = self.extent;
            return Ok(vec![0; e.width as usize * e.height as usize]);
        }
        let bytes = self.ctx.read_image(
            edges.edges(),
            4,
            Access::FRAGMENT_READ,
            vk::ImageLayout::GENERAL,
        )?;
        Ok(decode_u32(&bytes))
    }

    /// Reads back the contour pass's coverage of the last completed frame, one `[u8; 4]` per
    /// pixel: silhouette, convex crease, concave crease coverage (255 = full), 0. Zero
    /// everywhere with the screen-space line method (the pass does not draw then).
    pub fn read_contours(&self) -> Result<Vec<[u8; 4]>> {
        let Some(pass) = &self.contours else {
            return Err(Error::invalid("renderer", "not fully created"));
        };
        if !self.passes_run().contours {
            let e = self.extent;
            return Ok(vec![[0; 4]; e.width as usize * e.height as usize]);
        }
        let bytes = self.ctx.read_image(
            &pass.contours,
            4,
            Access::FRAGMENT_READ,
            vk::ImageLayout::GENERAL,
        )?;
        Ok(bytes.chunks_exact(4).map(|t| [t[0], t[1], t[2], t[3]]).collect())
    }

    /// Reads back the interior-line pass's coverage of the last completed frame, one
    /// `[u8; 4]` per pixel: suggestive contour, ridge, valley coverage (255 = full, the fade
    /// with strength applied), 0. Zero everywhere when the style draws no interior line.
    pub fn read_interior(&self) -> Result<Vec<[u8; 4]>> {
        let Some(pass) = &self.interior else {
            return Err(Error::invalid("renderer", "not fully created"));
        };
        if !self.passes_run().interior {
            let e = self.extent;
            return Ok(vec![[0; 4]; e.width as usize * e.height as usize]);
        }
        let bytes = self.ctx.read_image(
            &pass.coverage,
            4,
            Access::FRAGMENT_READ,
            vk::ImageLayout::GENERAL,
        )?;
        Ok(bytes.chunks_exact(4).map(|t| [t[0], t[1], t[2], t[3]]).collect())
    }
}
