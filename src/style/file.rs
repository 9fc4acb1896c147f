//! Style files: a [`Style`] in TOML, where every key is optional.
//!
//! A file may name the preset it starts from with a top-level `preset = "paper"` (default
//! `"gongbi"`); every key it leaves out takes that preset's value, so a file holding only
//! `lines.crease.width = 2.0` is a whole style. Tables merge key by key; any other value —
//! arrays such as `steps.levels` included — replaces the preset's whole. Colours are `"#RRGGBB"`
//! sRGB hex strings. `assets/styles/gongbi.toml` spells out every key with its unit, range and
//! default.
//!
//! Unknown keys, values of the wrong type and values out of range ([`Style::validate`]) are
//! errors ([`Error::Style`]) naming the file, the line and column where the file holds the
//! key, and the key as a dotted path (`lines.crease.width`).

use std::ops::Range;
use std::path::Path;

use serde::Deserialize;
use toml::de::{DeTable, DeValue};

use crate::error::{Error, Result};
use crate::style::{Style, PRESETS};

/// The top-level key naming the preset a style file starts from.
pub const PRESET_KEY: &str = "preset";

/// The preset a style file without [`PRESET_KEY`] starts from.
pub const DEFAULT_PRESET: &str = "gongbi";

impl Style {
    /// Reads a style file: TOML, with every key optional (see the [module](crate::style::file)
    /// docs). `path` only names the file in errors. The style is validated.
    pub fn from_toml(text: &str, path: &Path) -> Result<Style> {
        let fail = |span: Option<Range<usize>>, key: Option<String>, reason: &str| Error::Style {
            path: path.into(),
            position: span.map(|s| position(text, s.start)),
            key,
            reason: one_line(reason),
        };
        let mut user = DeTable::parse(text).map_err(|e| fail(e.span(), None, e.message()))?;
        let preset = match user.get_mut().remove(PRESET_KEY) {
            None => DEFAULT_PRESET,
            Some(value) => {
                let name = value.get_ref().as_str();
                match PRESETS.iter().find(|p| Some(**p) == name) {
                    Some(preset) => preset,
                    None => {
                        let reason = format!(
                            "{} is not a preset (presets: {})",
                            describe(value.get_ref()),
                            PRESETS.join(", ")
                        );
                        return Err(fail(Some(value.span()), Some(PRESET_KEY.into()), &reason));
                    }
                }
            }
        };
        let base_text = Style::preset(preset)?.to_toml()?;
        let mut merged = DeTable::parse(&base_text).map_err(|e| {
            Error::invalid("style", format!("the {preset} preset's TOML: {}", e.message()))
        })?;
        let user = user.into_inner();
        merge(merged.get_mut(), user.clone(), &["materials"]);

        let style = Style::deserialize(toml::de::Deserializer::from(merged)).map_err(|e| {
            // The span is the user's wherever the error is (the preset's own values are
            // valid); only a span found in the user's file is reported as a position.
            let key = e.span().and_then(|s| key_at(&user, s.start));
            let span = key.as_ref().and(e.span());
            fail(span, key, e.message())
        })?;
        style.validate().map_err(|e| match e {
            Error::Invalid { what, reason } => Error::Style {
                path: path.into(),
                position: span_of(&user, &what).map(|s| position(text, s.start)),
                key: Some(what),
                reason,
            },
            other => other,
        })?;
        Ok(style)
    }

    /// Reads and checks the style file at `path` (see [`Style::from_toml`]).
    pub fn load(path: &Path) -> Result<Style> {
        let limit = crate::scene::files::LoadLimits::default().max_image_bytes;
        let text =
            crate::scene::files::read_regular_text(path, limit, crate::scene::files::IMAGE_LIMIT)
                .map_err(|e| Error::asset(path, format!("cannot read style file: {e}")))?;
        Style::from_toml(&text, path)
    }

    /// The style as TOML, every key spelled out (a style file that needs no `preset` key).
    /// Colours are rounded to `#RRGGBB`; the presets' colours are exact in it.
    pub fn to_toml(&self) -> Result<String> {
        toml::to_string(self).map_err(|e| Error::invalid("style", one_line(&e.to_string())))
    }

    /// What `--style` names: a preset (see [`PRESETS`]) or a style file (a path ending in
    /// `.toml`, or any existing file).
    pub fn from_preset_or_file(name: &str) -> Result<Style> {
        if PRESETS.contains(&name) {
            return Style::preset(name);
        }
        let path = Path::new(name);
        if path.extension().is_some_and(|e| e == "toml") || path.is_file() {
            return Style::load(path);
        }
        Err(Error::invalid(
            "style",
            format!(
                "unknown preset {name:?} (presets: {}; or a style file FILE.toml)",
                PRESETS.join(", ")
            ),
        ))
    }
}

/// Merges `user` into `base`: tables key by key, anything else replacing the base's value, and
/// so do the tables named in `whole` (a file's `[materials]` are for its model: they replace
/// the preset's, which are for the built-in scene).
fn merge<'a>(base: &mut DeTable<'a>, user: DeTable<'a>, whole: &[&str]) {
    for (key, value) in user {
        let replaced = whole.contains(&key.get_ref().as_ref());
        if !replaced && matches!(value.get_ref(), DeValue::Table(_)) {
            if let Some(existing) = base.get_mut(key.get_ref().as_ref()) {
                if let DeValue::Table(base_table) = existing.get_mut() {
                    if let DeValue::Table(user_table) = value.into_inner() {
                        merge(base_table, user_table, &[]);
                    }
                    continue;
                }
            }
        }
        // Remove first so that the user's key, with its span, is the one kept.
        base.remove(key.get_ref().as_ref());
        base.insert(key, value);
    }
}

/// The dotted path of the deepest key in `table` whose key or value holds byte `offset`.
fn key_at(table: &DeTable<'_>, offset: usize) -> Option<String> {
    for (key, value) in table {
        let name = quote_key(key.get_ref().as_ref());
        let name = name.as_str();
        if let DeValue::Table(inner) = value.get_ref() {
            if let Some(path) = key_at(inner, offset) {
                return Some(format!("{name}.{path}"));
            }
        }
        if key.span().contains(&offset) || value.span().contains(&offset) {
            return Some(name.to_owned());
        }
    }
    None
}

/// A key as a part of a dotted path: bare when TOML allows (`A-Za-z0-9_-`), else quoted.
pub fn quote_key(name: &str) -> String {
    let bare = !name.is_empty()
        && name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-');
    if bare {
        name.to_owned()
    } else {
        format!("{name:?}")
    }
}

/// The parts of a dotted path, with quoted parts (`materials."lotus bud".k_a`) unquoted.
fn split_key(key: &str) -> Vec<String> {
    let mut parts = Vec::new();
    let mut rest = key;
    while !rest.is_empty() {
        if let Some(quoted) = rest.strip_prefix('"') {
            let end = quoted.find('"').unwrap_or(quoted.len());
            parts.push(quoted[..end].to_owned());
            rest = quoted.get(end + 1..).unwrap_or("");
            // What follows a quoted part up to the next dot (an index such as `[1]`).
            let next = rest.find('.').unwrap_or(rest.len());
            if let Some(last) = parts.last_mut() {
                last.push_str(&rest[..next]);
            }
            rest = rest.get(next + 1..).unwrap_or("");
        } else {
            let end = rest.find('.').unwrap_or(rest.len());
            parts.push(rest[..end].to_owned());
            rest = rest.get(end + 1..).unwrap_or("");
        }
    }
    parts
}

/// The span of the value at dotted path `key` in `table` (a part may index an array of
/// tables: `lights.directional[1].intensity`, and be quoted: `materials."lotus bud".k_a`), or
/// of the nearest enclosing value the file holds that is not a table.
fn span_of(table: &DeTable<'_>, key: &str) -> Option<Range<usize>> {
    let mut table = table;
    let parts = split_key(key);
    let mut parts = parts.iter().map(String::as_str).peekable();
    while let Some(part) = parts.next() {
        let (name, index) = match part.strip_suffix(']').and_then(|p| p.split_once('[')) {
            Some((name, index)) => (name, index.parse::<usize>().ok()),
            None => (part, None),
        };
        let mut value = table.get(name)?;
        if let (DeValue::Array(array), Some(i)) = (value.get_ref(), index) {
            value = array.get(i).unwrap_or(value);
        }
        match value.get_ref() {
            DeValue::Table(inner) if parts.peek().is_some() => table = inner,
            _ => return Some(value.span()),
        }
    }
    None
}

/// The 1-based line and column (in characters) of byte `offset` in `text`.
fn position(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// A message on one line.
fn one_line(message: &str) -> String {
    let lines: Vec<_> = message.lines().map(str::trim).filter(|l| !l.is_empty()).collect();
    lines.join("; ")
}

/// A TOML value, shortly, for an error message.
fn describe(value: &DeValue<'_>) -> String {
    match value.as_str() {
        Some(s) => format!("{s:?}"),
        None => format!("a {}", value.type_str()),
    }
}

/// Colours in style files: `"#RRGGBB"`, sRGB hex (case-insensitive), as `[f32; 3]` in [0, 1].
pub mod hex_color {
    use serde::de::Visitor;
    use serde::{Deserializer, Serializer};

    /// `color` as `"#RRGGBB"`, each channel clamped to [0, 1] and rounded to 8 bits.
    pub fn to_hex(color: [f32; 3]) -> String {
        let [r, g, b] = color.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8);
        format!("#{r:02X}{g:02X}{b:02X}")
    }

    /// `"#RRGGBB"` as a colour; `None` for anything else.
    pub fn parse(text: &str) -> Option<[f32; 3]> {
        let hex = text.strip_prefix('#')?;
        if hex.len() != 6 || !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
            return None;
        }
        u32::from_str_radix(hex, 16).ok().map(crate::style::srgb_hex)
    }

    /// Serde's `serialize_with`.
    pub fn serialize<S: Serializer>(color: &[f32; 3], serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&to_hex(*color))
    }

    /// Serde's `deserialize_with`.
    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<[f32; 3], D::Error> {
        struct Hex;
        impl Visitor<'_> for Hex {
            type Value = [f32; 3];
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an sRGB colour \"#RRGGBB\"")
            }
            fn visit_str<E: serde::de::Error>(self, text: &str) -> Result<[f32; 3], E> {
                parse(text).ok_or_else(|| {
                    E::custom(format!("{text:?} is not a colour (expected \"#RRGGBB\", sRGB hex)"))
                })
            }
        }
        deserializer.deserialize_str(Hex)
    }
}

/// Optional colours in style files, as [`hex_color`].
pub mod hex_color_option {
    use serde::{Deserializer, Serializer};

    /// Serde's `serialize_with` (only called for `Some`: the field skips `None`).
    pub fn serialize<S: Serializer>(
        color: &Option<[f32; 3]>,
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        match color {
            Some(color) => super::hex_color::serialize(color, serializer),
            None => serializer.serialize_none(),
        }
    }

    /// Serde's `deserialize_with`: a present key is a colour.
    pub fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Option<[f32; 3]>, D::Error> {
        super::hex_color::deserialize(deserializer).map(Some)
    }
}

/// `materials` (a table of `[materials."NAME"]` tables) and `ambient_overrides` (a table of
/// `material name = value`) in style files: a table by name, held as its entries sorted by name.
pub mod sorted_table {
    use std::collections::BTreeMap;

    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Serde's `serialize_with`.
    pub fn serialize<S: Serializer, V: Serialize>(
        entries: &[(String, V)],
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        serializer.collect_map(entries.iter().map(|(name, value)| (name, value)))
    }

    /// Serde's `deserialize_with`: the entries sorted by name.
    pub fn deserialize<'de, D: Deserializer<'de>, V: Deserialize<'de>>(
        deserializer: D,
    ) -> Result<Vec<(String, V)>, D::Error> {
        Ok(BTreeMap::<String, V>::deserialize(deserializer)?.into_iter().collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::style::StepInput;

    fn parse(text: &str) -> Result<Style> {
        Style::from_toml(text, Path::new("my.toml"))
    }

    fn error(text: &str) -> String {
        let message = parse(text).unwrap_err().to_string();
        assert_eq!(message.lines().count(), 1, "{message}");
        message
    }

    #[test]
    fn each_preset_round_trips_through_toml() {
        for name in PRESETS {
            let preset = Style::preset(name).unwrap();
            let text = preset.to_toml().unwrap();
            assert_eq!(parse(&text).unwrap(), preset, "{name}:\n{text}");
            // And through plain serde, without the preset merge.
            assert_eq!(toml::from_str::<Style>(&text).unwrap(), preset, "{name}");
        }
    }

    #[test]
    fn missing_keys_take_the_named_presets_values() {
        assert_eq!(parse("").unwrap(), Style::gongbi());
        assert_eq!(parse("preset = \"paper\"").unwrap(), Style::paper());
        let style = parse("preset = \"paper\"\n[lines.crease]\nwidth = 2\n").unwrap();
        let mut expected = Style::paper();
        expected.lines.crease.width = 2.0;
        assert_eq!(style, expected);
        let style = parse("lines.silhouette.ink = \"#ff0000\"\ncurvature_strength = 0.5").unwrap();
        assert_eq!(style.lines.silhouette.ink, [1.0, 0.0, 0.0]);
        assert_eq!(style.lines.crease, Style::gongbi().lines.crease);
        assert_eq!(style.curvature_strength, 0.5);
        assert_eq!(style.step_input, StepInput::Lit);
        let style = parse("[ambient_overrides]\nleaf = 0.4\n\"lotus bud\" = 1").unwrap();
        let expected = vec![("leaf".to_string(), 0.4), ("lotus bud".to_string(), 1.0)];
        assert_eq!(style.ambient_overrides, expected);
    }

    #[test]
    fn errors_name_the_file_the_position_the_key_and_the_range() {
        let message = error("[lines.crease]\nwidth = 7.5\n");
        assert!(
            message.starts_with("my.toml:2:9: lines.crease.width: 7.5 (allowed: 0 <"),
            "{message}"
        );
        let message = error("curvature_strength = 0.2\n[lines.crease]\nwidht = 1.0\n");
        assert!(
            message.starts_with("my.toml:3:1: lines.crease.widht: unknown field `widht`"),
            "{message}"
        );
        let message = error("colour = 1\n");
        assert!(message.starts_with("my.toml:1:1: colour: unknown field `colour`"), "{message}");
        let message = error("paper_color = [1, 0, 0]\n");
        assert!(message.starts_with("my.toml:1:15: paper_color: invalid type"), "{message}");
        assert!(message.contains("#RRGGBB"), "{message}");
        let message = error("[lines.material]\nink = \"#12345\"\n");
        assert!(
            message.starts_with("my.toml:2:7: lines.material.ink: \"#12345\" is not a colour"),
            "{message}"
        );
        let message = error("step_input = \"shiny\"\n");
        assert!(
            message.starts_with("my.toml:1:14: step_input: unknown variant `shiny`"),
            "{message}"
        );
        let message = error("curvature_strength = \"a lot\"\n");
        assert!(
            message.starts_with("my.toml:1:22: curvature_strength: invalid type: string"),
            "{message}"
        );
        let message = error("preset = \"oil\"\n");
        assert!(
            message.starts_with(
                "my.toml:1:10: preset: \"oil\" is not a preset (presets: gongbi, paper)"
            ),
            "{message}"
        );
        let message = error("[ambient_overrides]\nleaf = 1.5\n");
        assert!(
            message.starts_with("my.toml:2:8: ambient_overrides.leaf: 1.5 (allowed: 0 to 1)"),
            "{message}"
        );
        // A consistency error on a key the file does not hold: no position.
        let message = error("steps.levels = [0.5, 1.0]\n");
        assert!(
            message.starts_with("my.toml: steps.thresholds: 4 thresholds for 2 levels"),
            "{message}"
        );
        // Syntax errors keep toml's position.
        let message = error("curvature_strength = 0.2\nlines = [\n");
        assert!(message.starts_with("my.toml:2:"), "{message}");
        let message = error("a = = 1");
        assert!(message.starts_with("my.toml:1:5: "), "{message}");
    }

    #[test]
    fn a_light_rig_takes_its_defaults_round_trips_and_names_bad_keys() {
        use crate::style::{LightSpace, StyleLight, StyleLights, StylePointLight};
        assert_eq!(parse("").unwrap().lights, None);
        // A partial rig: the rest from the rig's defaults.
        let style = parse("[lights.ambient]\nintensity = 0.3\n").unwrap();
        let rig = style.lights.clone().unwrap();
        assert_eq!(rig.ambient.intensity, 0.3);
        assert_eq!(
            (rig.space, &rig.directional[..]),
            (LightSpace::View, &[StyleLight::default()][..])
        );
        // A file's list of lights replaces the default one; each light fills in its own keys.
        let text = "[lights]\nspace = \"world\"\n[[lights.directional]]\ndirection = [0, 1, 0]\n\
                    color = \"#FF8000\"\n[[lights.directional]]\nintensity = 1.5\n";
        let rig = parse(text).unwrap().lights.unwrap();
        let expected = StyleLights {
            space: LightSpace::World,
            directional: vec![
                StyleLight {
                    direction: [0.0, 1.0, 0.0],
                    color: [1.0, 128.0 / 255.0, 0.0],
                    ..StyleLight::default()
                },
                StyleLight { intensity: 1.5, ..StyleLight::default() },
            ],
            ..StyleLights::default()
        };
        assert_eq!(rig, expected);
        let style = crate::Style { lights: Some(expected), ..crate::Style::paper() };
        let text = style.to_toml().unwrap();
        assert_eq!(parse(&text).unwrap(), style, "{text}");
        let none = "[lights]\ndirectional = []\n";
        assert!(parse(none).unwrap().lights.unwrap().directional.is_empty());
        let point = "[[lights.point]]\nposition = [1, 2, 3]\n";
        let rig = parse(point).unwrap().lights.unwrap();
        let expected = StylePointLight { position: [1.0, 2.0, 3.0], ..Default::default() };
        assert_eq!((rig.point, rig.directional.len()), (vec![expected], 1));
        let message = error("[[lights.point]]\nposition = [1, nan, 3]\n");
        assert!(message.starts_with("my.toml:2:12: lights.point[0].position"), "{message}");

        let message = error("[[lights.directional]]\n[[lights.directional]]\nintensity = -1\n");
        assert!(
            message.starts_with("my.toml:3:13: lights.directional[1].intensity: -1 (must be"),
            "{message}"
        );
        let message = error("[[lights.directional]]\ndirection = [0, 0, 0]\n");
        assert!(message.starts_with("my.toml:2:13: lights.directional[0].direction"), "{message}");
        let message = error("lights.space = \"camera\"\n");
        assert!(message.contains("lights.space: unknown variant `camera`"), "{message}");
        let five = "[[lights.directional]]\n".repeat(5);
        let message = error(&five);
        assert!(message.contains("lights.directional: 5 lights (at most 4)"), "{message}");
    }

    #[test]
    fn broken_bytes_and_missing_files_are_errors() {
        let message = Style::load(Path::new("/nonexistent/style.toml")).unwrap_err().to_string();
        assert!(
            message.starts_with("/nonexistent/style.toml: cannot read style file"),
            "{message}"
        );
        for text in [
            "\u{0}\u{1}",
            "[[lines]]\n",
            "lines = 3",
            "steps = { levels = [\"x\"] }",
            "[a.b.c]\nd = {",
        ] {
            error(text);
        }
        assert!(Style::from_preset_or_file("oil")
            .unwrap_err()
            .to_string()
            .contains("unknown preset"));
        assert_eq!(Style::from_preset_or_file("paper").unwrap(), Style::paper());
    }

    #[test]
    fn the_shipped_style_files_are_the_presets_with_every_key_spelled_out() {
        for name in PRESETS {
            let path =
                Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("assets/styles/{name}.toml"));
            let text = std::fs::read_to_string(&path).unwrap();
            let preset = Style::preset(name).unwrap();
            assert_eq!(Style::from_toml(&text, &path).unwrap(), preset, "{name}.toml");
            let mut shipped: toml::Table = toml::from_str(&text).unwrap();
            let named = shipped.remove(PRESET_KEY);
            assert_eq!(named.as_ref().and_then(|v| v.as_str()), Some(*name), "{name}.toml");
            let full: toml::Table = toml::from_str(&preset.to_toml().unwrap()).unwrap();
            assert_eq!(shipped, full, "{name}.toml must hold every key, with the preset's value");
        }
    }

    #[test]
    fn every_shipped_style_file_reads() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/styles");
        let mut read = Vec::new();
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                let style = Style::load(&path).unwrap_or_else(|e| panic!("{e}"));
                read.push((path.file_stem().unwrap().to_string_lossy().into_owned(), style));
            }
        }
        let rig = read.iter().find(|(name, _)| name == "side-light").map(|(_, s)| &s.lights);
        assert!(matches!(rig, Some(Some(r)) if r.directional.len() == 2), "{read:?}");
        assert!(read.len() >= 4, "{read:?}");
    }

    /// Mutations of the shipped style files (bytes dropped, repeated or replaced by TOML and
    /// style pieces) read as a style or as one line naming the file: never a panic.
    #[test]
    fn mutated_style_files_are_a_style_or_one_line() {
        const PIECES: &[&str] = &[
            "[lights]\n",
            "[[lights.directional]]\n",
            "[[lights.point]]\n",
            "direction = [0, 0, 0]\n",
            "position = [1e39, 0, 0]\n",
            "intensity = nan\n",
            "[x]\n",
            "[",
            "]",
            "\"",
            "=",
            ".",
            "#FFFFFF",
            "-1",
            "inf",
            "\n",
            "[[lines]]\n",
            "directional[0]",
            "é",
        ];
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/styles");
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state as usize
        };
        let (mut styles, mut errors) = (0, 0);
        for name in ["gongbi", "side-light", "object-lines"] {
            let text = std::fs::read_to_string(dir.join(format!("{name}.toml"))).unwrap();
            for _ in 0..400 {
                let mut bytes = text.clone().into_bytes();
                for _ in 0..1 + next() % 4 {
                    let at = next() % (bytes.len() + 1);
                    let end = (at + next() % 24).min(bytes.len());
                    match next() % 3 {
                        0 => drop(bytes.drain(at..end)),
                        1 => {
                            let copy = bytes[at..end].to_vec();
                            bytes.splice(at..at, copy);
                        }
                        _ => {
                            let piece = PIECES[next() % PIECES.len()].as_bytes();
                            bytes.splice(at..end, piece.iter().copied());
                        }
                    }
                }
                let text = String::from_utf8_lossy(&bytes);
                match Style::from_toml(&text, Path::new("m.toml")) {
                    Ok(style) => {
                        style.validate().unwrap();
                        styles += 1;
                    }
                    Err(e) => {
                        let message = e.to_string();
                        assert_eq!(message.lines().count(), 1, "{message}\n{text}");
                        assert!(message.starts_with("m.toml"), "{message}");
                        errors += 1;
                    }
                }
            }
        }
        // Both outcomes are exercised.
        assert!(styles > 50 && errors > 50, "{styles} styles, {errors} errors");
    }

    #[test]
    fn hex_colours_are_exact_on_8_bits() {
        for rgb in [0x000000, 0xFFFFFF, 0xECE2CC, 0x291F1A, 0x0080FF] {
            let color = crate::style::srgb_hex(rgb);
            let hex = hex_color::to_hex(color);
            assert_eq!(hex, format!("#{rgb:06X}"));
            assert_eq!(hex_color::parse(&hex.to_lowercase()), Some(color));
        }
        for bad in ["ECE2CC", "#ECE2C", "#ECE2CCAA", "#GGGGGG", "#+1+2+3"] {
            assert_eq!(hex_color::parse(bad), None, "{bad}");
        }
    }
}
