//! Broad washes on real meshes (SPEC §5): the shading field smoothed over the surface turns a
//! scanned surface's confetti back into the bands of the smooth shape, and leaves the lines and
//! the paper preset alone.

mod common;

use gongbi::scene::{Lights, Material};
use gongbi::style::Shading;
use gongbi::{bands, Style};

/// A unit sphere (an icosphere-like UV sphere of 96 × 48 segments, without normals: the loader
/// makes them, as for a scan), its radius displaced by `amplitude` times a sum of 400 small
/// bumps at seeded directions, each about 4° across: a scan's noise.
fn sphere(amplitude: f32) -> gongbi::scene::Mesh {
    let bumps = common::scan_bumps();
    common::displaced_sphere("sphere", 96, 48, |d| 1.0 + amplitude * common::scan_noise(&bumps, d))
}

fn band_regions(mesh: gongbi::scene::Mesh, style: Style) -> bands::BandQuality {
    let ctx = common::context();
    let scene = common::one_mesh_scene(mesh, Material::default(), Lights::default());
    let mut renderer = common::renderer(&ctx, &scene, 256, 256, style);
    let camera = common::front_camera(3.2, 45.0);
    let quality = bands::measure(&mut renderer, &camera).unwrap();
    drop(renderer);
    common::assert_silent(&ctx.validation());
    quality
}

#[test]
fn a_bumpy_sphere_gets_the_bands_of_the_smooth_one() {
    let smooth = band_regions(sphere(0.0), Style::gongbi());
    let unsmoothed = Style { shading: Shading { smoothing: 0.0 }, ..Style::gongbi() };
    let raw = band_regions(sphere(0.03), unsmoothed);
    let smoothed = band_regions(sphere(0.03), Style::gongbi());
    eprintln!("smooth {smooth:?}\nbumpy, unsmoothed {raw:?}\nbumpy, smoothed {smoothed:?}");
    // The smooth sphere under one light: its five bands, and slivers where they meet the
    // outline (the same on every sphere here).
    // The bumps cut the bands into confetti when the field is the scan's own...
    assert!(raw.regions >= smooth.regions + 30, "{raw:?} vs {smooth:?}");
    assert!(raw.boundary_px * 2 >= smooth.boundary_px * 3, "{raw:?} vs {smooth:?}");
    // ... and smoothed at the preset's scale the bands are the smooth sphere's: the same
    // number of regions within 3, the boundary's length within 10 %.
    assert!(smoothed.regions.abs_diff(smooth.regions) <= 3, "{smoothed:?} vs {smooth:?}");
    let ratio = smoothed.boundary_px as f64 / smooth.boundary_px as f64;
    assert!((0.9..1.1).contains(&ratio), "boundary {ratio}: {smoothed:?} vs {smooth:?}");
}

/// The smoothing is the shading's alone: the facet normals, the silhouette test's n·v and so
/// every edge flag are the same whatever it is, while the shading normals change.
#[test]
fn smoothing_moves_no_line() {
    let ctx = common::context();
    let scene = common::one_mesh_scene(sphere(0.03), Material::default(), Lights::default());
    let camera = common::front_camera(3.2, 45.0);
    let frame = |smoothing: f32| {
        let style = Style { shading: Shading { smoothing }, ..Style::gongbi() };
        let mut renderer = common::renderer(&ctx, &scene, 192, 192, style);
        renderer.render(&camera).unwrap();
        (renderer.read_edges().unwrap(), renderer.read_gbuffer().unwrap())
    };
    let (raw_flags, raw) = frame(0.0);
    let (smooth_flags, smooth) = frame(0.1);
    assert_eq!(raw_flags, smooth_flags, "the lines moved");
    assert_eq!(raw.facet, smooth.facet);
    assert_eq!(raw.facing, smooth.facing);
    let moved = raw.normal.iter().zip(&smooth.normal).filter(|(a, b)| a != b).count();
    assert!(moved > 10_000, "only {moved} shading normals changed");
    assert!(raw_flags.iter().any(|&f| f != 0));
    common::assert_silent(&ctx.validation());
}
