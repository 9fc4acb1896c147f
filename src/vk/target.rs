//! What a frame is recorded into: the host's images, described by their handles (the
//! renderer's [`Target`], and the host's depth buffer a frame's objects are tested against).

use ash::vk;
use glam::Mat4;

/// The image a frame is recorded into: the caller's, described by its handles.
#[derive(Clone, Copy, Debug)]
pub struct Target {
    /// The image.
    pub image: vk::Image,
    /// A 2D colour view of its first mip and layer.
    pub view: vk::ImageView,
    /// Its size; must equal the renderer's extent.
    pub extent: vk::Extent2D,
    /// Its format; must equal the renderer's target format.
    pub format: vk::Format,
    /// Its layout when the frame begins (`UNDEFINED` to discard its contents).
    pub layout_before: vk::ImageLayout,
    /// The layout the frame leaves it in.
    pub layout_after: vk::ImageLayout,
    /// The host's depth buffer, which the frame's objects are tested against (`None`: only
    /// their own); see [`crate::passes::host_depth`].
    pub depth: Option<HostDepth>,
}

/// The host's depth buffer, which a frame's objects are tested against (see [`crate::passes::host_depth`]
/// for what it must be).
#[derive(Clone, Copy, Debug)]
pub struct HostDepth {
    /// The image.
    pub image: vk::Image,
    /// A 2D view of its depth aspect alone.
    pub view: vk::ImageView,
    /// Its format: a depth format the device can sample.
    pub format: vk::Format,
    /// Its layout when the frame begins: not `UNDEFINED`, its contents are read.
    pub layout_before: vk::ImageLayout,
    /// The layout the frame leaves it in.
    pub layout_after: vk::ImageLayout,
    /// The host's world → clip matrix (projection × view) its depth was drawn with: the
    /// depth convention is read from it.
    pub view_proj: Mat4,
    /// Write gongbi's own depth into it where gongbi's objects show (in the host's
    /// convention), so that the host's later draws are hidden behind them.
    pub write: bool,
}
