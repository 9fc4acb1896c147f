//! The composite's classes (src/passes/classes.rs) change no pixel: every style, view and size
//! draws the same bytes with the classes as with one pipeline that computes every pixel. A
//! pixel the near runs missed would lose its ink or its water line and differ here.

mod common;

use std::path::Path;

use gongbi::style::Background;
use gongbi::{Camera, Style, View};

/// A style from a style file's text.
fn style(text: &str) -> Style {
    Style::from_toml(text, Path::new("test.toml")).expect("the style reads")
}

/// Renders `view` of the built-in scene with and without the classes, and asserts that the
/// frames are identical and that something was inked.
fn same_with_and_without_classes(style: Style, view: View, width: u32, height: u32, what: &str) {
    let ctx = common::context();
    let (scene, _) = gongbi::default_scene::load().expect("the built-in scene");
    let mut bare = style.clone();
    for line in [&mut bare.lines.silhouette, &mut bare.lines.crease, &mut bare.lines.material] {
        line.enabled = false;
    }
    for line in [&mut bare.lines.suggestive, &mut bare.lines.ridge, &mut bare.lines.valley] {
        line.enabled = false;
    }
    let mut renderer = common::renderer(&ctx, &scene, width, height, style);
    renderer.set_view(view).unwrap();
    let camera = Camera::framing_scene(&scene, width as f32 / height as f32).expect("a camera");
    let classed = renderer.render(&camera).unwrap();
    renderer.set_composite_classes(false).unwrap();
    let whole = renderer.render(&camera).unwrap();
    renderer.set_composite_classes(true).unwrap();
    let again = renderer.render(&camera).unwrap();
    let differing = classed.pixels().zip(whole.pixels()).filter(|(a, b)| a != b).count();
    assert_eq!(differing, 0, "{what}: {differing} pixels differ with the classes");
    assert!(again == classed, "{what}: the classes again draw another frame");
    // The frame has ink: pixels darker, or in the lines view other, by more than 20/255 in some
    // channel than in the same frame with every line type off.
    renderer.set_style(bare).unwrap();
    let uninked = renderer.render(&camera).unwrap();
    let inked = classed
        .pixels()
        .zip(uninked.pixels())
        .filter(|(p, q)| match view {
            View::Lines => (0..3).any(|k| p[k].abs_diff(q[k]) > 20),
            _ => (0..3).any(|k| u16::from(p[k]) + 20 < u16::from(q[k])),
        })
        .count();
    // (At 97 px high a line is a fifth of a pixel wide, and the silk of the water line lies
    // under its anti-aliased edge: a few dozen pixels.)
    assert!(inked > 30, "{what}: only {inked} inked pixels");
    common::assert_silent(&ctx.validation());
}

#[test]
fn the_gongbi_preset_draws_the_same_frame_with_classes() {
    same_with_and_without_classes(Style::gongbi(), View::Final, 320, 180, "gongbi");
    // Sizes that are not whole blocks of the mask (8 x 4) leave partial runs at the edges.
    same_with_and_without_classes(Style::gongbi(), View::Final, 203, 97, "gongbi 203x97");
}

#[test]
fn the_paper_preset_and_the_lines_view_draw_the_same_frame_with_classes() {
    same_with_and_without_classes(Style::paper(), View::Final, 320, 180, "paper");
    same_with_and_without_classes(Style::gongbi(), View::Lines, 257, 143, "lines view");
}

#[test]
fn object_space_lines_draw_the_same_frame_with_classes() {
    // With object-space lines the ink mask comes from the contour and interior coverage, every
    // texel (the edge pass does not run): the built-in scene's per-material inks, its heavier
    // outer contour and the water line along them, in the painting and in the lines view.
    let object = || {
        Style::load(Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/assets/styles/object-lines.toml"
        )))
        .expect("the shipped style reads")
    };
    same_with_and_without_classes(object(), View::Final, 320, 180, "object lines");
    same_with_and_without_classes(object(), View::Final, 203, 97, "object lines 203x97");
    same_with_and_without_classes(object(), View::Lines, 257, 143, "object lines, lines view");
}

#[test]
fn wide_lines_a_wide_water_line_and_a_transparent_ground_draw_the_same_frame() {
    // The widest ink window (radius 3) and water-line window (4): the runs' widest reach.
    let wide = style(
        "preset = \"gongbi\"\n[lines.silhouette]\nwidth = 4.0\n[water_line]\nwidth = 3.0\n\
         variation = 1.0\n",
    );
    same_with_and_without_classes(wide, View::Final, 400, 300, "wide lines");
    let mut transparent = Style::gongbi();
    transparent.background = Background::Transparent;
    same_with_and_without_classes(transparent, View::Final, 320, 180, "transparent ground");
}

#[test]
fn a_moved_camera_leaves_no_trace_of_the_frame_before() {
    // The ground is painted once and copied under each frame: what the model covered in the
    // first frame must be ground again in the second.
    let ctx = common::context();
    let (scene, _) = gongbi::default_scene::load().expect("the built-in scene");
    let (width, height) = (240, 160);
    let mut renderer = common::renderer(&ctx, &scene, width, height, Style::gongbi());
    let first = Camera::framing_scene(&scene, width as f32 / height as f32).expect("a camera");
    let mut second = first;
    second.eye = first.target + glam::Quat::from_rotation_y(0.9) * (first.eye - first.target);
    second.eye.x += 0.4 * (first.eye - first.target).length();
    renderer.render(&first).unwrap();
    let moved = renderer.render(&second).unwrap();
    renderer.set_composite_classes(false).unwrap();
    let whole = renderer.render(&second).unwrap();
    let differing = moved.pixels().zip(whole.pixels()).filter(|(a, b)| a != b).count();
    assert_eq!(differing, 0, "{differing} pixels differ after the camera moved");
    common::assert_silent(&ctx.validation());
}
