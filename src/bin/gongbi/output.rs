//! The files `gongbi` writes: images in the format their extension names, and text, each
//! written whole or not at all ([`gongbi::files::write_atomically`]).

use std::path::Path;

/// An image file's format, from its extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// `.png`, or no extension: RGBA, straight alpha.
    Png,
    /// `.jpg` or `.jpeg`: RGB (the alpha of an opaque frame dropped).
    Jpeg,
}

/// The quality JPEGs are written at (the encoder's 1–100 scale).
const JPEG_QUALITY: u8 = 92;

/// The format `path` names, checked before anything is opened: `.png` (or none), `.jpg`,
/// `.jpeg` (any case); a transparent ground needs PNG.
pub fn format_of(path: &Path, transparent: bool) -> Result<Format, String> {
    let extension = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
    let format = match extension.as_deref() {
        None | Some("png") => Format::Png,
        Some("jpg" | "jpeg") => Format::Jpeg,
        Some(other) => {
            return Err(format!(
                "{}: cannot write .{other} images (formats: .png, .jpg, .jpeg)",
                path.display()
            ))
        }
    };
    if transparent && format == Format::Jpeg {
        return Err(format!(
            "{}: a JPEG has no alpha for the transparent background (write a .png)",
            path.display()
        ));
    }
    Ok(format)
}

/// Writes `image` to `path` in `format`, atomically.
pub fn write_image(path: &Path, image: &image::RgbaImage, format: Format) -> Result<(), String> {
    let what = match format {
        Format::Png => "PNG",
        Format::Jpeg => "JPEG",
    };
    gongbi::files::write_atomically(path, |writer| {
        let result = match format {
            Format::Png => image::ImageEncoder::write_image(
                image::codecs::png::PngEncoder::new(writer),
                image.as_raw(),
                image.width(),
                image.height(),
                image::ExtendedColorType::Rgba8,
            ),
            Format::Jpeg => {
                let rgb = image::DynamicImage::ImageRgba8(image.clone()).to_rgb8();
                let mut encoder =
                    image::codecs::jpeg::JpegEncoder::new_with_quality(writer, JPEG_QUALITY);
                encoder.encode_image(&rgb)
            }
        };
        result.map_err(std::io::Error::other)
    })
    .map_err(|e| format!("{}: cannot write {what}: {e}", path.display()))
}

/// Writes `text` to `path`, atomically; `what` names the file in an error.
pub fn write_text(path: &Path, text: &str, what: &str) -> Result<(), String> {
    gongbi::files::write_atomically(path, |writer| writer.write_all(text.as_bytes()))
        .map_err(|e| format!("{}: cannot write {what}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_extension_names_the_format_and_others_are_refused() {
        assert_eq!(format_of(Path::new("a.png"), true), Ok(Format::Png));
        assert_eq!(format_of(Path::new("a"), false), Ok(Format::Png));
        assert_eq!(format_of(Path::new("a.JPG"), false), Ok(Format::Jpeg));
        assert_eq!(format_of(Path::new("a.jpeg"), false), Ok(Format::Jpeg));
        let bmp = format_of(Path::new("a.bmp"), false).unwrap_err();
        assert!(bmp.contains("cannot write .bmp"), "{bmp}");
        let alpha = format_of(Path::new("a.jpg"), true).unwrap_err();
        assert!(alpha.contains("transparent"), "{alpha}");
    }
}
