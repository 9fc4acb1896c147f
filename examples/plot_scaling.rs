//! Draws `docs/bench-scaling.png` from `docs/bench-scaling.jsonl` (the `gongbi bench --json`
//! lines `scripts/bench-scaling.sh` writes): frame time against triangles at 1920×1080 (log
//! scale) and against pixels for the built-in scene, the gongbi frame beside the forward
//! baseline of the same runs. Plain PNG from the `image` crate with a built-in 5×7 font, so it
//! needs nothing else installed:
//!
//! ```text
//! cargo run --release --example plot_scaling -- docs/bench-scaling.jsonl docs/bench-scaling.png
//! ```
//!
//! With `--load`, draws `docs/bench-load.png` from `docs/bench-load.jsonl` (what
//! `scripts/bench-load.sh` writes): the load rate (MB of file a second) against the file's
//! size, OBJ beside binary glTF; a flat line is a load time linear in the size.
//!
//! ```text
//! cargo run --release --example plot_scaling -- --load docs/bench-load.jsonl docs/bench-load.png
//! ```

use image::{Rgb, RgbImage};

/// One `gongbi bench --json` line, the fields plotted.
struct Run {
    width: f64,
    height: f64,
    triangles: f64,
    frame_ms: f64,
    baseline_ms: f64,
    gbuffer_ms: f64,
    device: String,
}

fn parse(line: &str) -> Result<Run, String> {
    let json: serde_json::Value = serde_json::from_str(line).map_err(|e| e.to_string())?;
    let number = |key: &str| json[key].as_f64().ok_or_else(|| format!("no {key} in {line}"));
    Ok(Run {
        width: number("width")?,
        height: number("height")?,
        triangles: number("triangles")?,
        frame_ms: number("frame_ms")?,
        baseline_ms: number("baseline_forward_ms")?,
        gbuffer_ms: json["passes"]["gbuffer"].as_f64().unwrap_or(f64::NAN),
        device: json["device"].as_str().unwrap_or("?").to_string(),
    })
}

const WHITE: Rgb<u8> = Rgb([255, 255, 255]);
const INK: Rgb<u8> = Rgb([40, 32, 28]);
const GRID: Rgb<u8> = Rgb([225, 222, 215]);
const GONGBI: Rgb<u8> = Rgb([178, 34, 34]);
const FORWARD: Rgb<u8> = Rgb([30, 90, 160]);
const GBUFFER: Rgb<u8> = Rgb([110, 140, 60]);

/// 5×7 glyphs, rows top to bottom, `#` set.
const FONT: &[(char, &str)] = &[
    ('0', " ### |#   #|#  ##|# # #|##  #|#   #| ### "),
    ('1', "  #  | ##  |  #  |  #  |  #  |  #  | ### "),
    ('2', " ### |#   #|    #|   # |  #  | #   |#####"),
    ('3', "#####|   # |  #  |   # |    #|#   #| ### "),
    ('4', "   # |  ## | # # |#  # |#####|   # |   # "),
    ('5', "#####|#    |#### |    #|    #|#   #| ### "),
    ('6', "  ## | #   |#    |#### |#   #|#   #| ### "),
    ('7', "#####|    #|   # |  #  | #   | #   | #   "),
    ('8', " ### |#   #|#   #| ### |#   #|#   #| ### "),
    ('9', " ### |#   #|#   #| ####|    #|   # | ##  "),
    ('A', " ### |#   #|#   #|#####|#   #|#   #|#   #"),
    ('B', "#### |#   #|#   #|#### |#   #|#   #|#### "),
    ('C', " ### |#   #|#    |#    |#    |#   #| ### "),
    ('D', "#### |#   #|#   #|#   #|#   #|#   #|#### "),
    ('E', "#####|#    |#    |#### |#    |#    |#####"),
    ('F', "#####|#    |#    |#### |#    |#    |#    "),
    ('G', " ### |#   #|#    |# ###|#   #|#   #| ####"),
    ('H', "#   #|#   #|#   #|#####|#   #|#   #|#   #"),
    ('I', " ### |  #  |  #  |  #  |  #  |  #  | ### "),
    ('J', "  ###|   # |   # |   # |   # |#  # | ##  "),
    ('K', "#   #|#  # |# #  |##   |# #  |#  # |#   #"),
    ('L', "#    |#    |#    |#    |#    |#    |#####"),
    ('M', "#   #|## ##|# # #|# # #|#   #|#   #|#   #"),
    ('N', "#   #|#   #|##  #|# # #|#  ##|#   #|#   #"),
    ('O', " ### |#   #|#   #|#   #|#   #|#   #| ### "),
    ('P', "#### |#   #|#   #|#### |#    |#    |#    "),
    ('Q', " ### |#   #|#   #|#   #|# # #|#  # | ## #"),
    ('R', "#### |#   #|#   #|#### |# #  |#  # |#   #"),
    ('S', " ####|#    |#    | ### |    #|    #|#### "),
    ('T', "#####|  #  |  #  |  #  |  #  |  #  |  #  "),
    ('U', "#   #|#   #|#   #|#   #|#   #|#   #| ### "),
    ('V', "#   #|#   #|#   #|#   #|#   #| # # |  #  "),
    ('W', "#   #|#   #|#   #|# # #|# # #|# # #| # # "),
    ('X', "#   #|#   #| # # |  #  | # # |#   #|#   #"),
    ('Y', "#   #|#   #| # # |  #  |  #  |  #  |  #  "),
    ('Z', "#####|    #|   # |  #  | #   |#    |#####"),
    ('.', "     |     |     |     |     | ##  | ##  "),
    (',', "     |     |     |     | ##  |  #  | #   "),
    (':', "     | ##  | ##  |     | ##  | ##  |     "),
    (';', "     | ##  | ##  |     | ##  |  #  | #   "),
    ('-', "     |     |     |#####|     |     |     "),
    ('/', "    #|    #|   # |  #  | #   |#    |#    "),
    ('(', "   # |  #  | #   | #   | #   |  #  |   # "),
    (')', " #   |  #  |   # |   # |   # |  #  | #   "),
    ('%', "##   |##  #|   # |  #  | #   |#  ##|   ##"),
    ('=', "     |     |#####|     |#####|     |     "),
];

struct Canvas {
    image: RgbImage,
}

impl Canvas {
    fn dot(&mut self, x: i64, y: i64, color: Rgb<u8>) {
        if x >= 0 && y >= 0 && (x as u32) < self.image.width() && (y as u32) < self.image.height() {
            self.image.put_pixel(x as u32, y as u32, color);
        }
    }

    fn rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, color: Rgb<u8>) {
        for y in y0.min(y1)..=y0.max(y1) {
            for x in x0.min(x1)..=x0.max(x1) {
                self.dot(x, y, color);
            }
        }
    }

    /// A line `thickness` pixels wide.
    fn line(&mut self, (x0, y0): (f64, f64), (x1, y1): (f64, f64), thickness: i64, color: Rgb<u8>) {
        let steps = (x1 - x0).abs().max((y1 - y0).abs()).ceil().max(1.0) as i64;
        for i in 0..=steps {
            let t = i as f64 / steps as f64;
            let (x, y) = (x0 + (x1 - x0) * t, y0 + (y1 - y0) * t);
            let (x, y) = (x.round() as i64, y.round() as i64);
            let r = thickness / 2;
            self.rect(x - r, y - r, x - r + thickness - 1, y - r + thickness - 1, color);
        }
    }

    /// Text, upper-cased, `scale` pixels a font dot; `anchor` 0 left, 0.5 centre, 1 right.
    fn text(&mut self, x: i64, y: i64, text: &str, scale: i64, anchor: f64, color: Rgb<u8>) {
        let width = text.chars().count() as i64 * 6 * scale;
        let mut pen = x - (width as f64 * anchor) as i64;
        for c in text.chars().map(|c| c.to_ascii_uppercase()) {
            if let Some((_, glyph)) = FONT.iter().find(|(g, _)| *g == c) {
                for (row, bits) in glyph.split('|').enumerate() {
                    for (col, bit) in bits.chars().enumerate() {
                        if bit == '#' {
                            let (gx, gy) = (pen + col as i64 * scale, y + row as i64 * scale);
                            self.rect(gx, gy, gx + scale - 1, gy + scale - 1, color);
                        }
                    }
                }
            }
            pen += 6 * scale;
        }
    }
}

/// Tick values from 0 covering `max`: about five, at 1, 2 or 5 times a power of ten.
fn ticks(max: f64) -> Vec<f64> {
    let raw = max / 5.0;
    let power = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * power).find(|s| *s >= raw).unwrap_or(power);
    (0..).map(|i| i as f64 * step).take_while(|v| *v <= max * 1.0001).collect()
}

/// A named, coloured line through (x, y) points.
type Series<'a> = (&'a str, Rgb<u8>, Vec<(f64, f64)>);

/// One panel: series of (x, y) points over a frame at `origin` of `size` pixels.
struct Panel<'a> {
    origin: (i64, i64),
    size: (i64, i64),
    title: &'a str,
    x_label: &'a str,
    /// x positions (data units, after any log) and their labels.
    x_ticks: Vec<(f64, String)>,
    x_range: (f64, f64),
    series: Vec<Series<'a>>,
}

fn draw(canvas: &mut Canvas, panel: &Panel) {
    let (left, top) = panel.origin;
    let (w, h) = panel.size;
    let y_max = panel.series.iter().flat_map(|s| s.2.iter().map(|p| p.1)).fold(0.0, f64::max);
    let y_ticks = ticks(y_max * 1.08);
    let y_top = y_ticks.last().copied().unwrap_or(1.0).max(y_max * 1.08);
    let px = |x: f64| {
        left as f64 + (x - panel.x_range.0) / (panel.x_range.1 - panel.x_range.0) * w as f64
    };
    let py = |y: f64| (top + h) as f64 - y / y_top * h as f64;
    for &y in &y_ticks {
        let yy = py(y).round() as i64;
        canvas.rect(left, yy, left + w, yy, GRID);
        canvas.text(left - 8, yy - 7, &format!("{y}"), 2, 1.0, INK);
    }
    for (x, label) in &panel.x_ticks {
        let xx = px(*x).round() as i64;
        canvas.rect(xx, top, xx, top + h, GRID);
        canvas.text(xx, top + h + 10, label, 2, 0.5, INK);
    }
    canvas.rect(left, top, left + 1, top + h, INK);
    canvas.rect(left, top + h - 1, left + w, top + h, INK);
    canvas.text(left + w / 2, top - 44, panel.title, 2, 0.5, INK);
    canvas.text(left + w / 2, top + h + 34, panel.x_label, 2, 0.5, INK);
    canvas.text(left, top - 20, "ms", 2, 0.5, INK);
    for (i, (name, color, points)) in panel.series.iter().enumerate() {
        for pair in points.windows(2) {
            let (a, b) = ((px(pair[0].0), py(pair[0].1)), (px(pair[1].0), py(pair[1].1)));
            canvas.line(a, b, 3, *color);
        }
        for &(x, y) in points {
            let (x, y) = (px(x).round() as i64, py(y).round() as i64);
            canvas.rect(x - 4, y - 4, x + 4, y + 4, *color);
        }
        let ly = top + 12 + i as i64 * 22;
        canvas.rect(left + 16, ly + 2, left + 40, ly + 8, *color);
        canvas.text(left + 50, ly - 2, name, 2, 0.0, INK);
    }
}

/// `--load`: the load rate against the file size, one series per format.
fn plot_load(input: &str, output: &str) -> Result<(), String> {
    let text = std::fs::read_to_string(input).map_err(|e| format!("{input}: {e}"))?;
    let mut points: Vec<(String, f64, f64, String)> = Vec::new();
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let json: serde_json::Value = serde_json::from_str(line).map_err(|e| e.to_string())?;
        let format = json["format"].as_str().unwrap_or("?").to_string();
        let bytes = json["bytes"].as_f64().ok_or("no bytes")?;
        let load_ms = json["bench"]["load_ms"].as_f64().ok_or("no load_ms")?;
        let device = json["bench"]["device"].as_str().unwrap_or("?").to_string();
        points.push((format, bytes, load_ms, device));
    }
    if points.is_empty() {
        return Err(format!("{input}: no runs"));
    }
    let mb = |b: f64| b / 1e6;
    let series = |format: &str| -> Vec<(f64, f64)> {
        let mut p: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.0 == format)
            .map(|p| (mb(p.1).log10(), mb(p.1) / (p.2 / 1e3)))
            .collect();
        p.sort_by(|a, b| a.0.total_cmp(&b.0));
        p
    };
    let (lo, hi) = points.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
        (lo.min(mb(p.1).log10()), hi.max(mb(p.1).log10()))
    });
    let ticks = (lo.floor() as i32..=hi.ceil() as i32)
        .map(|e| (f64::from(e), format!("{}MB", 10f64.powi(e))))
        .filter(|(x, _)| *x >= lo - 0.5 && *x <= hi + 0.5)
        .collect();
    let mut canvas = Canvas { image: RgbImage::from_pixel(760, 620, WHITE) };
    let panel = Panel {
        origin: (110, 90),
        size: (580, 400),
        title: "load rate against file size",
        x_label: "file size (log scale)",
        x_ticks: ticks,
        x_range: (lo - 0.3, hi + 0.3),
        series: vec![
            ("OBJ, MB/s", GONGBI, series("obj")),
            ("binary glTF, MB/s", FORWARD, series("glb")),
        ],
    };
    draw(&mut canvas, &panel);
    // The panel's axis says ms: this one is MB/s.
    canvas.rect(90, 66, 140, 82, WHITE);
    canvas.text(110, 70, "MB/s", 2, 0.5, INK);
    canvas.text(380, 590, &format!("parse and preprocess; {}", points[0].3), 2, 0.5, INK);
    canvas.image.save(output).map_err(|e| format!("{output}: {e}"))?;
    println!("{output}: {} runs", points.len());
    Ok(())
}

fn main() -> Result<(), String> {
    let mut args = std::env::args().skip(1).peekable();
    if args.peek().map(String::as_str) == Some("--load") {
        args.next();
        let input = args.next().unwrap_or_else(|| "docs/bench-load.jsonl".into());
        let output = args.next().unwrap_or_else(|| "docs/bench-load.png".into());
        return plot_load(&input, &output);
    }
    let input = args.next().unwrap_or_else(|| "docs/bench-scaling.jsonl".into());
    let output = args.next().unwrap_or_else(|| "docs/bench-scaling.png".into());
    let text = std::fs::read_to_string(&input).map_err(|e| format!("{input}: {e}"))?;
    let runs: Vec<Run> =
        text.lines().filter(|l| !l.trim().is_empty()).map(parse).collect::<Result<_, _>>()?;
    if runs.is_empty() {
        return Err(format!("{input}: no runs"));
    }

    // Against triangles: every 1080p run, by triangle count.
    let mut by_triangles: Vec<&Run> =
        runs.iter().filter(|r| r.width == 1920.0 && r.height == 1080.0).collect();
    by_triangles.sort_by(|a, b| a.triangles.total_cmp(&b.triangles));
    by_triangles.dedup_by(|a, b| a.triangles == b.triangles);
    // Against pixels: the model measured at more than one size.
    let model = runs
        .iter()
        .map(|r| r.triangles)
        .find(|&t| runs.iter().filter(|r| r.triangles == t).count() > 1)
        .unwrap_or(runs[0].triangles);
    let mut by_pixels: Vec<&Run> = runs.iter().filter(|r| r.triangles == model).collect();
    by_pixels.sort_by(|a, b| (a.width * a.height).total_cmp(&(b.width * b.height)));

    let mut canvas = Canvas { image: RgbImage::from_pixel(1400, 620, WHITE) };
    let series = |runs: &[&Run], x: &dyn Fn(&Run) -> f64, y: &dyn Fn(&Run) -> f64| {
        runs.iter().map(|r| (x(r), y(r))).collect::<Vec<_>>()
    };
    let log_t = |r: &Run| r.triangles.log10();
    let t_range = (
        by_triangles.first().map_or(3.0, |r| log_t(r)),
        by_triangles.last().map_or(7.0, |r| log_t(r)),
    );
    let t_range = (t_range.0 - 0.15, t_range.1 + 0.15);
    let short = |n: f64| match n {
        n if n >= 1e6 => format!("{:.2}M", n / 1e6),
        n => format!("{:.0}K", n / 1e3),
    };
    let triangles = Panel {
        origin: (110, 90),
        size: (540, 400),
        title: "frame time against triangles, 1920x1080",
        x_label: "triangles (log scale)",
        x_ticks: by_triangles.iter().map(|r| (log_t(r), short(r.triangles))).collect(),
        x_range: t_range,
        series: vec![
            ("gongbi frame", GONGBI, series(&by_triangles, &log_t, &|r| r.frame_ms)),
            ("g-buffer pass", GBUFFER, series(&by_triangles, &log_t, &|r| r.gbuffer_ms)),
            ("forward baseline", FORWARD, series(&by_triangles, &log_t, &|r| r.baseline_ms)),
        ],
    };
    let mpx = |r: &Run| r.width * r.height / 1e6;
    let p_max = by_pixels.last().map_or(9.0, |r| mpx(r));
    let pixels = Panel {
        origin: (800, 90),
        size: (540, 400),
        title: &format!("frame time against pixels, {} triangles", short(model)),
        x_label: "megapixels",
        x_ticks: by_pixels.iter().map(|r| (mpx(r), format!("{}p", r.height))).collect(),
        x_range: (0.0, p_max * 1.08),
        series: vec![
            ("gongbi frame", GONGBI, series(&by_pixels, &mpx, &|r| r.frame_ms)),
            ("forward baseline", FORWARD, series(&by_pixels, &mpx, &|r| r.baseline_ms)),
        ],
    };
    draw(&mut canvas, &triangles);
    draw(&mut canvas, &pixels);
    let device = format!("gpu timestamps, medians; {}", runs[0].device);
    canvas.text(700, 590, &device, 2, 0.5, INK);
    canvas.image.save(&output).map_err(|e| format!("{output}: {e}"))?;
    println!(
        "{output}: {} runs against triangles, {} against pixels",
        by_triangles.len(),
        by_pixels.len()
    );
    Ok(())
}
