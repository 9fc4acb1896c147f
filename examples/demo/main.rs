//! The gongbi demo: a model in a window, orbited with the mouse, with live debug views and
//! style presets, and screenshots.
//!
//! ```text
//! cargo run --release --example demo -- [MODEL.obj] [--width W] [--height H]
//!     [--camera FILE.json] [--style gongbi|paper|FILE.toml] [--view NAME]
//!     [--frames N] [--screenshot PATH] [--resize-at K WxH]
//! ```
//!
//! Left drag orbits, right or middle drag pans, the wheel zooms, F frames the model again,
//! the number keys pick the view in `View::ALL`'s order (1 final, 2 normal, 3 facet-normal,
//! 4 depth, 5 ambient, 6 curvature, 7 steps, 8 lines), P switches the style (`--style`,
//! then the presets), O, C and M toggle silhouette, crease and material-boundary lines, L
//! switches between screen-space and object-space lines, S saves a screenshot, Esc quits. The title shows the frame time and each pass's GPU time.
//! `GONGBI_VALIDATION=1` turns the validation layers on; any message makes the demo exit
//! non-zero with their count.
//!
//! The window opens at once and shows the silk while the model loads (on another thread);
//! its preparation (smoothing, upload, line records) then shows its stages in the title, and
//! the first painted frame follows. `--frames N` counts the painted frames only.

mod orbit;
mod screenshot;
mod viewer;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use clap::Parser;
use gongbi::context::ValidationLog;
use gongbi::{Camera, Scene, Style, View};
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::window::WindowId;

use viewer::Viewer;

#[derive(Parser)]
#[command(name = "demo", about = "The gongbi renderer in a window")]
struct Args {
    /// A model: OBJ (with its MTL and textures beside it) or glTF 2.0 (.gltf, .glb). Without
    /// one: the built-in scene.
    model: Option<PathBuf>,
    /// The window's initial width in pixels.
    #[arg(long, default_value_t = 1280)]
    width: u32,
    /// The window's initial height in pixels.
    #[arg(long, default_value_t = 720)]
    height: u32,
    /// Read the camera from a JSON file (as written by `gongbi render --camera-out`).
    #[arg(long)]
    camera: Option<PathBuf>,
    /// The first style: a preset (gongbi, paper) or a style file FILE.toml; P switches to the
    /// next preset.
    #[arg(long, default_value = "gongbi")]
    style: String,
    /// The first view: final, normal, facet-normal, depth, ambient, curvature, steps or lines.
    #[arg(long, default_value = "final")]
    view: String,
    /// Render this many frames, save the last one to --screenshot (if given), and exit.
    #[arg(long)]
    frames: Option<u64>,
    /// Where S (and the last of --frames) saves the screenshot PNG. Without it, S writes
    /// gongbi-screenshot-N.png in the current folder.
    #[arg(long)]
    screenshot: Option<PathBuf>,
    /// For tests: before frame K, ask for a window of W×H pixels (the --frames run then ends
    /// only once the window has that size).
    #[arg(long, num_args = 2, value_names = ["K", "WxH"])]
    resize_at: Option<Vec<String>>,
}

/// What the viewer is asked to do, checked and parsed.
pub struct Options {
    /// The window's initial size.
    pub size: (u32, u32),
    /// The model's path, for the title.
    pub model_name: String,
    /// The camera from `--camera`; `None` frames the scene.
    pub camera: Option<Camera>,
    /// The styles P cycles through, named for the title: `--style` first, then the presets
    /// in [`gongbi::style::PRESETS`]'s order (a preset named by `--style` only once).
    pub styles: Vec<(String, Style)>,
    /// Index into [`View::ALL`].
    pub view: usize,
    /// `--frames`.
    pub frames: Option<u64>,
    /// `--screenshot`.
    pub screenshot: Option<PathBuf>,
    /// `--resize-at`: the frame, and the size asked for.
    pub resize_at: Option<(u64, u32, u32)>,
    /// The style file `--style` named (not a preset): reloaded when it changes on disk.
    pub style_file: Option<PathBuf>,
}

/// Prints the `log` crate's warnings and errors (validation messages among them) on stderr.
struct StderrLog;

impl log::Log for StderrLog {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Warn
    }

    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) {
            let level = record.level().to_string().to_lowercase();
            eprintln!("demo: {level}: {}", record.args());
        }
    }

    fn flush(&self) {}
}

fn main() -> ExitCode {
    static LOGGER: StderrLog = StderrLog;
    let _ = log::set_logger(&LOGGER).map(|()| log::set_max_level(log::LevelFilter::Warn));
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("demo: error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: Args) -> Result<(), String> {
    let options = options(&args)?;
    // The model loads while the window opens and shows the silk; once the event loop runs,
    // the loading thread is handed its proxy and tells it when the model is there.
    let (proxy_to, proxy_from) = std::sync::mpsc::channel::<EventLoopProxy<Loaded>>();
    let model = args.model.clone();
    let loader = std::thread::spawn(move || {
        let loaded = match &model {
            Some(path) => gongbi::load_model(path, &gongbi::LoadLimits::default()),
            None => gongbi::default_scene::load(),
        };
        let loaded = loaded.map(|(scene, _report)| scene).map_err(|e| e.to_string());
        let loaded = loaded.and_then(|scene| match scene.bounds() {
            Some(_) => Ok(scene),
            None => Err("the scene has no vertices".into()),
        });
        match proxy_from.recv() {
            // The event loop may have ended already (the window closed): nothing to tell.
            Ok(proxy) => {
                let _ = proxy.send_event(Loaded(loaded));
                Ok(())
            }
            // No event loop: the model's own error, if it has one, is the one to report.
            Err(_) => loaded.map(drop),
        }
    });
    let event_loop = match EventLoop::<Loaded>::with_user_event().build() {
        Ok(event_loop) => event_loop,
        Err(e) => {
            drop(proxy_to);
            let loaded = loader.join().unwrap_or_else(|_| Err("the loading thread failed".into()));
            return Err(loaded.err().unwrap_or_else(|| format!("cannot open a window: {e}")));
        }
    };
    event_loop.set_control_flow(ControlFlow::Wait);
    // The loader outlives a send that fails only when it has already stopped.
    let _ = proxy_to.send(event_loop.create_proxy());
    let mut app = App { options, scene: None, viewer: None, validation: None, outcome: Ok(()) };
    event_loop.run_app(&mut app).map_err(|e| format!("the window's event loop failed: {e}"))?;
    // Everything on the GPU is destroyed before the validation log is read: destruction is
    // validated too, and the allocator reports leaks when the context goes.
    app.viewer = None;
    let outcome = std::mem::replace(&mut app.outcome, Ok(()));
    drop(app.scene);
    match app.validation.map_or(0, |log: Arc<ValidationLog>| log.count()) {
        0 => outcome,
        n => Err(format!("{n} validation messages (see above)")),
    }
}

fn options(args: &Args) -> Result<Options, String> {
    let view = View::ALL.iter().position(|(_, name)| *name == args.view).ok_or_else(|| {
        let names: Vec<_> = View::ALL.iter().map(|(_, n)| *n).collect();
        format!("unknown view {:?} (views: {})", args.view, names.join(", "))
    })?;
    let first = Style::from_preset_or_file(&args.style).map_err(|e| e.to_string())?;
    let name = Path::new(&args.style).file_name().map(|n| n.to_string_lossy().into_owned());
    let mut styles = vec![(name.unwrap_or_else(|| args.style.clone()), first)];
    for preset in gongbi::style::PRESETS.iter().filter(|p| **p != args.style) {
        styles.push((preset.to_string(), Style::preset(preset).map_err(|e| e.to_string())?));
    }
    if args.width == 0 || args.height == 0 {
        return Err(format!("window size {}x{} (each side at least 1)", args.width, args.height));
    }
    let camera = match &args.camera {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| format!("{}: cannot read camera file: {e}", path.display()))?;
            Some(Camera::from_json(&text, path).map_err(|e| e.to_string())?)
        }
        None => None,
    };
    let resize_at = match args.resize_at.as_deref() {
        None => None,
        Some([frame, size]) => {
            let bad = || format!("--resize-at {frame} {size}: expected a frame and WxH");
            let frame = frame.parse().map_err(|_| bad())?;
            let (w, h) = size.split_once('x').ok_or_else(bad)?;
            let (w, h): (u32, u32) = (w.parse().map_err(|_| bad())?, h.parse().map_err(|_| bad())?);
            if w == 0 || h == 0 {
                return Err(bad());
            }
            Some((frame, w, h))
        }
        Some(_) => return Err("--resize-at takes a frame and WxH".into()),
    };
    let model_name = args.model.as_ref().map_or("built-in scene".into(), |p| {
        p.file_name().unwrap_or(p.as_os_str()).to_string_lossy().into_owned()
    });
    Ok(Options {
        size: (args.width, args.height),
        model_name,
        camera,
        styles,
        view,
        frames: args.frames,
        screenshot: args.screenshot.clone(),
        resize_at,
        style_file: (!gongbi::style::PRESETS.contains(&args.style.as_str()))
            .then(|| PathBuf::from(&args.style)),
    })
}

/// winit's side: creates the viewer when the event loop starts, hands it the window's events,
/// and ends the loop on the first error.
/// The model, loaded (or why not), sent to the event loop by the loading thread.
struct Loaded(Result<Scene, String>);

struct App {
    options: Options,
    /// The model, once loaded and prepared.
    scene: Option<Scene>,
    viewer: Option<Viewer>,
    validation: Option<Arc<ValidationLog>>,
    outcome: Result<(), String>,
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, message: String) {
        if self.outcome.is_ok() {
            self.outcome = Err(message);
        }
        event_loop.exit();
    }
}

impl ApplicationHandler<Loaded> for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.viewer.is_some() {
            return;
        }
        match Viewer::new(event_loop, &self.options) {
            Ok(mut viewer) => {
                self.validation = Some(viewer.validation());
                // A model that loaded before the window opened.
                let prepared = match &self.scene {
                    Some(scene) => viewer.set_scene(scene, &self.options),
                    None => Ok(()),
                };
                self.viewer = Some(viewer);
                if let Err(message) = prepared {
                    self.fail(event_loop, message);
                }
            }
            Err(message) => self.fail(event_loop, message),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        let Some(viewer) = &mut self.viewer else { return };
        match viewer.handle(event, self.scene.as_ref()) {
            Ok(viewer::Next::Continue) => {}
            Ok(viewer::Next::Exit) => event_loop.exit(),
            Err(message) => self.fail(event_loop, message),
        }
    }

    fn user_event(&mut self, event_loop: &ActiveEventLoop, Loaded(loaded): Loaded) {
        let scene = match loaded {
            Ok(scene) => scene,
            Err(message) => return self.fail(event_loop, message),
        };
        // The window exists: `resumed` comes before any user event's delivery on the
        // platforms the demo runs on; without one the scene waits for it.
        let Some(viewer) = &mut self.viewer else {
            self.scene = Some(scene);
            return;
        };
        match viewer.set_scene(&scene, &self.options) {
            Ok(()) => self.scene = Some(scene),
            Err(message) => self.fail(event_loop, message),
        }
    }
}
