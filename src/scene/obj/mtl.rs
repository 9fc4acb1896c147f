//! The OBJ loader's material libraries: each `mtllib` read and checked line by line before
//! `tobj` parses it ([`scan_mtl`]), its textures loaded once each ([`TextureCache`]), and a
//! `tobj` material converted to a scene [`Material`].

use super::*;

/// The `tobj` material loader: reads the MTL file(s) an `mtllib` line names (relative to the
/// OBJ's folder `dir`). A name that is not a file but contains spaces is read as several names
/// (`mtllib a.mtl b.mtl` is legal OBJ). Missing files are warnings; malformed ones are errors,
/// kept in `state` because `tobj` would drop them.
pub(super) fn load_mtl_libraries(
    dir: &Path,
    name: &Path,
    (read, limits): (&ReadFile, &LoadLimits),
    state: &mut MtlState,
) -> tobj::MTLLoadResult {
    let written = name.to_string_lossy().replace('\\', "/");
    // A library that cannot be read is a warning (its materials fall back); one refused (not
    // a regular file, over the limit) is an error.
    let refused = std::cell::RefCell::new(None);
    let attempt = |file: &str| {
        let path = clean(&dir.join(file));
        match read(&path, limits.max_model_bytes, MODEL_LIMIT) {
            Ok(bytes) => Some(bytes),
            Err(ReadError::Refused(reason)) => {
                refused.borrow_mut().get_or_insert(Error::asset(&path, reason));
                None
            }
            Err(ReadError::Unreadable(_)) => None,
        }
    };
    let mut files = Vec::new();
    if let Some(bytes) = attempt(&written) {
        files.push((written.clone(), bytes));
    } else if written.split_whitespace().count() > 1 {
        for part in written.split_whitespace() {
            match attempt(part) {
                Some(bytes) => files.push((part.to_owned(), bytes)),
                None => state.warnings.push(missing_mtl(&clean(&dir.join(part)))),
            }
        }
    } else {
        state.warnings.push(missing_mtl(&clean(&dir.join(&written))));
    }
    if let Some(error) = refused.into_inner() {
        state.error.get_or_insert(error);
        return Err(tobj::LoadError::OpenFileFailed);
    }
    if files.is_empty() {
        return Err(tobj::LoadError::OpenFileFailed);
    }
    let mut materials = Vec::new();
    let mut names = HashMap::new();
    for (file, bytes) in files {
        let path = clean(&dir.join(&file));
        let asset = |line, reason| Error::Asset { path: path.clone(), line, reason };
        let text = match scan_mtl(&bytes, &path, &mut state.warnings) {
            Ok(text) => text,
            Err((line, reason)) => {
                state.error.get_or_insert(asset(line, reason));
                continue;
            }
        };
        match tobj::load_mtl_buf(&mut text.as_bytes()) {
            Ok((mats, map)) => {
                let offset = materials.len();
                state.sources.extend(std::iter::repeat(path.clone()).take(mats.len()));
                materials.extend(mats);
                names.extend(map.into_iter().map(|(k, i)| (k, i + offset)));
            }
            Err(e) => {
                state.error.get_or_insert(asset(None, format!("cannot parse: {e}")));
            }
        }
    }
    Ok((materials, names.into_iter().collect()))
}

pub(super) fn missing_mtl(path: &Path) -> String {
    format!(
        "{}: material library not found; its materials fall back to the default",
        path.display()
    )
}

/// A path with `.` components removed (so in-memory names read `a/b.mtl`, not `a/./b.mtl`).
pub(super) fn clean(path: &Path) -> PathBuf {
    path.components().filter(|c| !matches!(c, Component::CurDir)).collect()
}

/// Checks an MTL file and returns the text handed to `tobj`: colours with one value expanded
/// to three (`Kd 0.5`, legal MTL, would make `tobj` panic), lines `gongbi` does not use dropped
/// when `tobj` could not parse them. An error is (line, reason).
pub(super) fn scan_mtl(
    bytes: &[u8],
    path: &Path,
    warnings: &mut Vec<String>,
) -> std::result::Result<String, (Option<usize>, String)> {
    let (bytes, utf16) = decode_text(bytes);
    if let Some(order) = utf16 {
        warnings.push(format!(
            "{}: UTF-16 text ({order}, with a byte-order mark), decoded",
            path.display()
        ));
    }
    if bytes.contains(&0) {
        return Err((None, "binary data (a NUL byte), not an MTL text file".into()));
    }
    let source = String::from_utf8_lossy(&bytes);
    let mut text = String::with_capacity(source.len() + 16);
    // Inside a material without a name: its statements are dropped.
    let mut unnamed = false;
    for (number, line) in source.lines().enumerate() {
        let number = number + 1;
        let mut words = line.split_whitespace();
        let keyword = words.next().unwrap_or("");
        let rest = line.trim_start().get(keyword.len()..).unwrap_or("").trim();
        if keyword == "newmtl" {
            unnamed = rest.is_empty();
            if unnamed {
                warnings.push(format!(
                    "{}:{number}: newmtl without a name; its faces take the default material",
                    path.display()
                ));
            }
        }
        if unnamed {
            text.push('\n');
            continue;
        }
        match keyword {
            "Ka" | "Kd" | "Ks" | "Ke" => {
                let first = words.clone().next().unwrap_or("");
                if first == "spectral" || first == "xyz" {
                    warnings.push(format!(
                        "{}:{number}: {keyword} {first} is not supported; ignored",
                        path.display()
                    ));
                } else {
                    let values: Vec<f32> = words.map_while(|w| w.parse().ok()).collect();
                    let rgb = match values[..] {
                        [g] => Some([g; 3]),
                        [r, g, b, ..] => Some([r, g, b]),
                        _ => None,
                    };
                    match rgb.filter(|c| c.iter().all(|x| x.is_finite())) {
                        Some([r, g, b]) => text.push_str(&format!("{keyword} {r} {g} {b}")),
                        // Only Ka and Kd matter to gongbi; a broken Ks or Ke is dropped.
                        None if keyword == "Ka" || keyword == "Kd" => {
                            return Err((
                                Some(number),
                                format!("malformed {keyword}: expected 1 or 3 finite numbers"),
                            ))
                        }
                        None => {}
                    }
                }
            }
            "Ns" | "Ni" | "d" => {
                if words.next().is_some_and(|w| w.parse::<f32>().is_ok()) {
                    text.push_str(line);
                }
            }
            "illum" => {
                if words.next().is_some_and(|w| w.parse::<u8>().is_ok()) {
                    text.push_str(line);
                }
            }
            "newmtl" => {
                text.push_str("newmtl ");
                text.push_str(rest);
            }
            "map_Ka" | "map_Kd" | "map_Ks" | "map_Ns" | "map_ns" | "map_NS" | "map_d"
            | "map_Bump" | "map_bump" | "bump" => {
                if rest.is_empty() {
                    if keyword == "map_Ka" || keyword == "map_Kd" {
                        warnings.push(format!(
                            "{}:{number}: {keyword} without a file name; ignored",
                            path.display()
                        ));
                    }
                } else {
                    text.push_str(keyword);
                    text.push(' ');
                    text.push_str(rest);
                }
            }
            _ => text.push_str(line),
        }
        text.push('\n');
    }
    Ok(text)
}

/// The file name in a texture statement's arguments, after any options (`-s 1 1 1`, `-bm 0.5`,
/// `-clamp on` ...), with `\` read as `/`. The name may contain spaces.
pub(super) fn texture_file_name(arguments: &str) -> String {
    let mut rest = arguments.trim();
    while rest.starts_with('-') {
        let (option, after) = rest.split_once(char::is_whitespace).unwrap_or((rest, ""));
        rest = after.trim_start();
        let (min, max) = match option {
            "-o" | "-s" | "-t" => (1, 3),
            "-mm" => (2, 2),
            "-blendu" | "-blendv" | "-bm" | "-boost" | "-cc" | "-clamp" | "-imfchan"
            | "-texres" | "-type" => (1, 1),
            _ => (0, 0),
        };
        for taken in 0..max {
            let (word, after) = rest.split_once(char::is_whitespace).unwrap_or((rest, ""));
            // Optional numeric arguments (the v and w of -s u v w) stop at the first word that
            // is not a number: the file name.
            if word.is_empty() || (taken >= min && word.parse::<f32>().is_err()) {
                break;
            }
            rest = after.trim_start();
        }
    }
    rest.replace('\\', "/")
}

/// Textures by resolved path, so one file used by several materials is loaded (and warned
/// about) once.
pub(super) struct TextureCache {
    by_path: HashMap<PathBuf, Option<usize>>,
    limits: LoadLimits,
}

impl TextureCache {
    /// An empty cache whose textures are held to `limits`.
    pub(super) fn new(limits: LoadLimits) -> Self {
        TextureCache { by_path: HashMap::new(), limits }
    }

    /// The texture for `map` (a `map_Kd`/`map_Ka` argument) relative to `dir`, loading it on
    /// first use; `None` (with a warning) when it cannot be used.
    fn get(
        &mut self,
        map: &str,
        dir: &Path,
        read: &ReadFile,
        textures: &mut Vec<Texture>,
        report: &mut LoadReport,
        material: &str,
    ) -> Option<usize> {
        let path = clean(&dir.join(texture_file_name(map)));
        if let Some(&known) = self.by_path.get(&path) {
            return known;
        }
        let limits = self.limits;
        let read = read(&path, limits.max_image_bytes, IMAGE_LIMIT).map_err(String::from);
        let loaded =
            read.and_then(|bytes| decode_texture(&bytes, path.display().to_string(), &limits));
        let index = match loaded {
            Ok(texture) => {
                textures.push(texture);
                Some(textures.len() - 1)
            }
            Err(reason) => {
                report.warn(format!(
                    "{}: texture of material {material} cannot be used ({reason}); the material \
                     is used without it",
                    path.display()
                ));
                None
            }
        };
        self.by_path.insert(path, index);
        index
    }
}

/// Decodes an image file's bytes into a [`Texture`] named `name`, within the pixel limit of
/// `limits` (read from the header, before anything is decoded); why not, in one line.
pub(crate) fn decode_texture(
    bytes: &[u8],
    name: String,
    limits: &LoadLimits,
) -> std::result::Result<Texture, String> {
    let reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| e.to_string())?;
    let (w, h) = reader.into_dimensions().map_err(|e| e.to_string())?;
    let pixels = u64::from(w) * u64::from(h);
    if pixels > limits.max_texture_pixels {
        return Err(format!(
            "{w}x{h} pixels, over the limit of {} (raise it with --max-texture-pixels, or \
             LoadLimits::max_texture_pixels)",
            limits.max_texture_pixels
        ));
    }
    let image = image::load_from_memory(bytes).map_err(|e| e.to_string())?.to_rgba8();
    let (width, height) = image.dimensions();
    if width == 0 || height == 0 {
        return Err("the image is empty".to_owned());
    }
    Ok(Texture { name, width, height, rgba8: image.into_raw(), filter: Filter::Linear })
}

/// A `tobj` material as a gongbi [`Material`] (SPEC §3), loading its textures relative to
/// `dir` (the MTL file's folder).
pub(super) fn convert_material(
    m: &tobj::Material,
    dir: &Path,
    read: &ReadFile,
    cache: &mut TextureCache,
    textures: &mut Vec<Texture>,
    report: &mut LoadReport,
) -> Material {
    let defaults = Material::default();
    let diffuse = m.diffuse.map_or(defaults.diffuse, |kd| kd.map(|c| c.clamp(0.0, 1.0)));
    let ambient_factor = match m.ambient {
        Some(ka) if ka.iter().any(|&c| c != 0.0) => ((ka[0] + ka[1] + ka[2]) / 3.0).clamp(0.0, 1.0),
        _ => 1.0,
    };
    let mut texture = |map: &Option<String>| {
        map.as_deref().and_then(|map| cache.get(map, dir, read, textures, report, &m.name))
    };
    Material {
        name: m.name.clone(),
        diffuse,
        diffuse_texture: texture(&m.diffuse_texture),
        ambient_factor,
        ambient_texture: texture(&m.ambient_texture),
        painted: true,
    }
}
