//! `gongbi bench`: per-pass GPU time from timestamp queries, medians over many frames.

use gongbi::renderer::PassTimings;
use gongbi::{Camera, Renderer};

/// Frames rendered and thrown away first: lavapipe compiles each pipeline on its first draw.
const WARM_UP_FRAMES: usize = 3;

/// The median and the spread (min, max) of one quantity.
pub struct Stat {
    pub median: f64,
    pub min: f64,
    pub max: f64,
}

fn stat(mut values: Vec<f64>) -> Stat {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    let median = if n % 2 == 1 { values[n / 2] } else { (values[n / 2 - 1] + values[n / 2]) / 2.0 };
    Stat { median, min: values[0], max: values[n - 1] }
}

/// Bytes each pass must read and write per pixel: its inputs and its outputs, each once (the
/// formats in src/passes/*.rs). Their sum over the copy bandwidth is the frame's floor.
pub const PASS_BYTES_PER_PIXEL: &[(&str, f64)] = &[
    // Written only: shading, lines, view depth and paint 4 each, the depth buffer 4 (the
    // rasterisation itself has no floor here).
    ("gbuffer", 20.0),
    // Lines and view depth in, flags 4 out.
    ("edges", 12.0),
    // Flags 4 in, the line mask (1/8) and the quarter-resolution seeds (1/4) out, then six
    // floods of the seeds in and out (1/2 each) at the default reach.
    ("distance", 7.5),
    // The four G-buffer texels (the composite computes the shading), flags and ground 4 each
    // in (the seeds and the mask a fraction), the target 4 out.
    ("composite", 28.4),
];

/// The per-pass statistics of a run.
pub struct Report {
    pub passes: Vec<(&'static str, Stat)>,
    pub frame: Stat,
    pub cpu_frame: Stat,
    /// The CPU time of recording a frame's commands (`Renderer::last_record_ms`).
    pub cpu_record: Stat,
}

/// The plain Lambert forward frame of the same scene, camera and size (the baseline):
/// `frames` timed frames after the same warm-up, GPU milliseconds.
pub fn baseline(
    ctx: &gongbi::Context,
    scene: &gongbi::Scene,
    extent: ash::vk::Extent2D,
    camera: &Camera,
    frames: usize,
) -> Result<Stat, String> {
    let forward =
        gongbi::baseline::ForwardBaseline::new(ctx, scene, extent).map_err(|e| e.to_string())?;
    let mut times = Vec::with_capacity(frames.max(1));
    let mut result = Ok(());
    for i in 0..WARM_UP_FRAMES + frames.max(1) {
        match forward.frame_ms(ctx, camera) {
            Ok(ms) if i >= WARM_UP_FRAMES => times.push(ms),
            Ok(_) => {}
            Err(e) => {
                result = Err(e.to_string());
                break;
            }
        }
    }
    forward.destroy(ctx);
    result.map(|()| stat(times))
}

/// Renders `frames` frames after a warm-up and collects their timestamps, then half as many
/// with the strokes' own timestamps for their line alone; with `host_depth`,
/// each frame in a host's frame with that depth buffer ([`Renderer::render_with_depth`]).
pub fn run(
    renderer: &mut Renderer,
    camera: &Camera,
    frames: usize,
    host_depth: Option<&gongbi::HostDepthValues<'_>>,
) -> Result<Report, String> {
    let frames = frames.max(1);
    let mut timings: Vec<PassTimings> = Vec::with_capacity(frames);
    let mut cpu = Vec::with_capacity(frames);
    let mut record = Vec::with_capacity(frames);
    // The strokes' own line comes from frames of its own after the others, half as many: on a
    // CPU driver a timestamp inside a pass waits for the work before it (1-2 ms a frame on the
    // bunny), so the frames every other figure is taken from have none.
    let stroke_frames = frames.div_ceil(2);
    let mut strokes = Vec::with_capacity(stroke_frames);
    let total = WARM_UP_FRAMES + frames + stroke_frames;
    let show_progress = std::io::IsTerminal::is_terminal(&std::io::stderr());
    renderer.set_stroke_timings(false);
    for i in 0..total {
        let timing_strokes = i >= WARM_UP_FRAMES + frames;
        if i == WARM_UP_FRAMES + frames {
            renderer.set_stroke_timings(true);
        }
        let start = std::time::Instant::now();
        match host_depth {
            Some(depth) => renderer.render_with_depth(camera, None, depth).map(|_| ()),
            None => renderer.render(camera).map(|_| ()),
        }
        .map_err(|e| e.to_string())?;
        let elapsed = start.elapsed().as_secs_f64() * 1e3;
        let record_ms = renderer.last_record_ms();
        let timing = renderer.timings().map_err(|e| e.to_string())?;
        let timing = timing.ok_or("the device's queue has no timestamps")?;
        if timing_strokes {
            strokes.push(timing.strokes_ms);
        } else if i >= WARM_UP_FRAMES {
            timings.push(timing);
            cpu.push(elapsed);
            record.push(record_ms);
        }
        if show_progress {
            eprint!("\rgongbi: bench frame {}/{total}", i + 1);
        }
    }
    renderer.set_stroke_timings(false);
    if show_progress {
        eprintln!();
    }
    let of = |f: fn(&PassTimings) -> f64| stat(timings.iter().map(f).collect());
    Ok(Report {
        passes: vec![
            ("gbuffer", of(|t| t.gbuffer_ms)),
            ("shading", of(|t| t.shading_ms)),
            ("edges", of(|t| t.edges_ms)),
            ("contours", of(|t| t.contours_ms)),
            ("interior", of(|t| t.interior_ms)),
            // Within the contours' and the interior lines' times, from frames of its own.
            ("strokes", stat(strokes)),
            ("specks", of(|t| t.specks_ms)),
            ("distance", of(|t| t.distance_ms)),
            ("composite", of(|t| t.composite_ms)),
        ],
        frame: of(|t| t.frame_ms),
        cpu_frame: stat(cpu),
        cpu_record: stat(record),
    })
}
