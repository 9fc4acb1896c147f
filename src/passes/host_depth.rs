//! The host's depth buffer ([`HostDepth`], on a [`crate::frame::renderer::Target`]): what gongbi's
//! objects are depth-tested against, so that the host's geometry hides them, colour and ink
//! alike; and, when the host asks, what gongbi writes its own depth back into.
//!
//! It adds no pass. The G-buffer pass's first draw (`glsl/host_depth_in.frag`, one full-screen
//! triangle, in place of the clear) reads the host's depth and writes, per pixel, the host's
//! surface into the G-buffer's depth buffer in gongbi's own convention (the meshes after it
//! are tested against it as against their own) and its linear depth, negated, into the view
//! depth: a negative view depth is the host's surface, with no model in front of it. The edge
//! pass draws no silhouette where the host's surface cuts in front of the model (unless
//! `lines.host_cuts`); the composite hides the screen-space ink, and the contour pass the
//! object-space ink, on the pixels where the host's surface lies in front of the line. The
//! write-back ([`HostDepth::write`]) is one more full-screen draw, into the host's depth, after
//! the G-buffer pass, timed with it. Both draw only the scene's screen rectangle and a margin
//! ([`area`]): no pass reads the host's depth farther from the model, and on a CPU driver a
//! full-screen draw that writes its own depth costs as much as the G-buffer's rasterisation.
//!
//! What the host's image must be:
//! - a 2D depth image of the renderer's size, of any depth format the device can sample
//!   (`D32_SFLOAT`, `D24_UNORM_S8_UINT`, `D32_SFLOAT_S8_UINT`, `D16_UNORM`,
//!   `X8_D24_UNORM_PACK32`), with `SAMPLED` usage, and `DEPTH_STENCIL_ATTACHMENT` for the
//!   write-back; its stencil, if any, is kept;
//! - [`HostDepth::view`]: a 2D view of its depth aspect alone, first mip and layer;
//! - upright like gongbi's output: drawn with a clip space whose y points down (Vulkan's), or
//!   with a y-up projection and a flipped viewport;
//! - made by [`HostDepth::view_proj`], the host's projection × view, for the same view as the
//!   frame's camera (the same eye, direction and lens: `Camera::from_matrices` of the host's
//!   matrices gives it), in either depth convention: standard (0 near, 1 far: cleared to 1) or
//!   reversed (1 near, 0 far: cleared to 0), with a finite or infinite far plane. A pixel at
//!   the far end (1, or 0 reversed) has nothing of the host's.

use ash::vk;
use glam::{DMat4, DVec4, Mat4};

use crate::error::{Error, Result, VkContext};
use crate::gpu::types::bytes_of;
use crate::passes::gbuffer::COLOR_FORMATS;
use crate::scene::camera::Camera;
use crate::vk::context::Context;
use crate::vk::descriptors::{self, Resource};
use crate::vk::pipeline;
use crate::vk::shaders::spirv;
use crate::vk::sync::{self, Access};
pub use crate::vk::target::HostDepth;

/// The push constants of `glsl/host_depth.glsl`: the depth and w rows of the host's and of
/// gongbi's projections over gongbi's view space.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HostDepthMap {
    /// A, B, C, D of the host's clip-from-view: depth = (A z + B) / (C z + D).
    pub host: [f32; 4],
    /// x: the host's depth where nothing is drawn (1, or 0 reversed); y: 1, or −1 reversed.
    pub host_far: [f32; 4],
    /// A, B, C, D of gongbi's own projection.
    pub ours: [f32; 4],
}

impl HostDepthMap {
    /// The map of a host depth drawn with `view_proj`, for a frame seen by `camera` at
    /// `aspect`.
    ///
    /// Errors ([`Error::Invalid`], one line): a non-finite matrix; one whose view is not the
    /// camera's (its x and y rows, up to y's sign, or its w row differ from the camera's
    /// projection, or its depth depends on x or y); one with no depth range ahead of the
    /// camera.
    pub fn new(view_proj: Mat4, camera: &Camera, aspect: f32) -> Result<HostDepthMap> {
        let invalid = |reason: &str| Error::invalid("host depth view_proj", reason.to_string());
        if !view_proj.is_finite() {
            return Err(invalid("a NaN or infinite value"));
        }
        let m: DMat4 = view_proj.as_dmat4() * camera.view().as_dmat4().inverse();
        let ours: DMat4 = camera.proj(aspect).as_dmat4();
        let scale = ours.row(0).x.abs().max(ours.row(1).y.abs());
        let near = |a: DVec4, b: DVec4| (a - b).abs().max_element() <= 1e-3 * scale;
        let row1 = m.row(1);
        let upright = near(row1, ours.row(1)) || near(-row1, ours.row(1));
        if !(near(m.row(0), ours.row(0)) && upright) {
            return Err(invalid(
                "its x and y are not the camera's (another eye, direction or lens?)",
            ));
        }
        let w = m.row(3);
        if !near(w, ours.row(3)) {
            return Err(invalid(
                "its projection is not the camera's kind (perspective or parallel)",
            ));
        }
        let depth = m.row(2);
        if depth.x.abs().max(depth.y.abs()) > 1e-4 * depth.z.abs().max(depth.w.abs()) {
            return Err(invalid("its depth depends on x or y (oblique)"));
        }
        let (a, b, c, d) = (depth.z, depth.w, w.z, w.w);
        let at = |z: f64| (a * z + b) / (c * z + d);
        let z1 = -f64::from(camera.near);
        let (d1, d2) = (at(z1), at(2.0 * z1));
        if !(d1.is_finite() && d2.is_finite() && d1 != d2) {
            return Err(invalid("it has no depth range ahead of the camera"));
        }
        let reversed = d2 < d1;
        let row = |r: DVec4| [r.z as f32, r.w as f32];
        let [oa, ob] = row(ours.row(2));
        let [oc, od] = row(ours.row(3));
        Ok(HostDepthMap {
            host: [a as f32, b as f32, c as f32, d as f32],
            host_far: if reversed { [0.0, -1.0, 0.0, 0.0] } else { [1.0, 1.0, 0.0, 0.0] },
            ours: [oa, ob, oc, od],
        })
    }

    /// The host's depth at view depth `t` (> 0, ahead of the eye): what the write-back writes.
    pub fn host_depth_at(&self, t: f32) -> f32 {
        let [a, b, c, d] = self.host;
        let z = -t;
        ((a * z + b) / (c * z + d)).clamp(0.0, 1.0)
    }

    /// The view depth (> 0) of a host depth texel `d`, or `None` where the host drew nothing
    /// there: `glsl/host_depth_in.frag`'s reading.
    pub fn view_depth_of(&self, d: f32) -> Option<f32> {
        let [a, b, c, dd] = self.host;
        let z = (b - d * dd) / (d * c - a);
        let empty = (d - self.host_far[0]) * self.host_far[1] >= 0.0
            || z >= 0.0
            || z.is_nan()
            || z.is_infinite();
        (!empty).then_some(-z)
    }
}

/// The range of every aspect of a depth image of `format`.
fn range_of(format: vk::Format) -> vk::ImageSubresourceRange {
    let aspect = if pipeline::has_stencil(format) {
        vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL
    } else {
        vk::ImageAspectFlags::DEPTH
    };
    crate::vk::memory::full_range(aspect)
}

/// The depth formats a host may hand over.
const HOST_FORMATS: [vk::Format; 5] = [
    vk::Format::D32_SFLOAT,
    vk::Format::D24_UNORM_S8_UINT,
    vk::Format::D32_SFLOAT_S8_UINT,
    vk::Format::D16_UNORM,
    vk::Format::X8_D24_UNORM_PACK32,
];

const BINDINGS: [descriptors::Binding; 2] = [
    (0, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, vk::ShaderStageFlags::FRAGMENT),
    (1, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::FRAGMENT),
];

/// What the G-buffer pass needs to draw the host's depth in first.
#[derive(Clone, Copy, Debug)]
pub struct Import {
    /// The pipeline (the G-buffer's attachments).
    pub pipeline: vk::Pipeline,
    /// Its layout.
    pub layout: vk::PipelineLayout,
    /// The frame slot's set.
    pub set: vk::DescriptorSet,
    /// The push constants.
    pub map: HostDepthMap,
    /// The pixels read in and written back: the scene's screen rectangle and a margin (no pass
    /// reads the host's depth farther from the model).
    pub area: vk::Rect2D,
}

impl Import {
    /// Records the draw, inside the G-buffer's rendering, before the meshes.
    pub fn record(&self, device: &ash::Device, cmd: vk::CommandBuffer) {
        self.draw(device, cmd, self.pipeline);
    }

    /// Draws `pipeline` (the reading-in, or a write-back of the same layout) over the area,
    /// with the frame slot's set and the map.
    fn draw(&self, device: &ash::Device, cmd: vk::CommandBuffer, pipeline: vk::Pipeline) {
        // SAFETY: inside a rendering whose attachments the pipeline was made for; the set's
        // resources live until the frame completes.
        unsafe {
            device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline);
            device.cmd_bind_descriptor_sets(
                cmd,
                vk::PipelineBindPoint::GRAPHICS,
                self.layout,
                0,
                &[self.set],
                &[],
            );
            device.cmd_push_constants(
                cmd,
                self.layout,
                vk::ShaderStageFlags::FRAGMENT,
                0,
                bytes_of(&self.map),
            );
            device.cmd_set_scissor(cmd, 0, &[self.area]);
            device.cmd_draw(cmd, 3, 1, 0, 0);
        }
    }
}

/// How far beyond the scene's projected bounds the passes read the host's depth, in pixels:
/// the ink's window and half the widest line, the contour pass's 3 × 3 test, with room.
pub const AREA_MARGIN: i32 = crate::vk::shaders::shared::MAX_INK_RADIUS as i32 + 6;

/// The pixels of an `extent` frame within [`AREA_MARGIN`] of the projection (by `clip_from_world`)
/// of `corners` (a box's, world space): the whole frame where a corner lies behind the eye's
/// plane.
pub fn area(
    clip_from_world: Mat4,
    corners: impl IntoIterator<Item = glam::Vec3>,
    extent: vk::Extent2D,
) -> vk::Rect2D {
    let whole = vk::Rect2D { offset: vk::Offset2D::default(), extent };
    let (mut low, mut high) = (glam::Vec2::splat(f32::MAX), glam::Vec2::splat(f32::MIN));
    for corner in corners {
        let clip = clip_from_world * corner.extend(1.0);
        if !clip.is_finite() || clip.w <= 0.0 {
            return whole;
        }
        let ndc = glam::Vec2::new(clip.x, clip.y) / clip.w;
        low = low.min(ndc);
        high = high.max(ndc);
    }
    let size = glam::Vec2::new(extent.width as f32, extent.height as f32);
    let to_pixel = |ndc: glam::Vec2| (ndc * 0.5 + 0.5) * size;
    let (first, last) = (to_pixel(low), to_pixel(high));
    let clamp = |v: f32, max: u32| (v as i64).clamp(0, i64::from(max)) as i32;
    let x0 = clamp(first.x.floor() - AREA_MARGIN as f32, extent.width);
    let y0 = clamp(first.y.floor() - AREA_MARGIN as f32, extent.height);
    let x1 = clamp(last.x.ceil() + AREA_MARGIN as f32, extent.width);
    let y1 = clamp(last.y.ceil() + AREA_MARGIN as f32, extent.height);
    vk::Rect2D {
        offset: vk::Offset2D { x: x0, y: y0 },
        extent: vk::Extent2D { width: (x1 - x0).max(0) as u32, height: (y1 - y0).max(0) as u32 },
    }
}

/// The host depth's pipelines and descriptor sets (one per frame in flight: a host may hand a
/// different image each frame).
pub struct HostDepthPass {
    set_layout: vk::DescriptorSetLayout,
    pool: vk::DescriptorPool,
    sets: Vec<vk::DescriptorSet>,
    sampler: vk::Sampler,
    layout: vk::PipelineLayout,
    import: vk::Pipeline,
    /// The write-back pipelines made so far, by the host's format.
    write_back: Vec<(vk::Format, vk::Pipeline)>,
}

impl HostDepthPass {
    /// Creates the pass for `frames_in_flight` frame slots and a G-buffer whose depth buffer
    /// is `depth_format`.
    pub fn new(ctx: &Context, frames_in_flight: u32, depth_format: vk::Format) -> Result<Self> {
        let device = ctx.device();
        let mut pass = HostDepthPass {
            set_layout: vk::DescriptorSetLayout::null(),
            pool: vk::DescriptorPool::null(),
            sets: Vec::new(),
            sampler: vk::Sampler::null(),
            layout: vk::PipelineLayout::null(),
            import: vk::Pipeline::null(),
            write_back: Vec::new(),
        };
        let built = (|| {
            pass.set_layout = descriptors::set_layout(device, &BINDINGS)?;
            pass.pool = descriptors::pool(device, &BINDINGS, frames_in_flight)?;
            pass.sets = descriptors::allocate(
                device,
                pass.pool,
                pass.set_layout,
                frames_in_flight as usize,
            )?;
            let info = vk::SamplerCreateInfo::default()
                .mag_filter(vk::Filter::NEAREST)
                .min_filter(vk::Filter::NEAREST)
                .mipmap_mode(vk::SamplerMipmapMode::NEAREST)
                .address_mode_u(vk::SamplerAddressMode::CLAMP_TO_EDGE)
                .address_mode_v(vk::SamplerAddressMode::CLAMP_TO_EDGE)
                .address_mode_w(vk::SamplerAddressMode::CLAMP_TO_EDGE)
                .max_lod(0.0);
            // SAFETY: a valid create info.
            pass.sampler = unsafe { device.create_sampler(&info, None) }.vk("vkCreateSampler")?;
            let push = vk::PushConstantRange::default()
                .stage_flags(vk::ShaderStageFlags::FRAGMENT)
                .size(std::mem::size_of::<HostDepthMap>() as u32);
            pass.layout = pipeline::pipeline_layout(device, &[pass.set_layout], &[push])?;
            pass.import = create_pipeline(
                device,
                pass.layout,
                spirv::HOST_DEPTH_IN_FRAG,
                &COLOR_FORMATS,
                pipeline::DepthStencil {
                    format: depth_format,
                    depth_test: pipeline::DepthTest::Always,
                    // The stencil stays the clear's 0: the meshes set STENCIL_GEOMETRY.
                    stencil: None,
                    depth_only: false,
                },
            )?;
            Ok(())
        })();
        match built {
            Ok(()) => Ok(pass),
            Err(e) => {
                pass.destroy(ctx);
                Err(e)
            }
        }
    }

    /// Checks that `host` is a depth image this device can read (and write back into), and
    /// makes the write-back pipeline for its format if it is new.
    pub fn prepare(&mut self, ctx: &Context, host: &HostDepth) -> Result<()> {
        if !HOST_FORMATS.contains(&host.format) {
            return Err(Error::invalid(
                "target.depth.format",
                format!("{:?} (allowed: {HOST_FORMATS:?})", host.format),
            ));
        }
        if host.layout_before == vk::ImageLayout::UNDEFINED {
            return Err(Error::invalid(
                "target.depth.layout_before",
                "UNDEFINED: the host's depth is read, so it must be defined",
            ));
        }
        let mut features = vk::FormatFeatureFlags::SAMPLED_IMAGE;
        if host.write {
            features |= vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT;
        }
        ctx.require_format(host.format, features, "the host's depth")?;
        if host.write && !self.write_back.iter().any(|(f, _)| *f == host.format) {
            let pipeline = create_pipeline(
                ctx.device(),
                self.layout,
                spirv::HOST_DEPTH_OUT_FRAG,
                &[],
                pipeline::DepthStencil {
                    format: host.format,
                    depth_test: pipeline::DepthTest::Always,
                    stencil: None,
                    depth_only: true,
                },
            )?;
            self.write_back.push((host.format, pipeline));
        }
        Ok(())
    }

    /// Before the G-buffer pass of the frame in `slot`: points the slot's set at the host's
    /// depth and the G-buffer's view depth, makes the host's depth readable, and returns the
    /// G-buffer's first draw.
    pub fn begin(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        host: &HostDepth,
        slot: usize,
        view_depth: vk::ImageView,
        (map, area): (HostDepthMap, vk::Rect2D),
    ) -> Import {
        let set = self.sets[slot % self.sets.len()];
        // The slot's previous frame has finished (the caller's contract), so its set is free;
        // written every frame, as the host's views may change (or be recreated) between them.
        descriptors::write(
            device,
            set,
            &[
                (0, Resource::SampledDepth(host.view, self.sampler)),
                (1, Resource::StorageImage(view_depth)),
            ],
        );
        sync::image_barrier(
            device,
            cmd,
            host.image,
            range_of(host.format),
            Access::ANY,
            Access::FRAGMENT_SAMPLED_READ,
            host.layout_before,
            vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL,
        );
        Import { pipeline: self.import, layout: self.layout, set, map, area }
    }

    /// After the G-buffer pass: writes gongbi's depth back where [`HostDepth::write`] asks
    /// (reading the G-buffer's view depth, left readable by the G-buffer pass), and leaves the
    /// host's depth in its `layout_after`.
    pub fn finish(
        &self,
        device: &ash::Device,
        cmd: vk::CommandBuffer,
        host: &HostDepth,
        import: &Import,
        extent: vk::Extent2D,
    ) {
        let range = range_of(host.format);
        let read_only = vk::ImageLayout::DEPTH_STENCIL_READ_ONLY_OPTIMAL;
        let write_back = self.write_back.iter().find(|(f, _)| *f == host.format);
        let Some((_, pipeline)) = write_back.filter(|_| host.write) else {
            let (before, after) = (Access::FRAGMENT_SAMPLED_READ, Access::ANY);
            sync::image_barrier(
                device,
                cmd,
                host.image,
                range,
                before,
                after,
                read_only,
                host.layout_after,
            );
            return;
        };
        let attachment = vk::ImageLayout::DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
        let (read, write) = (Access::FRAGMENT_SAMPLED_READ, Access::DEPTH_ATTACHMENT);
        sync::image_barrier(device, cmd, host.image, range, read, write, read_only, attachment);
        let depth = vk::RenderingAttachmentInfo::default()
            .image_view(host.view)
            .image_layout(attachment)
            .load_op(vk::AttachmentLoadOp::LOAD)
            .store_op(vk::AttachmentStoreOp::STORE);
        let rendering = vk::RenderingInfo::default()
            .render_area(vk::Rect2D { offset: vk::Offset2D::default(), extent })
            .layer_count(1)
            .depth_attachment(&depth);
        // SAFETY: a command buffer in the recording state outside a rendering; the host's
        // image and view are live until the frame completes (the caller's contract).
        unsafe {
            device.cmd_begin_rendering(cmd, &rendering);
            pipeline::set_viewport(device, cmd, extent);
            import.draw(device, cmd, *pipeline);
            device.cmd_end_rendering(cmd);
        }
        let (before, after) = (Access::DEPTH_ATTACHMENT, Access::ANY);
        sync::image_barrier(
            device,
            cmd,
            host.image,
            range,
            before,
            after,
            attachment,
            host.layout_after,
        );
    }

    /// Destroys everything the pass created. The GPU must be done with it.
    pub fn destroy(&self, ctx: &Context) {
        let device = ctx.device();
        // SAFETY: created by this pass on this device; null handles are ignored.
        unsafe {
            for (_, pipeline) in &self.write_back {
                device.destroy_pipeline(*pipeline, None);
            }
            device.destroy_pipeline(self.import, None);
            device.destroy_pipeline_layout(self.layout, None);
            device.destroy_sampler(self.sampler, None);
            device.destroy_descriptor_pool(self.pool, None);
            device.destroy_descriptor_set_layout(self.set_layout, None);
        }
    }
}

fn create_pipeline(
    device: &ash::Device,
    layout: vk::PipelineLayout,
    fragment: &[u8],
    color_formats: &[vk::Format],
    depth: pipeline::DepthStencil,
) -> Result<vk::Pipeline> {
    pipeline::graphics_pipeline(
        device,
        &pipeline::GraphicsDesc {
            vertex: spirv::FULLSCREEN_VERT,
            fragment,
            fragment_specialization: None,
            vertex_bindings: &[],
            vertex_attributes: &[],
            color_formats,
            depth: Some(depth),
            write_color: true,
            blend_max: false,
            blend_over: false,
            layout,
            dynamic_front_face: false,
            dynamic_cull_mode: false,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn camera() -> Camera {
        Camera {
            eye: Vec3::new(0.0, 0.0, 5.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y_deg: 40.0,
            near: 0.5,
            far: 50.0,
            projection: crate::scene::camera::Projection::Perspective,
        }
    }

    #[test]
    fn the_map_reads_both_conventions_back_to_the_same_depth() {
        let camera = camera();
        let aspect = 1.5;
        let view = camera.view();
        let fov = camera.fov_y_deg.to_radians();
        let standard = camera.proj(aspect) * view;
        let reversed = glam::camera::rh::proj::vulkan::perspective(fov, aspect, 50.0, 0.5) * view;
        let infinite =
            glam::camera::rh::proj::vulkan::perspective_infinite_reverse(fov, aspect, 0.5);
        for view_proj in [standard, reversed, infinite * view] {
            let map = HostDepthMap::new(view_proj, &camera, aspect).unwrap();
            for t in [0.6f32, 3.0, 20.0] {
                let d = map.host_depth_at(t);
                let back = map.view_depth_of(d).unwrap();
                assert!((back - t).abs() < 1e-3 * t, "{t} -> {d} -> {back}");
            }
            // The far end is nothing.
            assert_eq!(map.view_depth_of(map.host_far[0]), None);
        }
        let map = HostDepthMap::new(reversed, &camera, aspect).unwrap();
        assert_eq!(map.host_far[1], -1.0);
    }

    #[test]
    fn the_area_is_the_boxs_screen_rectangle_and_a_margin() {
        let camera = camera();
        let extent = vk::Extent2D { width: 300, height: 200 };
        let clip = camera.proj(1.5) * camera.view();
        let corners = |half: f32| {
            (0..8).map(move |i| {
                let pick = |bit: i32| if i & bit == 0 { -half } else { half };
                glam::Vec3::new(pick(1), pick(2), pick(4))
            })
        };
        let rect = area(clip, corners(0.5), extent);
        // A box 1 wide at distance 4.5 to 5.5: at most ~0.62 of the 200-pixel height.
        assert!(rect.offset.x > 50 && rect.offset.y > 20, "{rect:?}");
        assert!(rect.extent.width < 200 && rect.extent.height < 150, "{rect:?}");
        let centre = (
            rect.offset.x + rect.extent.width as i32 / 2,
            rect.offset.y + rect.extent.height as i32 / 2,
        );
        assert!((centre.0 - 150).abs() <= 1 && (centre.1 - 100).abs() <= 1, "{rect:?}");
        // A box around the eye: the whole frame.
        let whole = area(clip, corners(6.0), extent);
        assert_eq!((whole.offset.x, whole.offset.y, whole.extent), (0, 0, extent));
    }

    #[test]
    fn another_view_is_refused() {
        let camera = camera();
        let moved = Camera { eye: Vec3::new(1.0, 0.0, 5.0), ..camera };
        let view_proj = moved.proj(1.0) * moved.view();
        let e = HostDepthMap::new(view_proj, &camera, 1.0).unwrap_err().to_string();
        assert!(e.contains("not the camera's"), "{e}");
        let wide = Camera { fov_y_deg: 60.0, ..camera };
        assert!(HostDepthMap::new(wide.proj(1.0) * wide.view(), &camera, 1.0).is_err());
        let parallel = camera.orthographic();
        assert!(HostDepthMap::new(parallel.proj(1.0) * parallel.view(), &camera, 1.0).is_err());
        assert!(HostDepthMap::new(Mat4::NAN, &camera, 1.0).is_err());
    }
}
