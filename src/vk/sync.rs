//! synchronization2 barriers, written explicitly at each pass boundary through three helpers.

use ash::vk;

/// A pipeline stage and the memory access made there: one side of a barrier.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Access {
    /// The stages.
    pub stage: vk::PipelineStageFlags2,
    /// The accesses.
    pub access: vk::AccessFlags2,
}

impl Access {
    /// Nothing to wait for (first use) or nothing to make visible.
    pub const NONE: Access =
        Access { stage: vk::PipelineStageFlags2::NONE, access: vk::AccessFlags2::NONE };
    /// A transfer write (copy destination, clear, update).
    pub const TRANSFER_WRITE: Access = Access {
        stage: vk::PipelineStageFlags2::ALL_TRANSFER,
        access: vk::AccessFlags2::TRANSFER_WRITE,
    };
    /// A transfer read (copy source).
    pub const TRANSFER_READ: Access = Access {
        stage: vk::PipelineStageFlags2::ALL_TRANSFER,
        access: vk::AccessFlags2::TRANSFER_READ,
    };
    /// A host read of mapped memory.
    pub const HOST_READ: Access =
        Access { stage: vk::PipelineStageFlags2::HOST, access: vk::AccessFlags2::HOST_READ };
    /// A colour attachment write.
    pub const COLOR_ATTACHMENT_WRITE: Access = Access {
        stage: vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
        access: vk::AccessFlags2::COLOR_ATTACHMENT_WRITE,
    };
    /// A colour attachment read (blending over it, loading it) and write.
    pub const COLOR_ATTACHMENT: Access = Access {
        stage: vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
        access: vk::AccessFlags2::from_raw(
            vk::AccessFlags2::COLOR_ATTACHMENT_READ.as_raw()
                | vk::AccessFlags2::COLOR_ATTACHMENT_WRITE.as_raw(),
        ),
    };
    /// Depth test and write.
    pub const DEPTH_ATTACHMENT: Access = Access {
        stage: vk::PipelineStageFlags2::from_raw(
            vk::PipelineStageFlags2::EARLY_FRAGMENT_TESTS.as_raw()
                | vk::PipelineStageFlags2::LATE_FRAGMENT_TESTS.as_raw(),
        ),
        access: vk::AccessFlags2::from_raw(
            vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_READ.as_raw()
                | vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE.as_raw(),
        ),
    };
    /// An indirect draw's read of its parameters.
    pub const INDIRECT_READ: Access = Access {
        stage: vk::PipelineStageFlags2::DRAW_INDIRECT,
        access: vk::AccessFlags2::INDIRECT_COMMAND_READ,
    };
    /// A storage-buffer read in a vertex shader.
    pub const VERTEX_READ: Access = Access {
        stage: vk::PipelineStageFlags2::VERTEX_SHADER,
        access: vk::AccessFlags2::SHADER_STORAGE_READ,
    };
    /// A storage-image or sampled read in a compute shader.
    pub const COMPUTE_READ: Access = Access {
        stage: vk::PipelineStageFlags2::COMPUTE_SHADER,
        access: vk::AccessFlags2::SHADER_STORAGE_READ,
    };
    /// A storage-image write in a compute shader.
    pub const COMPUTE_WRITE: Access = Access {
        stage: vk::PipelineStageFlags2::COMPUTE_SHADER,
        access: vk::AccessFlags2::SHADER_STORAGE_WRITE,
    };
    /// A storage-image read in a fragment shader.
    pub const FRAGMENT_READ: Access = Access {
        stage: vk::PipelineStageFlags2::FRAGMENT_SHADER,
        access: vk::AccessFlags2::SHADER_STORAGE_READ,
    };
    /// A sampled read in a fragment shader.
    pub const FRAGMENT_SAMPLED_READ: Access = Access {
        stage: vk::PipelineStageFlags2::FRAGMENT_SHADER,
        access: vk::AccessFlags2::SHADER_SAMPLED_READ,
    };
    /// A sampled read in any shader (textures).
    pub const ANY_SHADER_READ: Access = Access {
        stage: vk::PipelineStageFlags2::ALL_COMMANDS,
        access: vk::AccessFlags2::SHADER_SAMPLED_READ,
    };
    /// A uniform read in any graphics or compute shader.
    pub const UNIFORM_READ: Access = Access {
        stage: vk::PipelineStageFlags2::from_raw(
            vk::PipelineStageFlags2::VERTEX_SHADER.as_raw()
                | vk::PipelineStageFlags2::FRAGMENT_SHADER.as_raw()
                | vk::PipelineStageFlags2::COMPUTE_SHADER.as_raw(),
        ),
        access: vk::AccessFlags2::UNIFORM_READ,
    };
    /// Anything: for images whose previous or next use belongs to the host program.
    pub const ANY: Access = Access {
        stage: vk::PipelineStageFlags2::ALL_COMMANDS,
        access: vk::AccessFlags2::from_raw(
            vk::AccessFlags2::MEMORY_READ.as_raw() | vk::AccessFlags2::MEMORY_WRITE.as_raw(),
        ),
    };

    /// Both accesses at once.
    pub const fn and(self, other: Access) -> Access {
        Access {
            stage: vk::PipelineStageFlags2::from_raw(self.stage.as_raw() | other.stage.as_raw()),
            access: vk::AccessFlags2::from_raw(self.access.as_raw() | other.access.as_raw()),
        }
    }
}

/// An image memory barrier with a layout transition (`old` may be `UNDEFINED` to discard).
#[allow(clippy::too_many_arguments)]
pub fn image_barrier(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    image: vk::Image,
    range: vk::ImageSubresourceRange,
    src: Access,
    dst: Access,
    old: vk::ImageLayout,
    new: vk::ImageLayout,
) {
    let barrier = image_barrier_info(image, range, src, dst, old, new);
    let dependency =
        vk::DependencyInfo::default().image_memory_barriers(std::slice::from_ref(&barrier));
    // SAFETY: a valid command buffer in the recording state, owned by the caller.
    unsafe { device.cmd_pipeline_barrier2(cmd, &dependency) };
}

/// The barrier [`image_barrier`] records, for batching several into one dependency.
pub fn image_barrier_info(
    image: vk::Image,
    range: vk::ImageSubresourceRange,
    src: Access,
    dst: Access,
    old: vk::ImageLayout,
    new: vk::ImageLayout,
) -> vk::ImageMemoryBarrier2<'static> {
    vk::ImageMemoryBarrier2::default()
        .src_stage_mask(src.stage)
        .src_access_mask(src.access)
        .dst_stage_mask(dst.stage)
        .dst_access_mask(dst.access)
        .old_layout(old)
        .new_layout(new)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .image(image)
        .subresource_range(range)
}

/// Several image barriers in one dependency.
pub fn image_barriers(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    barriers: &[vk::ImageMemoryBarrier2<'_>],
) {
    let dependency = vk::DependencyInfo::default().image_memory_barriers(barriers);
    // SAFETY: a valid command buffer in the recording state, owned by the caller.
    unsafe { device.cmd_pipeline_barrier2(cmd, &dependency) };
}

/// A global memory barrier (buffers, host access).
pub fn memory_barrier(device: &ash::Device, cmd: vk::CommandBuffer, src: Access, dst: Access) {
    let barrier = vk::MemoryBarrier2::default()
        .src_stage_mask(src.stage)
        .src_access_mask(src.access)
        .dst_stage_mask(dst.stage)
        .dst_access_mask(dst.access);
    let dependency = vk::DependencyInfo::default().memory_barriers(std::slice::from_ref(&barrier));
    // SAFETY: a valid command buffer in the recording state, owned by the caller.
    unsafe { device.cmd_pipeline_barrier2(cmd, &dependency) };
}
