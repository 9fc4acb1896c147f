//! The edge-detection pass (compute): SPEC §4's silhouette, crease and material-boundary tests
//! between each pixel and its 4-neighbours in the G-buffer, into `edges` (`R32_UINT`, the
//! `EDGE_*` bits of `glsl/shared.h`, and the pixel's material id). A pair's line goes on its
//! nearer pixel; the composite turns the bits into anti-aliased ink of that pixel's
//! material's width and colour (none for a line type the material has off, though the wash
//! still deepens towards it). [`crate::reference::edge_flags`] is its CPU reference.

use ash::vk;

use crate::context::Context;
use crate::descriptors::{self, Resource};
use crate::error::Result;
use crate::memory::{Image, ImageDesc};
use crate::passes::{gbuffer::GBuffer, FrameBuffers};
use crate::pipeline::ComputeKernel;
use crate::shaders::{shared::EDGE_GROUP_SIZE, spirv};
use crate::sync::{self, Access};

/// The format of the edge flags.
pub const EDGES_FORMAT: vk::Format = vk::Format::R32_UINT;

const BINDINGS: [descriptors::Binding; 4] = [
    (0, vk::DescriptorType::UNIFORM_BUFFER, vk::ShaderStageFlags::COMPUTE),
    (1, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (2, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
    (3, vk::DescriptorType::STORAGE_IMAGE, vk::ShaderStageFlags::COMPUTE),
];

/// The edge-detection pass.
pub struct EdgePass {
    /// Its set, layout and pipeline.
    kernel: ComputeKernel,
    /// The per-pixel line flags, sized to the output.
    pub edges: Image,
}

impl EdgePass {
    /// Creates the pass reading `gbuffer` and `buffers`.
    pub fn new(ctx: &Context, gbuffer: &GBuffer, buffers: FrameBuffers) -> Result<Self> {
        ctx.require_format(
            EDGES_FORMAT,
            vk::FormatFeatureFlags::STORAGE_IMAGE | vk::FormatFeatureFlags::TRANSFER_SRC,
            "the edge flags",
        )?;
        let edges = create_image(ctx, gbuffer.lines.desc.extent)?;
        match ComputeKernel::new(ctx.device(), &BINDINGS, 1, 0, spirv::EDGES_COMP, &[0]) {
            Ok(kernel) => {
                let pass = EdgePass { kernel, edges };
                pass.write_set(ctx.device(), gbuffer, buffers);
                Ok(pass)
            }
            Err(e) => {
                ctx.destroy_image(edges);
                Err(e)
            }
        }
    }

    fn write_set(&self, device: &ash::Device, gbuffer: &GBuffer, buffers: FrameBuffers) {
        descriptors::write(
            device,
            self.kernel.sets[0],
            &[
                (0, Resource::UniformBuffer(buffers.frame_uniforms)),
                (1, Resource::StorageImage(gbuffer.lines.view)),
                (2, Resource::StorageImage(gbuffer.view_depth.view)),
                (3, Resource::StorageImage(self.edges.view)),
            ],
        );
    }

    /// Replaces the flags image with `edges` (from [`create_image`], of the new G-buffer's
    /// size), destroys the old one and reads `gbuffer` from now on. The GPU must be done with
    /// the old images.
    pub fn replace_image(
        &mut self,
        ctx: &Context,
        edges: Image,
        gbuffer: &GBuffer,
        buffers: FrameBuffers,
    ) {
        ctx.destroy_image(std::mem::replace(&mut self.edges, edges));
        self.write_set(ctx.device(), gbuffer, buffers);
    }

    /// Records the pass, or with `needed` false only moves `edges` to `GENERAL` (no data: with
    /// object-space lines nothing reads the flags). The G-buffer must be
    /// in `GENERAL`, its writes made visible to compute reads (the G-buffer pass does that);
    /// leaves `edges` in `GENERAL` for fragment reads.
    pub fn record(&self, device: &ash::Device, cmd: vk::CommandBuffer, needed: bool) {
        let extent = self.edges.desc.extent;
        // Unneeded, the flags are still bound: the distance field's sets bind them (its first
        // flood then reads the centre lines) and so does the composite.
        let next = if needed {
            Access::COMPUTE_WRITE
        } else {
            Access::FRAGMENT_READ.and(Access::COMPUTE_READ)
        };
        sync::image_barrier(
            device,
            cmd,
            self.edges.raw,
            self.edges.range(),
            Access::FRAGMENT_READ.and(Access::TRANSFER_READ).and(Access::COMPUTE_READ),
            next,
            vk::ImageLayout::UNDEFINED,
            vk::ImageLayout::GENERAL,
        );
        if !needed {
            return;
        }
        self.kernel.dispatch(device, cmd, (0, 0), &[], extent, EDGE_GROUP_SIZE);
        sync::image_barrier(
            device,
            cmd,
            self.edges.raw,
            self.edges.range(),
            Access::COMPUTE_WRITE,
            Access::FRAGMENT_READ,
            vk::ImageLayout::GENERAL,
            vk::ImageLayout::GENERAL,
        );
    }

    /// Destroys everything the pass created. The GPU must be done with it.
    pub fn destroy(self, ctx: &Context) {
        self.kernel.destroy(ctx.device());
        ctx.destroy_image(self.edges);
    }
}

/// Creates a flags image for outputs of `extent`.
pub fn create_image(ctx: &Context, extent: vk::Extent2D) -> Result<Image> {
    let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC;
    ctx.create_image("edges", ImageDesc::new_2d(EDGES_FORMAT, extent).usage(usage))
}
