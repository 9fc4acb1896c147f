//! `gongbi gallery`: the README's pictures, rendered by the project rather than by hand.

use std::path::{Path, PathBuf};

use gongbi::style::{LineMethod, PRESETS};
use gongbi::{Style, View};

#[derive(clap::Args)]
pub struct GalleryArgs {
    /// The folder to write into (created if missing).
    #[arg(default_value = "docs/gallery")]
    dir: PathBuf,
    /// Also render this model (OBJ or glTF) in the gongbi preset, as model-NAME.png. May be
    /// repeated.
    #[arg(long)]
    model: Vec<PathBuf>,
    /// Turn the camera that frames each model by this many degrees about the up axis (as a
    /// turntable frame would), to face the model's better side.
    #[arg(long, default_value_t = 0.0)]
    turn: f32,
    /// Width of each picture, and of each tile of the contact sheet, in pixels.
    #[arg(long, default_value_t = 640)]
    width: u32,
    /// Height of each picture and tile, in pixels.
    #[arg(long, default_value_t = 360)]
    height: u32,
}

/// The example light rig, as shipped.
const SIDE_LIGHT: &str = include_str!("../../../assets/styles/side-light.toml");

/// The example per-material style, as shipped.
const LOTUS_MATERIALS: &str = include_str!("../../../assets/styles/lotus-materials.toml");

/// Writes, into `args.dir`: `default-<preset>.png`, the built-in scene in each preset;
/// `default-side-light.png`, the gongbi preset lit by `assets/styles/side-light.toml`'s rig;
/// `default-materials.png`, the per-material styles of `assets/styles/lotus-materials.toml`;
/// `default-transparent.png`, the gongbi preset on a transparent ground;
/// `default-ortho.png`, the gongbi preset in parallel projection;
/// `default-ink.svg`, the vector ink of the gongbi preset's frame, tapered (`lines.taper` 24);
/// `views.png`, a contact sheet of every view in [`View::ALL`]'s order, row by row, as square
/// as the count allows (3 × 3 for 9 views), without labels, spare cells the ground colour;
/// `lines-screen.png` and `lines-object.png`, the lines view of each line method at 1080 p,
/// a crop of the vase's neck doubled to the picture size; and `model-<name>.png` for each
/// `--model`, its framing camera turned by `--turn`.
pub fn run(args: &GalleryArgs) -> Result<(), String> {
    let (w, h) = (args.width, args.height);
    std::fs::create_dir_all(&args.dir)
        .map_err(|e| format!("{}: cannot create the folder: {e}", args.dir.display()))?;
    let (scene, _) = crate::load_scene(None)?;
    // Each picture frames the model as its style says (`gongbi render` would).
    let camera = crate::camera(None, (&scene, &[]), w, h, &Style::gongbi().framing)?;
    let ctx = crate::context()?;
    let validation = ctx.validation();
    {
        let mut renderer = crate::renderer(&ctx, &scene, w, h, Style::gongbi())?;
        for preset in PRESETS {
            let style = Style::preset(preset).map_err(|e| e.to_string())?;
            let camera = crate::camera(None, (&scene, &[]), w, h, &style.framing)?;
            renderer.set_style(style).map_err(|e| e.to_string())?;
            let image = renderer.render(&camera).map_err(|e| e.to_string())?;
            save(&image, &args.dir.join(format!("default-{preset}.png")))?;
        }
        let side_light = Style::from_toml(SIDE_LIGHT, Path::new("assets/styles/side-light.toml"))
            .map_err(|e| e.to_string())?;
        renderer.set_style(side_light).map_err(|e| e.to_string())?;
        let image = renderer.render(&camera).map_err(|e| e.to_string())?;
        save(&image, &args.dir.join("default-side-light.png"))?;
        let materials =
            Style::from_toml(LOTUS_MATERIALS, Path::new("assets/styles/lotus-materials.toml"))
                .map_err(|e| e.to_string())?;
        renderer.set_style(materials).map_err(|e| e.to_string())?;
        let image = renderer.render(&camera).map_err(|e| e.to_string())?;
        save(&image, &args.dir.join("default-materials.png"))?;
        let transparent =
            Style { background: gongbi::style::Background::Transparent, ..Style::gongbi() };
        renderer.set_style(transparent).map_err(|e| e.to_string())?;
        let image = renderer.render(&camera).map_err(|e| e.to_string())?;
        save(&image, &args.dir.join("default-transparent.png"))?;
        // Parallel projection, as scrolls and album leaves are drawn.
        renderer.set_style(Style::gongbi()).map_err(|e| e.to_string())?;
        let image = renderer.render(&camera.orthographic()).map_err(|e| e.to_string())?;
        save(&image, &args.dir.join("default-ortho.png"))?;
        // The vector ink of the gongbi preset's frame, its strokes tapered as a brush lifts.
        renderer.render(&camera).map_err(|e| e.to_string())?;
        let ink = Style {
            lines: gongbi::style::Lines { taper: 24.0, ..Style::gongbi().lines },
            ..Style::gongbi()
        };
        let g = renderer.read_gbuffer().map_err(|e| e.to_string())?;
        let strokes = renderer.read_strokes().map_err(|e| e.to_string())?;
        let depth: Vec<f32> = g.surface.iter().map(|s| s[0]).collect();
        let lines =
            gongbi::vector::VectorLines::of_frame(&scene, &camera, (w, h), &depth, &ink, &strokes);
        crate::output::write_text(&args.dir.join("default-ink.svg"), &lines.to_svg(&ink), "SVG")?;

        renderer.set_style(Style::gongbi()).map_err(|e| e.to_string())?;
        let (columns, rows) = sheet_grid(View::ALL.len() as u32);
        let [r, g, b] = Style::gongbi().paper_color.map(|c| (c * 255.0).round() as u8);
        let mut sheet =
            image::RgbaImage::from_pixel(columns * w, rows * h, image::Rgba([r, g, b, 255]));
        for (i, (view, _)) in View::ALL.iter().enumerate() {
            renderer.set_view(*view).map_err(|e| e.to_string())?;
            let tile = renderer.render(&camera).map_err(|e| e.to_string())?;
            let (x, y) = (i as u32 % columns * w, i as u32 / columns * h);
            image::imageops::replace(&mut sheet, &tile, x.into(), y.into());
        }
        save(&sheet, &args.dir.join("views.png"))?;
    }
    {
        // The two line methods side by side: the lines view at 1080 p (where the widths are
        // their nominal pixels), the vase's neck and lip, doubled.
        let (cw, ch) = (w / 2, h / 2);
        let (fw, fh) = (1920, 1080);
        // Centred: the crop below is of the neck where the centred framing puts it.
        let camera = crate::camera(None, (&scene, &[]), fw, fh, &Default::default())?;
        let mut renderer = crate::renderer(&ctx, &scene, fw, fh, Style::gongbi())?;
        renderer.set_view(View::Lines).map_err(|e| e.to_string())?;
        for (method, name) in [(LineMethod::Screen, "screen"), (LineMethod::Object, "object")] {
            let mut style = Style::gongbi();
            style.lines.method = method;
            renderer.set_style(style).map_err(|e| e.to_string())?;
            let frame = renderer.render(&camera).map_err(|e| e.to_string())?;
            let (x, y) = ((fw / 2).saturating_sub(cw * 3 / 8), fh * 2 / 9);
            let crop = image::imageops::crop_imm(&frame, x, y, cw, ch).to_image();
            let doubled = image::imageops::resize(&crop, w, h, image::imageops::Nearest);
            save(&doubled, &args.dir.join(format!("lines-{name}.png")))?;
        }
    }
    {
        let mut renderer = crate::renderer(&ctx, &scene, w, h, Style::gongbi())?;

        renderer.set_view(View::Final).map_err(|e| e.to_string())?;
        for model in &args.model {
            let (scene, _) = crate::load_scene(Some(model))?;
            let camera = crate::camera(None, (&scene, &[]), w, h, &Style::gongbi().framing)?;
            let pivot = scene.bounds().map_or(camera.target, |b| b.center());
            let camera = crate::turntable::turn(&camera, pivot, args.turn.to_radians());
            renderer.set_scene(&scene).map_err(|e| e.to_string())?;
            let image = renderer.render(&camera).map_err(|e| e.to_string())?;
            let name = model.file_stem().map_or("model".into(), |s| s.to_string_lossy());
            save(&image, &args.dir.join(format!("model-{name}.png")))?;
        }
    }
    drop(ctx);
    crate::check_validation(&validation)
}

/// The contact sheet's columns and rows for `n` tiles: ⌈√n⌉ columns, as few rows as fit.
pub fn sheet_grid(n: u32) -> (u32, u32) {
    let columns = (1..=n.max(1)).find(|c| c * c >= n).unwrap_or(1);
    (columns, n.div_ceil(columns))
}

fn save(image: &image::RgbaImage, path: &Path) -> Result<(), String> {
    crate::output::write_image(path, image, crate::output::Format::Png)?;
    println!("{}", path.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_sheet_is_as_square_as_the_count_allows() {
        for (n, grid) in [(1, (1, 1)), (2, (2, 1)), (8, (3, 3)), (9, (3, 3)), (10, (4, 3))] {
            assert_eq!(super::sheet_grid(n), grid, "{n} tiles");
        }
    }
}
