//! The crate's error type.

use std::path::PathBuf;

use ash::vk;

/// Everything that can go wrong at run time, in terms a caller can act on.
///
/// API misuse (for example recording with a target whose extent does not match the one the
/// renderer was sized for) is also reported here rather than by a panic, because a backend must
/// never bring its host down.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The Vulkan loader (`libvulkan.so.1`) could not be opened.
    #[error("cannot load the Vulkan loader: {0} (install libvulkan1, e.g. `apt-get install libvulkan1 mesa-vulkan-drivers`)")]
    Loader(String),
    /// A Vulkan call failed.
    #[error("{call} failed: {result:?}")]
    Vulkan {
        /// The Vulkan entry point that failed.
        call: &'static str,
        /// What it returned.
        result: vk::Result,
    },
    /// The device was lost (driver crash, GPU reset, or a hang).
    #[error("the Vulkan device was lost")]
    DeviceLost,
    /// The caller cancelled the work ([`crate::scene::progress::Preparation::cancel_on`]);
    /// what was in use before it is still in use.
    #[error("cancelled")]
    Cancelled,
    /// The device or driver lacks something gongbi needs.
    #[error("unsupported: {what}")]
    Unsupported {
        /// The missing feature, extension, format or limit, by its Vulkan name.
        what: String,
    },
    /// GPU memory could not be allocated.
    #[error("out of GPU memory allocating {name}: {reason}")]
    OutOfMemory {
        /// The name of the allocation.
        name: String,
        /// The allocator's message.
        reason: String,
    },
    /// A model, material or texture file could not be used.
    #[error("{}{}: {reason}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Asset {
        /// The file.
        path: PathBuf,
        /// The 1-based line in the file, where the parser knows it.
        line: Option<usize>,
        /// What is wrong, in one line.
        reason: String,
    },
    /// A style file could not be used: a TOML syntax error, an unknown key, a value of the
    /// wrong type or out of its range.
    #[error("{}{}: {}{reason}", path.display(),
        position.map(|(l, c)| format!(":{l}:{c}")).unwrap_or_default(),
        key.as_ref().map(|k| format!("{k}: ")).unwrap_or_default())]
    Style {
        /// The file.
        path: PathBuf,
        /// The 1-based line and column in the file, where known.
        position: Option<(usize, usize)>,
        /// The key, as a dotted path (`lines.crease.width`), where known.
        key: Option<String>,
        /// What is wrong and what is allowed, in one line.
        reason: String,
    },
    /// A scene, style or camera value is out of range or inconsistent.
    #[error("invalid {what}: {reason}")]
    Invalid {
        /// The setting or input, by name.
        what: String,
        /// What is wrong and what is allowed.
        reason: String,
    },
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An [`Error::Asset`] without a line number.
    pub(crate) fn asset(path: impl Into<PathBuf>, reason: impl Into<String>) -> Self {
        Error::Asset { path: path.into(), line: None, reason: reason.into() }
    }

    /// An [`Error::Invalid`].
    pub(crate) fn invalid(what: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Invalid { what: what.into(), reason: reason.into() }
    }

    /// An [`Error::Unsupported`].
    pub(crate) fn unsupported(what: impl Into<String>) -> Self {
        Error::Unsupported { what: what.into() }
    }
}

/// Turns a `VkResult` into an [`Error`], naming the call; `ERROR_DEVICE_LOST` becomes
/// [`Error::DeviceLost`].
pub(crate) trait VkContext<T> {
    /// Attaches the name of the Vulkan call.
    fn vk(self, call: &'static str) -> Result<T>;
}

impl<T> VkContext<T> for std::result::Result<T, vk::Result> {
    fn vk(self, call: &'static str) -> Result<T> {
        self.map_err(|result| match result {
            vk::Result::ERROR_DEVICE_LOST => Error::DeviceLost,
            result => Error::Vulkan { call, result },
        })
    }
}
