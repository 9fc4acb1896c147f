//! `gongbi gallery`: the README's pictures, rendered by the project rather than by hand.

use std::path::{Path, PathBuf};

use gongbi::style::PRESETS;
use gongbi::{Style, View};

/// Columns of the contact sheet of views.
const SHEET_COLUMNS: u32 = 4;

#[derive(clap::Args)]
pub struct GalleryArgs {
    /// The folder to write into (created if missing).
    #[arg(default_value = "docs/gallery")]
    dir: PathBuf,
    /// Also render this OBJ in the gongbi preset, as model-NAME.png. May be repeated.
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

/// Writes, into `args.dir`: `default-<preset>.png`, the built-in scene in each preset;
/// `views.png`, a contact sheet of every view in [`View::ALL`]'s order (4 to a row, no labels);
/// and `model-<name>.png` for each `--model`, its framing camera turned by `--turn`.
pub fn run(args: &GalleryArgs) -> Result<(), String> {
    let (w, h) = (args.width, args.height);
    std::fs::create_dir_all(&args.dir)
        .map_err(|e| format!("{}: cannot create the folder: {e}", args.dir.display()))?;
    let scene = crate::load_scene(None)?;
    let camera = crate::camera(None, &scene, w, h)?;
    let ctx = crate::context()?;
    let validation = ctx.validation();
    {
        let mut renderer = crate::renderer(&ctx, &scene, w, h, Style::gongbi())?;
        for preset in PRESETS {
            renderer
                .set_style(Style::preset(preset).map_err(|e| e.to_string())?)
                .map_err(|e| e.to_string())?;
            let image = renderer.render(&camera).map_err(|e| e.to_string())?;
            save(&image, &args.dir.join(format!("default-{preset}.png")))?;
        }

        renderer.set_style(Style::gongbi()).map_err(|e| e.to_string())?;
        let rows = (View::ALL.len() as u32).div_ceil(SHEET_COLUMNS);
        let mut sheet = image::RgbaImage::new(SHEET_COLUMNS * w, rows * h);
        for (i, (view, _)) in View::ALL.iter().enumerate() {
            renderer.set_view(*view).map_err(|e| e.to_string())?;
            let tile = renderer.render(&camera).map_err(|e| e.to_string())?;
            let (x, y) = (i as u32 % SHEET_COLUMNS * w, i as u32 / SHEET_COLUMNS * h);
            image::imageops::replace(&mut sheet, &tile, x.into(), y.into());
        }
        save(&sheet, &args.dir.join("views.png"))?;

        renderer.set_view(View::Final).map_err(|e| e.to_string())?;
        for model in &args.model {
            let scene = crate::load_scene(Some(model))?;
            let camera = crate::camera(None, &scene, w, h)?;
            let camera = crate::turntable::turn(&camera, args.turn.to_radians());
            renderer.set_scene(&scene).map_err(|e| e.to_string())?;
            let image = renderer.render(&camera).map_err(|e| e.to_string())?;
            let name = model.file_stem().map_or("model".into(), |s| s.to_string_lossy());
            save(&image, &args.dir.join(format!("model-{name}.png")))?;
        }
    }
    drop(ctx);
    crate::check_validation(&validation)
}

fn save(image: &image::RgbaImage, path: &Path) -> Result<(), String> {
    image.save(path).map_err(|e| format!("{}: cannot write PNG: {e}", path.display()))?;
    println!("{}", path.display());
    Ok(())
}
