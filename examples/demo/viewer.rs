//! The window, its swapchain and the renderer, the frame loop, and what each input does.

use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use ash::vk;
use gongbi::context::ValidationLog;
use gongbi::renderer::{FrameId, PassTimings};
use gongbi::scene::Bounds;
use gongbi::style::{LightSpace, LineMethod, StyleLight, StyleLights};
use gongbi::swapchain::Swapchain;
use gongbi::{Camera, Context, ContextDesc, Renderer, RendererDesc, Scene, Style, View};
use winit::dpi::{PhysicalPosition, PhysicalSize};
use winit::event::{ElementState, KeyEvent, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::ActiveEventLoop;
use winit::keyboard::{KeyCode, ModifiersState, PhysicalKey};
use winit::window::Window;

use crate::screenshot::Readback;
use crate::{orbit, Options};

/// How often the title's figures are refreshed.
const TITLE_PERIOD: Duration = Duration::from_millis(500);
/// How long a `--resize-at` may take to reach the window before the run fails.
const RESIZE_TIMEOUT: Duration = Duration::from_secs(10);
/// Pixels a line of mouse-wheel scrolling counts for, for pixel-precise wheels.
const PIXELS_PER_NOTCH: f32 = 40.0;

/// What the event loop does after an event.
pub enum Next {
    /// Keep going.
    Continue,
    /// Leave the event loop.
    Exit,
}

/// A mouse drag in progress.
#[derive(Clone, Copy, PartialEq)]
enum Drag {
    None,
    Orbit,
    Pan,
    /// Shift and the left button: turn the key light.
    Light,
}

/// The figures the title shows.
struct Stats {
    since: Instant,
    frames: u32,
    last_frame: Option<Instant>,
    frame_ms: Option<f64>,
    gpu: Option<PassTimings>,
    gpu_read: Instant,
    /// The frames recorded whose GPU times may still be read, oldest first: the last
    /// `FRAMES_IN_FLIGHT` (an older frame's query slot belongs to a newer frame).
    recent: VecDeque<FrameId>,
    /// GPU time reads that found a finished frame (they never wait), and those that found
    /// every recent frame still running.
    reads: u32,
    reads_none_ready: u32,
}

/// Everything that lives while the window is open. Fields drop in order: the renderer and the
/// swapchain (each waits for the GPU first), then the window, then the context.
pub struct Viewer {
    renderer: Renderer,
    swapchain: Swapchain,
    window: Arc<Window>,
    ctx: Arc<Context>,
    bounds: Bounds,
    camera: Camera,
    /// The styles P cycles through, with their names for the title ([`Options::styles`]).
    styles: Vec<(String, Style)>,
    /// Index into `styles`.
    preset: usize,
    /// Silhouette, crease and material-boundary lines on or off, over every preset.
    lines_on: [bool; 3],
    /// L: the other line method (screen or object space) than the style's, over every preset.
    other_method: bool,
    /// The lights after a Shift-drag turned the key light, over the style's (until P or a
    /// reload of the style file brings the style's own lights back).
    light_rig: Option<StyleLights>,
    modifiers: ModifiersState,
    view: usize,
    model_name: String,
    /// The swapchain no longer fits the window: recreate it before the next frame.
    stale: bool,
    /// The window has a zero size: no swapchain, no frames, until it has one again.
    minimised: bool,
    frames: u64,
    frame_limit: Option<u64>,
    resize_at: Option<(u64, u32, u32)>,
    /// A `--resize-at` size asked for and not yet reached, and when it was asked.
    resize_pending: Option<(vk::Extent2D, Instant)>,
    screenshot_path: Option<PathBuf>,
    screenshot_wanted: bool,
    screenshots_saved: u32,
    cursor: Option<PhysicalPosition<f64>>,
    drag: Drag,
    stats: Stats,
    /// Swapchain recreations after the first creation.
    recreations: u32,
    /// The model is prepared and painted: until then the window shows the silk, and its title
    /// what is happening.
    painted: bool,
    /// The `--style` file, its modification time when last read, and when it was last checked.
    style_watch: Option<StyleWatch>,
}

/// A style file watched for changes: checked at most twice a second, re-read when its
/// modification time changes.
struct StyleWatch {
    path: PathBuf,
    modified: Option<std::time::SystemTime>,
    checked: Instant,
}

impl StyleWatch {
    fn new(path: PathBuf) -> Self {
        let modified = std::fs::metadata(&path).and_then(|m| m.modified()).ok();
        StyleWatch { path, modified, checked: Instant::now() }
    }

    /// The file's new style when it changed since the last look (an error when it no longer
    /// reads as a style), `None` otherwise.
    fn poll(&mut self) -> Option<Result<Style, String>> {
        if self.checked.elapsed() < Duration::from_millis(500) {
            return None;
        }
        self.checked = Instant::now();
        let modified = std::fs::metadata(&self.path).and_then(|m| m.modified()).ok();
        if modified == self.modified {
            return None;
        }
        self.modified = modified;
        Some(Style::load(&self.path).map_err(|e| e.to_string()))
    }
}

impl Viewer {
    /// Opens the window and sets up Vulkan for it, with no scene yet: its frames are the silk
    /// alone until [`Viewer::set_scene`].
    pub fn new(event_loop: &ActiveEventLoop, options: &Options) -> Result<Viewer, String> {
        let (width, height) = options.size;
        let attributes = Window::default_attributes()
            .with_title(format!("gongbi — loading {}", options.model_name))
            .with_inner_size(PhysicalSize::new(width, height));
        let window = event_loop
            .create_window(attributes)
            .map(Arc::new)
            .map_err(|e| format!("cannot create a window: {e}"))?;
        let (ctx, surface) = Context::new_for_window(&ContextDesc::from_env(), window.clone())
            .map_err(|e| e.to_string())?;
        let size = window.inner_size();
        let swapchain = Swapchain::new(surface, extent_of(size)).map_err(|e| e.to_string())?;
        // A minimised start has no swapchain extent yet: size the renderer by the window (or
        // 1×1) and resize it once the swapchain exists.
        let extent = match swapchain.extent() {
            vk::Extent2D { width: 0, .. } | vk::Extent2D { height: 0, .. } => {
                vk::Extent2D { width: size.width.max(1), height: size.height.max(1) }
            }
            extent => extent,
        };
        let lines_on = [true; 3];
        let style = styled(&options.styles[0].1, lines_on, false);
        let desc = RendererDesc {
            extent,
            target_format: swapchain.format(),
            style,
            frames_in_flight: gongbi::swapchain::FRAMES_IN_FLIGHT as u32,
        };
        let mut renderer = Renderer::new(ctx.clone(), &desc).map_err(|e| e.to_string())?;
        renderer.set_view(View::ALL[options.view].0).map_err(|e| e.to_string())?;
        // Until the model is there: a unit box, seen from the front.
        let bounds = Bounds { min: glam::Vec3::splat(-1.0), max: glam::Vec3::splat(1.0) };
        let camera = options.camera.unwrap_or(Camera {
            eye: glam::Vec3::new(0.0, 0.0, 4.0),
            target: glam::Vec3::ZERO,
            up: glam::Vec3::Y,
            fov_y_deg: 40.0,
            near: 0.1,
            far: 100.0,
            projection: Default::default(),
        });
        let now = Instant::now();
        let viewer = Viewer {
            renderer,
            swapchain,
            window,
            ctx,
            bounds,
            camera,
            styles: options.styles.clone(),
            preset: 0,
            lines_on,
            other_method: false,
            view: options.view,
            model_name: options.model_name.clone(),
            stale: false,
            minimised: false,
            frames: 0,
            frame_limit: options.frames,
            resize_at: options.resize_at,
            resize_pending: None,
            screenshot_path: options.screenshot.clone(),
            screenshot_wanted: false,
            screenshots_saved: 0,
            cursor: None,
            drag: Drag::None,
            light_rig: None,
            modifiers: ModifiersState::empty(),
            stats: Stats {
                since: now,
                frames: 0,
                last_frame: None,
                frame_ms: None,
                gpu: None,
                gpu_read: now,
                recent: VecDeque::new(),
                reads: 0,
                reads_none_ready: 0,
            },
            recreations: 0,
            style_watch: options.style_file.clone().map(StyleWatch::new),
            painted: false,
        };
        viewer.window.request_redraw();
        Ok(viewer)
    }

    /// Prepares and uploads `scene` (the title shows each stage of the preparation), frames
    /// it unless `--camera` gave a camera, and paints it from the next frame on.
    pub fn set_scene(&mut self, scene: &Scene, options: &Options) -> Result<(), String> {
        let window = self.window.clone();
        let name = self.model_name.clone();
        let shares = std::sync::Mutex::new(Vec::<(gongbi::Stage, f32)>::new());
        let report = |stage: gongbi::Stage, share: f32| {
            let mut shares = shares.lock().unwrap_or_else(|e| e.into_inner());
            match shares.iter_mut().find(|(s, _)| *s == stage) {
                Some(entry) => entry.1 = share,
                None => shares.push((stage, share)),
            }
            let parts: Vec<_> =
                shares.iter().map(|(s, v)| format!("{} {:.0}%", s.name(), v * 100.0)).collect();
            window.set_title(&format!("gongbi — preparing {name}: {}", parts.join(", ")));
        };
        let prep = gongbi::Preparation::new().progress(&report);
        self.renderer.set_scene_with(scene, &prep).map_err(|e| e.to_string())?;
        self.bounds = scene.bounds().ok_or("the scene has no vertices")?;
        if options.camera.is_none() {
            self.camera = framing(scene, self.renderer.extent());
        }
        self.painted = true;
        self.update_title();
        self.window.request_redraw();
        Ok(())
    }

    /// The context's validation log, to read after everything is destroyed.
    pub fn validation(&self) -> Arc<ValidationLog> {
        self.ctx.validation()
    }

    /// Reacts to one window event; before the model is there (`scene` `None`), only to
    /// closing, resizing, redrawing and Esc.
    pub fn handle(&mut self, event: WindowEvent, scene: Option<&Scene>) -> Result<Next, String> {
        let Some(scene) = scene.filter(|_| self.painted) else {
            return match event {
                WindowEvent::CloseRequested | WindowEvent::Destroyed => Ok(Next::Exit),
                WindowEvent::KeyboardInput {
                    event: KeyEvent { physical_key: PhysicalKey::Code(KeyCode::Escape), .. },
                    ..
                } => Ok(Next::Exit),
                WindowEvent::Resized(_) => {
                    self.stale = true;
                    self.window.request_redraw();
                    Ok(Next::Continue)
                }
                WindowEvent::RedrawRequested => self.redraw(),
                _ => Ok(Next::Continue),
            };
        };
        match event {
            WindowEvent::CloseRequested | WindowEvent::Destroyed => return Ok(Next::Exit),
            WindowEvent::Resized(size) => {
                self.stale = true;
                if size.width > 0 && size.height > 0 {
                    self.window.request_redraw();
                }
            }
            WindowEvent::RedrawRequested => return self.redraw(),
            WindowEvent::KeyboardInput {
                event: KeyEvent { physical_key: PhysicalKey::Code(key), state, repeat, .. },
                ..
            } if state == ElementState::Pressed && !repeat => return self.key(key, scene),
            WindowEvent::ModifiersChanged(modifiers) => self.modifiers = modifiers.state(),
            WindowEvent::MouseInput { state, button, .. } => {
                self.drag = match (state, button) {
                    (ElementState::Pressed, MouseButton::Left) if self.modifiers.shift_key() => {
                        Drag::Light
                    }
                    (ElementState::Pressed, MouseButton::Left) => Drag::Orbit,
                    (ElementState::Pressed, MouseButton::Right | MouseButton::Middle) => Drag::Pan,
                    (ElementState::Released, _) => Drag::None,
                    _ => self.drag,
                };
            }
            WindowEvent::CursorMoved { position, .. } => {
                if let Some(last) = self.cursor.replace(position) {
                    let (dx, dy) = ((position.x - last.x) as f32, (position.y - last.y) as f32);
                    let height = self.renderer.extent().height as f32;
                    match self.drag {
                        Drag::Orbit => orbit::orbit(&mut self.camera, &self.bounds, dx, dy),
                        Drag::Pan => orbit::pan(&mut self.camera, &self.bounds, dx, dy, height),
                        Drag::Light => self.turn_key_light(scene, dx, dy)?,
                        Drag::None => {}
                    }
                }
            }
            WindowEvent::CursorLeft { .. } => self.cursor = None,
            WindowEvent::MouseWheel { delta, .. } => {
                let notches = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / PIXELS_PER_NOTCH,
                };
                orbit::zoom(&mut self.camera, &self.bounds, notches);
            }
            _ => {}
        }
        Ok(Next::Continue)
    }

    fn key(&mut self, key: KeyCode, scene: &Scene) -> Result<Next, String> {
        let digit = [
            (KeyCode::Digit1, KeyCode::Numpad1),
            (KeyCode::Digit2, KeyCode::Numpad2),
            (KeyCode::Digit3, KeyCode::Numpad3),
            (KeyCode::Digit4, KeyCode::Numpad4),
            (KeyCode::Digit5, KeyCode::Numpad5),
            (KeyCode::Digit6, KeyCode::Numpad6),
            (KeyCode::Digit7, KeyCode::Numpad7),
            (KeyCode::Digit8, KeyCode::Numpad8),
            (KeyCode::Digit9, KeyCode::Numpad9),
        ]
        .iter()
        .position(|&(d, n)| key == d || key == n);
        let line = [KeyCode::KeyO, KeyCode::KeyC, KeyCode::KeyM].iter().position(|&k| k == key);
        match key {
            KeyCode::Escape => return Ok(Next::Exit),
            KeyCode::KeyF => self.camera = framing(scene, self.renderer.extent()),
            KeyCode::KeyP => {
                self.preset = (self.preset + 1) % self.styles.len();
                self.light_rig = None;
                self.apply_style()?;
            }
            KeyCode::KeyO | KeyCode::KeyC | KeyCode::KeyM => {
                let Some(line) = line else { return Ok(Next::Continue) };
                self.lines_on[line] = !self.lines_on[line];
                self.apply_style()?;
            }
            KeyCode::KeyL => {
                self.other_method = !self.other_method;
                self.apply_style()?;
            }
            KeyCode::KeyS => self.screenshot_wanted = true,
            _ => {
                let Some(view) = digit.filter(|&i| i < View::ALL.len()) else {
                    return Ok(Next::Continue);
                };
                self.renderer.set_view(View::ALL[view].0).map_err(|e| e.to_string())?;
                self.view = view;
            }
        }
        self.update_title();
        Ok(Next::Continue)
    }

    /// Draws and presents one frame (or recreates the swapchain first, or waits while the
    /// window is minimised).
    fn redraw(&mut self) -> Result<Next, String> {
        if self.stale || self.minimised {
            let size = self.window.inner_size();
            if !self.swapchain.recreate(extent_of(size)).map_err(|e| e.to_string())? {
                // No frames until a Resized event brings a size back: the event loop waits.
                self.minimised = true;
                return Ok(Next::Continue);
            }
            self.minimised = false;
            self.stale = false;
            self.recreations += 1;
            self.renderer.resize(self.swapchain.extent()).map_err(|e| e.to_string())?;
        }
        self.scripted_resize()?;
        self.reload_style()?;
        self.read_timings()?;
        let Some(frame) = self.swapchain.acquire().map_err(|e| e.to_string())? else {
            self.stale = true;
            self.window.request_redraw();
            return Ok(Next::Continue);
        };
        let last = self.painted
            && self.frame_limit.is_some_and(|n| self.frames + 1 >= n)
            && self.resize_pending.is_none();
        let save = self.screenshot_wanted || (last && self.screenshot_path.is_some());
        let layout_after = match save {
            true => vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            false => vk::ImageLayout::PRESENT_SRC_KHR,
        };
        // SAFETY: the frame's command buffer is recording, on this renderer's device and
        // queue family; its image is a live swapchain image (UNDEFINED is always a valid
        // old layout); it is submitted by `present` below, and the renderer is only changed
        // between frames (resize and set_scene wait for the device). `record` checks its
        // inputs before it records anything, so on an error the frame is left unsubmitted
        // and the demo ends (dropping the swapchain waits for the device).
        let readback = unsafe {
            let target = frame.target(layout_after);
            let id = self
                .renderer
                .record(frame.cmd, &target, &self.camera)
                .map_err(|e| e.to_string())?;
            self.stats.recent.push_back(id);
            if self.stats.recent.len() > gongbi::swapchain::FRAMES_IN_FLIGHT {
                self.stats.recent.pop_front();
            }
            match save {
                true => Some(Readback::record(&self.ctx, &self.swapchain, &frame)?),
                false => None,
            }
        };
        let fits = self.swapchain.present(frame).map_err(|e| e.to_string())?;
        self.stale |= !fits;
        if !self.painted {
            // The silk, drawn once (and again when the window asks): no frames counted, none
            // asked for, until the model is there.
            return Ok(Next::Continue);
        }
        self.frames += 1;
        self.count_frame();
        if let Some(readback) = readback {
            self.save(readback, last)?;
        }
        if last {
            println!("demo: {}", self.summary());
            return Ok(Next::Exit);
        }
        self.window.request_redraw();
        Ok(Next::Continue)
    }

    /// Sets the current preset's style with the line toggles, the line method and a turned key
    /// light applied.
    fn apply_style(&mut self) -> Result<(), String> {
        let mut style = styled(&self.styles[self.preset].1, self.lines_on, self.other_method);
        if let Some(rig) = &self.light_rig {
            style.lights = Some(rig.clone());
        }
        self.renderer.set_style(style).map_err(|e| e.to_string())
    }

    /// Shift-drag: turns the key light (the rig's first directional light) so it follows the
    /// cursor. Without a rig in the style, the scene's lights become a world-space one first.
    fn turn_key_light(&mut self, scene: &Scene, dx: f32, dy: f32) -> Result<(), String> {
        let mut rig = self
            .light_rig
            .clone()
            .or_else(|| self.renderer.style().lights.clone())
            .unwrap_or_else(|| StyleLights::from_lights(&scene.lights));
        if rig.directional.is_empty() {
            rig.directional.push(StyleLight::default());
        }
        let to_view = match rig.space {
            LightSpace::View => glam::Mat4::IDENTITY,
            LightSpace::World => self.camera.view(),
        };
        let key = &mut rig.directional[0];
        key.direction = orbit::turn_light(key.direction.into(), to_view, dx, dy).to_array();
        self.light_rig = Some(rig);
        self.apply_style()
    }

    /// Re-reads the `--style` file when it changed on disk. A file that no longer reads is
    /// reported in one line and the style in use is kept.
    fn reload_style(&mut self) -> Result<(), String> {
        let Some(reloaded) = self.style_watch.as_mut().and_then(StyleWatch::poll) else {
            return Ok(());
        };
        match reloaded {
            Ok(style) => {
                eprintln!("demo: reloaded {}", self.styles[0].0);
                self.styles[0].1 = style;
                if self.preset == 0 {
                    self.light_rig = None;
                    self.apply_style()?;
                }
            }
            Err(e) => eprintln!("demo: {e} (keeping the style in use)"),
        }
        Ok(())
    }

    /// `--resize-at K WxH`: asks for the size before frame K and tracks whether it arrived.
    fn scripted_resize(&mut self) -> Result<(), String> {
        if let Some((frame, width, height)) = self.resize_at {
            if self.frames >= frame {
                self.resize_at = None;
                let wanted = vk::Extent2D { width, height };
                self.resize_pending = Some((wanted, Instant::now()));
                if let Some(size) = self.window.request_inner_size(PhysicalSize::new(width, height))
                {
                    // Applied at once (some platforms): the swapchain follows.
                    self.stale |= extent_of(size) != self.swapchain.extent();
                }
            }
        }
        if let Some((wanted, since)) = self.resize_pending {
            if self.swapchain.extent() == wanted {
                self.resize_pending = None;
            } else if since.elapsed() > RESIZE_TIMEOUT {
                return Err(format!(
                    "--resize-at: the window did not become {}x{} within {} s",
                    wanted.width,
                    wanted.height,
                    RESIZE_TIMEOUT.as_secs()
                ));
            }
        }
        Ok(())
    }

    /// Reads the GPU pass times of the newest recent frame that has finished, without
    /// waiting (`Renderer::timings_of`); while every recent frame still runs, the title keeps
    /// the times it has.
    fn read_timings(&mut self) -> Result<(), String> {
        if self.frames == 0 || self.stats.gpu_read.elapsed() < TITLE_PERIOD {
            return Ok(());
        }
        let mut found = None;
        for (at, &frame) in self.stats.recent.iter().enumerate().rev() {
            if let Some(timings) = self.renderer.timings_of(frame).map_err(|e| e.to_string())? {
                found = Some((at, timings));
                break;
            }
        }
        match found {
            Some((at, timings)) => {
                self.stats.gpu = Some(timings);
                self.stats.recent.drain(..=at);
                self.stats.reads += 1;
                self.stats.gpu_read = Instant::now();
            }
            None => self.stats.reads_none_ready += 1,
        }
        Ok(())
    }

    fn count_frame(&mut self) {
        let now = Instant::now();
        if self.stats.last_frame.replace(now).is_some() {
            self.stats.frames += 1;
        }
        let elapsed = now - self.stats.since;
        if elapsed >= TITLE_PERIOD && self.stats.frames > 0 {
            self.stats.frame_ms = Some(elapsed.as_secs_f64() * 1e3 / self.stats.frames as f64);
            self.stats.since = now;
            self.stats.frames = 0;
            self.update_title();
        }
    }

    /// What a `--frames` run did, for scripts and tests.
    fn summary(&self) -> String {
        let vk::Extent2D { width, height } = self.swapchain.extent();
        format!(
            "{} frames, last {width}x{height}, {} swapchain recreations, GPU times read {} \
             times (never waiting), {} reads found no finished frame; title: {}",
            self.frames,
            self.recreations,
            self.stats.reads,
            self.stats.reads_none_ready,
            self.title()
        )
    }

    fn update_title(&self) {
        self.window.set_title(&self.title());
    }

    fn title(&self) -> String {
        let lines: String = ['o', 'c', 'm']
            .iter()
            .zip(self.lines_on)
            .map(|(&key, on)| if on { key } else { '-' })
            .collect();
        let method = match self.renderer.style().lines.method {
            LineMethod::Screen => "screen",
            LineMethod::Object => "object",
        };
        let mut title = format!(
            "gongbi — {} — {} · {} · lines {lines} ({method})",
            self.model_name,
            View::ALL[self.view].1,
            self.styles[self.preset].0
        );
        if let Some(ms) = self.stats.frame_ms {
            title += &format!(" · {ms:.1} ms/frame");
        }
        if let Some(gpu) = self.stats.gpu {
            title += &format!(
                " · GPU: g-buffer {:.2}, edges {:.2}, distance {:.2}, contours {:.2}, interior \
                 {:.2}, composite {:.2} ms",
                gpu.gbuffer_ms,
                gpu.edges_ms,
                gpu.distance_ms,
                gpu.contours_ms,
                gpu.interior_ms,
                gpu.composite_ms
            );
        }
        title
    }

    /// Waits for the frame, then writes the PNG: to `--screenshot`, or for a key press
    /// without it, to the first free gongbi-screenshot-N.png.
    fn save(&mut self, readback: Readback, last: bool) -> Result<(), String> {
        self.screenshot_wanted = false;
        self.swapchain.wait_idle().map_err(|e| e.to_string())?;
        let image = readback.finish(&self.ctx)?;
        let path = match &self.screenshot_path {
            Some(path) => path.clone(),
            None => loop {
                self.screenshots_saved += 1;
                let path =
                    PathBuf::from(format!("gongbi-screenshot-{}.png", self.screenshots_saved));
                if !path.exists() {
                    break path;
                }
            },
        };
        // Whole or not at all: an interrupted write leaves an older screenshot as it was.
        gongbi::files::write_atomically(&path, |writer| {
            let encoder = image::codecs::png::PngEncoder::new(writer);
            let (w, h) = image.dimensions();
            image::ImageEncoder::write_image(
                encoder,
                image.as_raw(),
                w,
                h,
                image::ExtendedColorType::Rgba8,
            )
            .map_err(std::io::Error::other)
        })
        .map_err(|e| format!("{}: cannot write PNG: {e}", path.display()))?;
        if !last {
            println!("demo: saved {}", path.display());
        }
        Ok(())
    }
}

/// The style with the silhouette, crease and material lines switched as `lines_on`, and the
/// other line method than its own when `other_method`.
fn styled(style: &Style, lines_on: [bool; 3], other_method: bool) -> Style {
    let mut style = style.clone();
    let lines = &mut style.lines;
    if other_method {
        lines.method = match lines.method {
            LineMethod::Screen => LineMethod::Object,
            LineMethod::Object => LineMethod::Screen,
        };
    }
    for (line, on) in
        [&mut lines.silhouette, &mut lines.crease, &mut lines.material].into_iter().zip(lines_on)
    {
        line.enabled &= on;
    }
    style
}

/// A window size as a Vulkan extent.
fn extent_of(size: PhysicalSize<u32>) -> vk::Extent2D {
    vk::Extent2D { width: size.width, height: size.height }
}

/// The camera that frames the scene in an image of `extent`.
fn framing(scene: &Scene, extent: vk::Extent2D) -> Camera {
    let aspect = extent.width as f32 / extent.height.max(1) as f32;
    let fallback = || Camera::framing(&Bounds { min: glam::Vec3::ZERO, max: glam::Vec3::ONE }, 1.0);
    Camera::framing_scene(scene, aspect).unwrap_or_else(fallback)
}
