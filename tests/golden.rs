//! Whole-frame regressions (SPEC §7): a few scenes rendered at a small size against PNGs in
//! `tests/golden/`. Metric: per channel, the absolute difference of each pixel; tolerance: no
//! pixel differs by more than 2/255 in any channel, and at most 0.1 % of pixels by more than
//! 1/255 (lavapipe renders these bit-identically run to run; the slack is for other drivers'
//! rounding, not for changed looks). On failure the test writes `NAME-actual.png` and
//! `NAME-difference.png` (differences ×32) beside the golden in `target/golden/`.
//! `GONGBI_UPDATE_GOLDEN=1 cargo test --test golden` rewrites the goldens after an intended
//! change of look: look at them before committing.

mod common;

use std::path::{Path, PathBuf};

use gongbi::{Camera, Style, View};

const W: u32 = 320;
const H: u32 = 180;

fn check(name: &str, actual: &image::RgbaImage) {
    let golden_path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden").join(format!("{name}.png"));
    if std::env::var("GONGBI_UPDATE_GOLDEN").is_ok_and(|v| v == "1") {
        actual.save(&golden_path).expect("write golden");
        return;
    }
    let golden = image::open(&golden_path)
        .unwrap_or_else(|e| {
            panic!("{}: {e} (GONGBI_UPDATE_GOLDEN=1 makes it)", golden_path.display())
        })
        .to_rgba8();
    assert_eq!(golden.dimensions(), actual.dimensions(), "{name}: size");
    let mut difference = image::RgbaImage::new(W, H);
    let (mut worst, mut over_one) = (0u8, 0usize);
    for (x, y, a) in actual.enumerate_pixels() {
        let g = golden.get_pixel(x, y);
        let d: [u8; 3] = std::array::from_fn(|c| a[c].abs_diff(g[c]));
        let max = d.into_iter().max().unwrap_or(0);
        worst = worst.max(max);
        over_one += (max > 1) as usize;
        difference.put_pixel(
            x,
            y,
            image::Rgba([
                d[0].saturating_mul(32),
                d[1].saturating_mul(32),
                d[2].saturating_mul(32),
                255,
            ]),
        );
    }
    let allowed = (W * H) as usize / 1000;
    if worst > 2 || over_one > allowed {
        let out = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/golden");
        std::fs::create_dir_all(&out).ok();
        actual.save(out.join(format!("{name}-actual.png"))).ok();
        difference.save(out.join(format!("{name}-difference.png"))).ok();
        panic!(
            "{name}: worst difference {worst}/255, {over_one} pixels over 1/255 (allowed 2/255, {allowed}); \
             wrote {}/{name}-actual.png and -difference.png",
            out.display()
        );
    }
}

fn render(name: &str, style: Style, view: View) {
    let ctx = common::context();
    let (scene, _) = gongbi::default_scene::load().unwrap();
    let camera = Camera::framing_scene(&scene, W as f32 / H as f32).unwrap();
    let mut renderer = common::renderer(&ctx, &scene, W, H, style);
    renderer.set_view(view).unwrap();
    let image = renderer.render(&camera).unwrap();
    common::assert_silent(&ctx.validation());
    check(name, &image);
}

#[test]
fn default_scene_gongbi() {
    render("default-gongbi", Style::gongbi(), View::Final);
}

#[test]
fn default_scene_paper() {
    render("default-paper", Style::paper(), View::Final);
}

#[test]
fn default_scene_lines() {
    render("default-lines", Style::gongbi(), View::Lines);
}
