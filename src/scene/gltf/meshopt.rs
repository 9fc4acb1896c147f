//! EXT_meshopt_compression: buffer views stored in meshoptimizer's vertex and index codecs, as
//! `gltfpack -c` writes them, decoded by meshoptimizer's own decoder (the `meshopt` crate)
//! before anything reads them.
//!
//! Each compressed view is decoded into a buffer of its own, and the view is pointed at it:
//! from then on the accessors, their range checks and the `gltf` crate's reader see an
//! ordinary file. A buffer the extension marks as the fallback holds no data gongbi needs (it
//! stands for the decoded bytes, and files often leave it without a URI); it is not read.

use serde::Deserialize;

use super::*;

/// The extension's name in a file.
pub(super) const EXTENSION: &str = "EXT_meshopt_compression";

/// A buffer view's `EXT_meshopt_compression` object.
#[derive(Deserialize)]
#[serde(rename_all = "camelCase")]
struct Compressed {
    /// The buffer holding the compressed bytes.
    buffer: usize,
    #[serde(default)]
    byte_offset: usize,
    byte_length: usize,
    /// The decoded element's size in bytes.
    byte_stride: usize,
    /// The decoded elements.
    count: usize,
    mode: Mode,
    #[serde(default)]
    filter: Filter,
}

#[derive(Clone, Copy, Deserialize, Debug)]
#[serde(rename_all = "UPPERCASE")]
enum Mode {
    Attributes,
    Triangles,
    Indices,
}

#[derive(Clone, Copy, Default, Deserialize, Debug)]
#[serde(rename_all = "UPPERCASE")]
enum Filter {
    #[default]
    None,
    Octahedral,
    Quaternion,
    Exponential,
}

/// Whether `buffer` is the extension's fallback (its bytes stand in for decoded views).
pub(super) fn is_fallback(buffer: &::gltf::Buffer) -> bool {
    buffer
        .extension_value(EXTENSION)
        .and_then(|e| e.get("fallback"))
        .and_then(|f| f.as_bool())
        .unwrap_or(false)
}

/// The document and its buffers with every compressed view decoded into a buffer of its own,
/// together at most `limit` bytes. A view that still reads a fallback buffer, a compressed
/// range out of its buffer, parameters the extension does not allow, or bytes that do not
/// decode are refused, naming the view.
pub(super) fn decode(
    document: Document,
    mut buffers: Vec<Vec<u8>>,
    limit: u64,
) -> std::result::Result<(Document, Vec<Vec<u8>>), Refusal> {
    let fallback: Vec<bool> = document.buffers().map(|b| is_fallback(&b)).collect();
    if !fallback.contains(&true)
        && !document.views().any(|v| v.extension_value(EXTENSION).is_some())
    {
        return Ok((document, buffers));
    }
    let mut root = document.into_json();
    let mut decoded_bytes = 0u64;
    for (v, view) in root.buffer_views.iter_mut().enumerate() {
        let others = view.extensions.as_mut().map(|e| &mut e.others);
        let Some(value) = others.and_then(|o| o.remove(EXTENSION)) else {
            if fallback.get(view.buffer.value()) == Some(&true) {
                return Err(format!(
                    "buffer view {v} reads buffer {}, which is {EXTENSION}'s fallback, without \
                     being compressed",
                    view.buffer.value()
                ));
            }
            continue;
        };
        let compressed: Compressed = serde_json::from_value(value)
            .map_err(|e| format!("buffer view {v}: {EXTENSION}: {e}"))?;
        let source = match buffers.get(compressed.buffer) {
            Some(_) if fallback[compressed.buffer] => {
                return Err(format!(
                    "buffer view {v}: its compressed bytes are in buffer {}, the fallback",
                    compressed.buffer
                ))
            }
            Some(source) => source,
            None => {
                return Err(format!(
                    "buffer view {v}: its compressed bytes are in buffer {}, which does not exist",
                    compressed.buffer
                ))
            }
        };
        let range =
            compressed.byte_offset..compressed.byte_offset.saturating_add(compressed.byte_length);
        let Some(bytes) = source.get(range.clone()) else {
            return Err(format!(
                "buffer view {v}: its compressed bytes {}..{} lie beyond buffer {}'s {} bytes",
                range.start,
                range.end,
                compressed.buffer,
                source.len()
            ));
        };
        let size = compressed.count.saturating_mul(compressed.byte_stride);
        decoded_bytes = decoded_bytes.saturating_add(size as u64);
        if decoded_bytes > limit {
            return Err(format!(
                "buffer view {v}: the compressed views decode to {}",
                over_limit(decoded_bytes, limit, MODEL_LIMIT)
            ));
        }
        let data = decode_view(bytes, &compressed).map_err(|e| format!("buffer view {v}: {e}"))?;
        // The view now reads its decoded bytes, from a buffer of its own.
        view.buffer = ::gltf::json::Index::new(buffers.len() as u32);
        view.byte_offset = None;
        view.byte_length = (data.len() as u64).into();
        root.buffers.push(::gltf::json::Buffer {
            byte_length: (data.len() as u64).into(),
            name: None,
            uri: None,
            extensions: None,
            extras: Default::default(),
        });
        buffers.push(data);
    }
    Ok((Document::from_json_without_validation(root), buffers))
}

/// One view's elements decoded, after checking every parameter the decoder would otherwise
/// assert on (meshoptimizer's decoders are safe on untrusted bytes, not on bad sizes).
fn decode_view(bytes: &[u8], c: &Compressed) -> std::result::Result<Vec<u8>, String> {
    let (count, stride) = (c.count, c.byte_stride);
    let bad = |what: &str| Err(format!("{EXTENSION} {:?} with {what}", c.mode));
    if count == 0 {
        return bad("count 0");
    }
    match c.mode {
        Mode::Attributes if stride == 0 || stride > 256 || stride % 4 != 0 => {
            return bad(&format!("byteStride {stride} (a multiple of 4 up to 256)"));
        }
        Mode::Triangles | Mode::Indices if stride != 2 && stride != 4 => {
            return bad(&format!("byteStride {stride} (2 or 4)"));
        }
        Mode::Triangles if count % 3 != 0 => {
            return bad(&format!("count {count} (triangles: a multiple of 3)"));
        }
        _ => {}
    }
    match (c.mode, c.filter, stride) {
        (_, Filter::None, _)
        | (Mode::Attributes, Filter::Octahedral, 4 | 8)
        | (Mode::Attributes, Filter::Quaternion, 8)
        | (Mode::Attributes, Filter::Exponential, _) => {}
        (_, filter, _) => return bad(&format!("filter {filter:?} on byteStride {stride}")),
    }
    let mut out = vec![0u8; count * stride];
    let (destination, source) = (out.as_mut_ptr().cast(), bytes.as_ptr());
    // SAFETY: `out` holds `count * stride` bytes, which is what each decoder writes; `bytes`
    // is read within its length; the sizes are ones the decoders accept (checked above).
    let status = unsafe {
        match c.mode {
            Mode::Attributes => ::meshopt::ffi::meshopt_decodeVertexBuffer(
                destination,
                count,
                stride,
                source,
                bytes.len(),
            ),
            Mode::Triangles => ::meshopt::ffi::meshopt_decodeIndexBuffer(
                destination,
                count,
                stride,
                source,
                bytes.len(),
            ),
            Mode::Indices => ::meshopt::ffi::meshopt_decodeIndexSequence(
                destination,
                count,
                stride,
                source,
                bytes.len(),
            ),
        }
    };
    if status != 0 {
        return Err(format!(
            "its {EXTENSION} {:?} bytes do not decode (meshoptimizer's code {status})",
            c.mode
        ));
    }
    let destination = out.as_mut_ptr().cast();
    // SAFETY: the filters rewrite the `count` elements of `stride` bytes in place; the
    // strides are the ones each filter takes (checked above).
    unsafe {
        match c.filter {
            Filter::None => {}
            Filter::Octahedral => {
                ::meshopt::ffi::meshopt_decodeFilterOct(destination, count, stride)
            }
            Filter::Quaternion => {
                ::meshopt::ffi::meshopt_decodeFilterQuat(destination, count, stride)
            }
            Filter::Exponential => {
                ::meshopt::ffi::meshopt_decodeFilterExp(destination, count, stride)
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn compressed(count: usize, byte_stride: usize, mode: Mode, filter: Filter) -> Compressed {
        Compressed { buffer: 0, byte_offset: 0, byte_length: 0, byte_stride, count, mode, filter }
    }

    #[test]
    fn index_sequences_and_quaternions_decode() {
        // The two forms gltfpack's files rarely hold: an index sequence (INDICES) and the
        // quaternion filter, from meshoptimizer's own encoders.
        let indices = [0u32, 7, 3, 3, 9, 1000, 2];
        let bytes = ::meshopt::encode_index_sequence(&indices, 1001).unwrap();
        let decoded = decode_view(&bytes, &compressed(7, 4, Mode::Indices, Filter::None)).unwrap();
        let read: Vec<u32> =
            decoded.chunks(4).map(|c| u32::from_le_bytes(c.try_into().unwrap())).collect();
        assert_eq!(read, indices);

        let quaternions = [[0.0f32, 0.0, 0.0, 1.0], [0.5, 0.5, 0.5, 0.5]];
        let encoded = ::meshopt::encode_filter_quat(&quaternions, 12);
        let bytes = ::meshopt::encode_vertex_buffer(&encoded).unwrap();
        let decoded =
            decode_view(&bytes, &compressed(2, 8, Mode::Attributes, Filter::Quaternion)).unwrap();
        for (q, e) in decoded.chunks(8).zip(quaternions) {
            let q: Vec<f32> = q
                .chunks(2)
                .map(|c| f32::from(i16::from_le_bytes([c[0], c[1]])) / 32767.0)
                .collect();
            assert!(q.iter().zip(e).all(|(a, b)| (a - b).abs() < 1e-3), "{q:?} against {e:?}");
        }
    }

    #[test]
    fn sizes_the_decoders_would_assert_on_are_refused_first() {
        let bytes = [0u8; 64];
        for (c, expected) in [
            (compressed(0, 4, Mode::Attributes, Filter::None), "count 0"),
            (compressed(3, 260, Mode::Attributes, Filter::None), "byteStride 260"),
            (compressed(3, 1, Mode::Indices, Filter::None), "byteStride 1"),
            (compressed(4, 2, Mode::Triangles, Filter::None), "count 4"),
            (compressed(3, 12, Mode::Attributes, Filter::Octahedral), "Octahedral"),
            (compressed(3, 4, Mode::Attributes, Filter::Quaternion), "Quaternion"),
            (compressed(3, 2, Mode::Triangles, Filter::Exponential), "Exponential"),
        ] {
            let message = decode_view(&bytes, &c).unwrap_err();
            assert!(message.contains(expected), "{message}");
        }
    }
}
