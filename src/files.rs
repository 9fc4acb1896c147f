//! Files the crate and its programs write: whole or not at all.
//!
//! [`write_atomically`] writes to a temporary file beside the target (same folder, so the same
//! file system) and renames it into place only once every byte is written and flushed to the
//! disk; a failed or interrupted write leaves the old file as it was, and removes the
//! temporary file. The command line writes every PNG, JPEG, camera file and picture of the
//! gallery through it.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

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
