//! Files the crate and its programs read and write: read within limits, written whole or not
//! at all.
//!
//! [`read_regular`] is how every file is read (models, material libraries, textures, the silk
//! image, style files, cameras): only a regular file, checked on the opened file (a symlink to
//! `/dev/zero` is refused too; a named pipe is opened without blocking, then refused), and at
//! most a limit of bytes, checked before the read and during it. [`LoadLimits`] holds the
//! limits a load obeys.
//!
//! [`write_atomically`] writes to a temporary file beside the target (same folder, so the same
//! file system) and renames it into place only once every byte is written and flushed to the
//! disk; a failed or interrupted write leaves the old file as it was, and removes the
//! temporary file. The command line writes every PNG, JPEG, camera file and picture of the
//! gallery through it.

use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};

/// The limits every load obeys, for files the caller did not make (SPEC §6's untrusted input).
/// Going over one is a one-line error naming the limit and how to raise it; a texture over
/// its limits is a warning, and the material is used without it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LoadLimits {
    /// The most bytes a model file or a material library may have (`--max-file-size`).
    /// Default 2 GiB.
    pub max_model_bytes: u64,
    /// The most bytes a texture, the silk image, a style file or a camera file may have.
    /// Default 256 MiB.
    pub max_image_bytes: u64,
    /// The most pixels a texture may have (`--max-texture-pixels`). Default 64 Mpx.
    pub max_texture_pixels: u64,
    /// The most triangles a model may have once its polygons are split (`--max-triangles`).
    /// Default 50 million.
    pub max_triangles: u64,
}

impl Default for LoadLimits {
    /// Limits that fit a machine like the project's (2 cores, 24 GiB).
    fn default() -> Self {
        LoadLimits {
            max_model_bytes: 2 << 30,
            max_image_bytes: 256 << 20,
            max_texture_pixels: 64 << 20,
            max_triangles: 50_000_000,
        }
    }
}

/// Why [`read_regular`] read nothing: one line without the path (the caller names it).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ReadError {
    /// The file cannot be opened or read: missing, no permission (the system's reason).
    Unreadable(String),
    /// The file is refused: not a regular file (a device, pipe, socket or folder), or over
    /// the limit.
    Refused(String),
}

impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReadError::Unreadable(reason) | ReadError::Refused(reason) => f.write_str(reason),
        }
    }
}

impl From<ReadError> for String {
    fn from(e: ReadError) -> String {
        e.to_string()
    }
}

/// Reads the regular file at `path`, at most `limit` bytes; `raise` says how to raise the limit
/// (e.g. "--max-file-size").
pub fn read_regular(path: &Path, limit: u64, raise: &str) -> Result<Vec<u8>, ReadError> {
    let unreadable = |e: std::io::Error| ReadError::Unreadable(e.to_string());
    let file = open_regular(path)?;
    let size = file.metadata().map_err(unreadable)?.len();
    let over = |size: u64| ReadError::Refused(over_limit(size, limit, raise));
    if size > limit {
        return Err(over(size));
    }
    let mut bytes = Vec::with_capacity(size as usize);
    // One byte past the limit tells a file that grew while it was read.
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes).map_err(unreadable)?;
    if bytes.len() as u64 > limit {
        return Err(over(bytes.len() as u64));
    }
    Ok(bytes)
}

/// How to raise [`LoadLimits::max_model_bytes`], as the loaders' messages say.
pub const MODEL_LIMIT: &str = "--max-file-size, or LoadLimits::max_model_bytes";
/// How to raise [`LoadLimits::max_image_bytes`].
pub const IMAGE_LIMIT: &str = "LoadLimits::max_image_bytes";

/// How a loader reads a file a model refers to: its path, its byte limit and how to raise it;
/// its bytes, or why not. [`read_regular`] for files on disk, [`in_memory`] for a caller's.
pub(crate) type ReadFile<'a> = dyn Fn(&Path, u64, &str) -> Result<Vec<u8>, ReadError> + 'a;

/// A [`ReadFile`] over a caller's files: a path (`/` separators) asked of `files`, `None` read
/// as a missing file, the byte limit applied to what it gives.
pub(crate) fn in_memory(
    files: impl Fn(&str) -> Option<Vec<u8>>,
) -> impl Fn(&Path, u64, &str) -> Result<Vec<u8>, ReadError> {
    move |p: &Path, limit: u64, raise: &str| {
        let key = p.to_string_lossy().replace('\\', "/");
        let bytes = files(&key).ok_or_else(|| ReadError::Unreadable("not found".to_owned()))?;
        match bytes.len() as u64 {
            size if size > limit => Err(ReadError::Refused(over_limit(size, limit, raise))),
            _ => Ok(bytes),
        }
    }
}

/// Checks a model handed over in memory, of `size` bytes, against `limits`: the one-line error
/// a file of that size would be.
pub(crate) fn check_model_size(
    name: &str,
    size: usize,
    limits: &LoadLimits,
) -> crate::error::Result<()> {
    let (size, limit) = (size as u64, limits.max_model_bytes);
    if size > limit {
        let reason = over_limit(size, limit, MODEL_LIMIT);
        return Err(crate::Error::asset(
            Path::new(name),
            format!("cannot read the file: {reason}"),
        ));
    }
    Ok(())
}

/// The message of a file of `size` bytes over a `limit` that `raise` raises.
pub fn over_limit(size: u64, limit: u64, raise: &str) -> String {
    format!("{size} bytes or more, over the limit of {limit} bytes (raise it with {raise})")
}

/// [`read_regular`] as UTF-8 text.
pub fn read_regular_text(path: &Path, limit: u64, raise: &str) -> Result<String, ReadError> {
    String::from_utf8(read_regular(path, limit, raise)?)
        .map_err(|_| ReadError::Refused("not UTF-8 text".to_owned()))
}

/// Opens `path` for reading if what it names (after symlinks) is a regular file. A named pipe
/// is opened without blocking (`O_NONBLOCK`, which a regular file's reads ignore), so the check
/// on the open descriptor comes before anything waits for a writer.
fn open_regular(path: &Path) -> Result<std::fs::File, ReadError> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let unreadable = |e: std::io::Error| ReadError::Unreadable(e.to_string());
    let file = options.open(path).map_err(unreadable)?;
    let kind = file.metadata().map_err(unreadable)?.file_type();
    if kind.is_file() {
        return Ok(file);
    }
    Err(ReadError::Refused(format!("not a regular file ({})", kind_name(kind))))
}

/// What a file that is not a regular one is, in words.
fn kind_name(kind: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return "a named pipe";
        }
        if kind.is_socket() {
            return "a socket";
        }
        if kind.is_char_device() || kind.is_block_device() {
            return "a device";
        }
    }
    if kind.is_dir() {
        "a folder"
    } else {
        "not a file"
    }
}

/// Writes `path` through `write`, atomically (see the [module docs](self)): `write` gets a
/// buffered writer to a temporary file, and only its success renames the file into place.
/// Errors name nothing: the caller names the path.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let temporary = temporary_path(path);
    let result = (|| {
        let file = std::fs::OpenOptions::new().write(true).create_new(true).open(&temporary)?;
        let mut writer = BufWriter::new(file);
        write(&mut writer)?;
        let file = writer.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        std::fs::rename(&temporary, path)
    })();
    if result.is_err() {
        // Best effort: the file may not exist (creating it failed).
        let _ = std::fs::remove_file(&temporary);
    }
    result
}

/// A file name beside `path` that no other writer uses: `.NAME.PID.N.tmp`.
fn temporary_path(path: &Path) -> PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(0);
    let name = path.file_name().map_or("output".into(), |n| n.to_string_lossy().into_owned());
    let n = NEXT.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}.{}.{n}.tmp", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_regular_files_within_the_limit_are_read() {
        let dir = folder();
        let path = dir.join("model.obj");
        std::fs::write(&path, b"v 0 0 0\n").unwrap();
        assert_eq!(read_regular(&path, 8, "--x").unwrap(), b"v 0 0 0\n");
        let over = read_regular(&path, 7, "--max-file-size").unwrap_err().to_string();
        assert!(over.contains("limit of 7 bytes") && over.contains("--max-file-size"), "{over}");
        let folder_error = read_regular(&dir, 1 << 20, "--x").unwrap_err().to_string();
        assert_eq!(folder_error, "not a regular file (a folder)");
        #[cfg(unix)]
        {
            // A symlink to a device is judged by what it opens, not by its name.
            if Path::new("/dev/zero").exists() {
                let link = dir.join("zero.mtl");
                std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
                let device = read_regular(&link, 1 << 30, "--x").unwrap_err().to_string();
                assert_eq!(device, "not a regular file (a device)");
            } else {
                eprintln!("no /dev/zero here: the device case is skipped");
            }
            // A named pipe with no writer: refused at once, not waited on.
            let fifo = dir.join("pipe.mtl");
            let name = std::ffi::CString::new(fifo.to_string_lossy().as_bytes()).unwrap();
            // SAFETY: a valid NUL-terminated path.
            assert_eq!(unsafe { libc::mkfifo(name.as_ptr(), 0o600) }, 0);
            let started = std::time::Instant::now();
            let pipe = read_regular(&fifo, 1 << 20, "--x").unwrap_err().to_string();
            assert_eq!(pipe, "not a regular file (a named pipe)");
            assert!(started.elapsed().as_secs() < 2);
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    fn folder() -> PathBuf {
        let n = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        let dir = std::env::temp_dir().join(format!("gongbi-files-{}-{n}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temporary() {
        let dir = folder();
        let path = dir.join("picture.png");
        std::fs::write(&path, b"the old bytes").unwrap();
        let failed = write_atomically(&path, |w| {
            w.write_all(&[7u8; 100_000])?;
            Err(std::io::Error::other("the encoder failed half way"))
        });
        assert!(failed.is_err());
        assert_eq!(std::fs::read(&path).unwrap(), b"the old bytes");
        let left: Vec<_> =
            std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(left, ["picture.png"], "a temporary file was left behind");

        write_atomically(&path, |w| w.write_all(b"new")).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        // A folder that does not exist: an error, nothing written.
        assert!(write_atomically(&dir.join("no/such/folder.png"), |w| w.write_all(b"x")).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
