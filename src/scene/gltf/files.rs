//! The files a glTF names and the checks before the parser reads one: data URIs and files beside it, within the limits; glTF 1.0 refused by its version.

use super::*;

/// Where the files a glTF names are read from, and within which limits.
pub(super) struct Files<'a> {
    pub(super) dir: &'a Path,
    pub(super) read: &'a ReadFile<'a>,
    pub(super) limits: &'a LoadLimits,
}

impl Files<'_> {
    /// The bytes a URI names: base64 data, or a file relative to the glTF's folder.
    pub(super) fn uri_bytes(
        &self,
        uri: &str,
        limit: u64,
        raise: &str,
    ) -> std::result::Result<Vec<u8>, String> {
        if let Some(data) = uri.strip_prefix("data:") {
            let (header, payload) = data.split_once(',').ok_or("a data URI without a comma")?;
            if !header.ends_with(";base64") {
                return Err("a data URI that is not base64".into());
            }
            // Base64 decodes to three quarters of its length: the size is known before.
            let size = payload.len() as u64 / 4 * 3;
            if size > limit {
                return Err(over_limit(size, limit, raise));
            }
            return base64::engine::general_purpose::STANDARD
                .decode(payload)
                .map_err(|e| format!("bad base64 data: {e}"));
        }
        if uri.contains("://") || uri.starts_with("file:") {
            return Err(format!("the URI {uri} is neither a relative path nor data"));
        }
        let file = self.dir.join(percent_decode(uri));
        (self.read)(&file, limit, raise).map_err(|e| format!("{}: {e}", file.display()))
    }
}

/// Every buffer's bytes, each at least as long as the file says; an EXT_meshopt_compression
/// fallback buffer is not read, and holds none.
pub(super) fn load_buffers(
    document: &Document,
    mut blob: Option<Vec<u8>>,
    files: &Files,
) -> std::result::Result<Vec<Vec<u8>>, Refusal> {
    let mut buffers = Vec::new();
    for buffer in document.buffers() {
        let i = buffer.index();
        // EXT_meshopt_compression's fallback: decoded views take its place (`meshopt`).
        if super::meshopt::is_fallback(&buffer) {
            buffers.push(Vec::new());
            continue;
        }
        let data = match buffer.source() {
            ::gltf::buffer::Source::Bin => blob.take().ok_or_else(|| {
                format!("buffer {i} is the binary chunk, which the file does not have")
            })?,
            ::gltf::buffer::Source::Uri(uri) => files
                .uri_bytes(uri, files.limits.max_model_bytes, MODEL_LIMIT)
                .map_err(|e| format!("buffer {i}: {e}"))?,
        };
        if data.len() < buffer.length() {
            return Err(format!(
                "buffer {i} is short: {} bytes, the file says {}",
                data.len(),
                buffer.length()
            ));
        }
        buffers.push(data);
    }
    Ok(buffers)
}

/// Refuses glTF 1.0 (and any version but 2) before the 2.0 parser reads it: a binary file by
/// its header's version, a JSON one by its `asset.version`.
pub(super) fn check_version(bytes: &[u8]) -> std::result::Result<(), Refusal> {
    if crate::scene::model::is_glb(bytes) {
        return match bytes.get(4..8).map(|v| u32::from_le_bytes([v[0], v[1], v[2], v[3]])) {
            Some(2) => Ok(()),
            Some(1) => Err("glTF 1.0 (binary) is not supported (gongbi reads glTF 2.0)".into()),
            Some(v) => Err(format!("binary glTF version {v} is not supported (gongbi reads 2)")),
            None => Err("a binary glTF header cut short".into()),
        };
    }
    #[derive(serde::Deserialize)]
    struct Asset {
        version: serde_json::Value,
    }
    #[derive(serde::Deserialize)]
    struct Head {
        asset: Option<Asset>,
    }
    // Only the version is looked at here; everything else is the parser's.
    if let Ok(Head { asset: Some(Asset { version }) }) = serde_json::from_slice::<Head>(bytes) {
        let version = version.as_str().map_or(version.to_string(), str::to_owned);
        if !version.starts_with("2.") {
            return Err(format!("glTF {version} is not supported (gongbi reads glTF 2.0)"));
        }
    }
    Ok(())
}

/// A URI's percent-escapes decoded (`my%20mesh.bin` → `my mesh.bin`); malformed escapes are
/// kept as they are.
pub(super) fn percent_decode(uri: &str) -> String {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = |b: u8| (b as char).to_digit(16);
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            if let (Some(h), Some(l)) = (hex(bytes[i + 1]), hex(bytes[i + 2])) {
                out.push((h * 16 + l) as u8);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}
