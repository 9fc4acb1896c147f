//! Culling the back faces a view cannot see (`Renderer::set_cull_hidden_backs`,
//! `gongbi::scene::closure`) changes no pixel but at ties: closed meshes, a box without its lid
//! seen from below, instances (one of them mirroring), the Stanford bunny (whose caps are
//! tested on the GPU), a cup with a jagged rim seen through its notches, drawn with and
//! without the culling, give the same G-buffer and the same frame. Seen into the box, or with
//! the near plane through a mesh, the back faces are drawn.

mod common;

use glam::{Mat4, Vec3};
use gongbi::geometry::IndexedMesh;
use gongbi::gpu_scene::{BackFaces, Backs};
use gongbi::renderer::GBufferReadback;
use gongbi::scene::{Bounds, Mesh, Scene};
use gongbi::{Camera, Style};

const W: u32 = 256;
const H: u32 = 192;

/// G-buffer pixels that may differ: where a back face meets a front one at a silhouette edge,
/// their depths at a pixel beside it differ by rounding, and either may win the depth test (2
/// of 2 million G-buffer pixels of the built-in scene at 1080p). A wrong cull differs on
/// thousands.
const TIES: usize = 2;

/// Frame pixels that may differ: a tie's pixel can move a line, which the ink widens (0.1 %).
const MAX_FRAME_DIFFERENCE: usize = (W * H / 1000) as usize;

/// The frame and G-buffer of `camera`'s view of `scene`, with the culling on and off.
fn both_ways(scene: &Scene, camera: &Camera) -> [(image::RgbaImage, GBufferReadback); 2] {
    let ctx = common::context();
    let mut renderer = common::renderer(&ctx, scene, W, H, Style::gongbi());
    let mut frame = |cull: bool| {
        renderer.set_cull_hidden_backs(cull);
        let image = renderer.render(camera).unwrap();
        (image, renderer.read_gbuffer().unwrap())
    };
    let frames = [frame(true), frame(false)];
    common::assert_silent(&ctx.validation());
    frames
}

/// How many pixels differ between the two frames, and between their G-buffers (any value).
fn differing([(a, ga), (b, gb)]: &[(image::RgbaImage, GBufferReadback); 2]) -> (usize, usize) {
    let frame = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
    let gbuffer = (0..ga.surface.len())
        .filter(|&i| {
            ga.surface[i] != gb.surface[i]
                || ga.normal[i] != gb.normal[i]
                || ga.facet[i] != gb.facet[i]
                || ga.facing[i] != gb.facing[i]
                || ga.albedo[i] != gb.albedo[i]
        })
        .count();
    (frame, gbuffer)
}

/// What the view of `camera` needs of the back faces of each of `scene`'s meshes.
fn faces(scene: &Scene, camera: &Camera) -> Vec<BackFaces> {
    scene
        .meshes
        .iter()
        .map(|m| {
            let bounds = Bounds::of_points(m.placed_positions()).unwrap();
            let backs = Backs::of(m, &mut m.indices.clone());
            backs.map_or(BackFaces::Drawn, |b| b.faces(&bounds, camera))
        })
        .collect()
}

/// Whether the view of `camera` hides the back faces of each of `scene`'s meshes.
fn hidden(scene: &Scene, camera: &Camera) -> Vec<bool> {
    faces(scene, camera).iter().map(|&f| f == BackFaces::Hidden).collect()
}

/// The unit cube without its top (+z) face, counter-clockwise seen from outside.
fn lidless_box() -> Mesh {
    let corners: Vec<Vec3> = (0..8)
        .map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32))
        .map(|p| p - Vec3::splat(0.5))
        .collect();
    let quads: [[u32; 4]; 5] =
        [[0, 2, 3, 1], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let triangles: Vec<[u32; 3]> =
        quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
    gongbi::shapes::mesh("box", &IndexedMesh::from_triangles(corners, &triangles), 0).unwrap()
}

fn camera_at(eye: Vec3, up: Vec3) -> Camera {
    Camera { eye, up, near: 0.1, far: 100.0, ..common::front_camera(4.0, 35.0) }
}

#[test]
fn closed_meshes_cull_their_backs_and_draw_the_same_frame() {
    let scene = common::sphere_and_cube(1.0, 48);
    let camera = camera_at(Vec3::new(1.2, 0.8, 2.6), Vec3::Y);
    assert_eq!(hidden(&scene, &camera), [true, true], "both meshes are closed");
    let frames = both_ways(&scene, &camera);
    let (frame, gbuffer) = differing(&frames);
    assert!(gbuffer <= TIES && frame <= MAX_FRAME_DIFFERENCE, "{gbuffer} and {frame} differ");
    let covered = frames[0].1.surface.iter().filter(|s| s[0] > 0.0).count();
    assert!(covered > 5000, "only {covered} pixels of the meshes");
}

#[test]
fn the_built_in_scene_culls_its_closed_meshes_and_differs_only_at_ties() {
    let (scene, _) = gongbi::default_scene::load().unwrap();
    let camera = Camera::framing_scene(&scene, W as f32 / H as f32).unwrap();
    // Every mesh but the bud's two and the leaf's two, which close a volume only in pairs: the
    // bud's petals alternate between two materials, the leaf's veins are a material of their
    // own cut out of its cup (their backs are drawn).
    let open = |name: &str| name.starts_with("lotus") && !name.ends_with("stalk");
    for (mesh, hidden) in scene.meshes.iter().zip(hidden(&scene, &camera)) {
        println!("{}: {}", mesh.name, if hidden { "culled" } else { "drawn both ways" });
        assert_eq!(hidden, !open(&mesh.name), "{}", mesh.name);
    }
    let frames = both_ways(&scene, &camera);
    let (frame, gbuffer) = differing(&frames);
    assert!(gbuffer <= TIES, "{gbuffer} G-buffer pixels differ");
    assert!(frame <= MAX_FRAME_DIFFERENCE, "{frame} pixels differ");
}

#[test]
fn a_box_without_its_lid_keeps_its_backs_where_the_opening_shows() {
    let scene = common::one_mesh_scene(lidless_box(), Default::default(), Default::default());
    // From above, looking into the box: its inside (back faces) shows.
    let above = camera_at(Vec3::new(0.6, 0.9, 3.0), Vec3::Y);
    assert_eq!(hidden(&scene, &above), [false]);
    let frames = both_ways(&scene, &above);
    assert_eq!(differing(&frames), (0, 0));
    // The inside of the floor, the only face turned towards the eye (view space +z).
    let inside = frames[0].1.normal.iter().filter(|n| n[2] > 0.8).count();
    assert!(inside > 1000, "only {inside} pixels of the box's floor seen from inside");
    // From below, the opening faces away: nothing but the outside shows.
    let below = camera_at(Vec3::new(0.6, 0.9, -3.0), Vec3::Y);
    assert_eq!(hidden(&scene, &below), [true]);
    assert_eq!(differing(&both_ways(&scene, &below)), (0, 0));
    // The near plane through the box: the cut shows its inside.
    let cut = Camera { near: 2.8, ..below };
    assert_eq!(hidden(&scene, &cut), [false]);
}

#[test]
fn instances_cull_alike_mirrored_or_not() {
    let mut scene = common::sphere_and_cube(1.0, 32);
    scene.meshes[1].instances = vec![
        Mat4::IDENTITY,
        Mat4::from_translation(Vec3::new(0.0, 0.9, -0.6)),
        Mat4::from_translation(Vec3::new(0.2, -0.85, 0.1)) * Mat4::from_scale(Vec3::splat(-0.5)),
    ];
    let camera = camera_at(Vec3::new(1.0, 1.5, 3.2), Vec3::Y);
    assert_eq!(hidden(&scene, &camera), [true, true]);
    let (frame, gbuffer) = differing(&both_ways(&scene, &camera));
    assert!(gbuffer <= TIES && frame <= MAX_FRAME_DIFFERENCE, "{gbuffer} and {frame} differ");
}

/// A cup: a closed bottom and walls up to a crown-shaped rim (radius 1, axis y, the rim's
/// points alternately 0.5 and 0.9 high), its mouth open.
fn crown_cup() -> Mesh {
    const N: u32 = 16;
    let ring = |k: u32, y: f32| {
        let angle = k as f32 / N as f32 * std::f32::consts::TAU;
        Vec3::new(angle.cos(), y, angle.sin())
    };
    let mut positions = vec![Vec3::new(0.0, -0.5, 0.0)];
    positions.extend((0..N).map(|k| ring(k, -0.5)));
    positions.extend((0..N).map(|k| ring(k, if k % 2 == 0 { 0.5 } else { 0.9 })));
    let (bottom, top) = (|k: u32| 1 + k % N, |k: u32| 1 + N + k % N);
    let mut triangles = Vec::new();
    for k in 0..N {
        triangles.push([0, bottom(k), bottom(k + 1)]);
        triangles.push([bottom(k), top(k), bottom(k + 1)]);
        triangles.push([bottom(k + 1), top(k), top(k + 1)]);
    }
    gongbi::shapes::mesh("cup", &IndexedMesh::from_triangles(positions, &triangles), 0).unwrap()
}

/// Pixels farther than `depth`.
fn beyond(frame: &(image::RgbaImage, GBufferReadback), depth: f32) -> usize {
    frame.1.surface.iter().filter(|s| s[0] > depth).count()
}

#[test]
fn a_cup_seen_through_the_notches_of_its_rim_tests_its_cap_and_draws_its_inside() {
    let scene = common::one_mesh_scene(crown_cup(), Default::default(), Default::default());
    // Just below the rim's mean height: the notches' cap triangles face the eye, and the
    // inside of the far wall shows through them.
    let side = camera_at(Vec3::new(0.0, 0.62, 4.0), Vec3::Y);
    assert_eq!(faces(&scene, &side), [BackFaces::Tested]);
    let frames = both_ways(&scene, &side);
    let (frame, gbuffer) = differing(&frames);
    assert!(gbuffer <= TIES && frame <= MAX_FRAME_DIFFERENCE, "{gbuffer} and {frame} differ");
    // Beyond the axis (4 from the eye) only the far wall's inside can show: its outside faces
    // away.
    let inside = beyond(&frames[0], 4.0);
    assert!(inside > 100, "only {inside} pixels of the cup's inside");
    // From below, the walls hide the cap: the test draws no back face, and nothing differs.
    let below = camera_at(Vec3::new(0.0, -2.0, 4.0), Vec3::Y);
    assert_eq!(faces(&scene, &below), [BackFaces::Tested]);
    let frames = both_ways(&scene, &below);
    let (frame, gbuffer) = differing(&frames);
    assert!(gbuffer <= TIES && frame <= MAX_FRAME_DIFFERENCE, "{gbuffer} and {frame} differ");
}

#[test]
fn the_stanford_bunny_tests_its_caps_and_draws_the_same_frame_from_every_side() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/models/bunny/stanford-bunny.obj");
    if !path.exists() {
        eprintln!("skipped: {} is absent", path.display());
        return;
    }
    let (scene, _) = gongbi::obj::load_obj(&path).expect("the bunny loads");
    let framing = Camera::framing_scene(&scene, W as f32 / H as f32).unwrap();
    assert_eq!(faces(&scene, &framing), [BackFaces::Tested], "it has holes");
    let centre = framing.target;
    let distance = (framing.eye - centre).length();
    let sides = [Vec3::Z, Vec3::X, -Vec3::X, -Vec3::Z, Vec3::new(0.3, 1.0, 0.2), -Vec3::Y];
    for side in sides {
        let up = if side.y.abs() > 0.9 { Vec3::Z } else { Vec3::Y };
        let eye = centre + side.normalize() * distance;
        let camera = Camera { eye, up, ..framing };
        assert_eq!(faces(&scene, &camera), [BackFaces::Tested]);
        let (frame, gbuffer) = differing(&both_ways(&scene, &camera));
        assert!(gbuffer <= TIES, "{gbuffer} G-buffer pixels differ, seen along {side}");
        assert!(frame <= MAX_FRAME_DIFFERENCE, "{frame} pixels differ, seen along {side}");
    }
}

#[test]
fn more_holed_meshes_than_a_frame_tests_keep_their_backs() {
    // 72 lidless boxes seen from above, into their openings: more than a frame tests
    // (MAX_TESTED_DRAWS); those past them draw their back faces untested.
    const { assert!(gongbi::passes::gbuffer::MAX_TESTED_DRAWS < 72) };
    let mut scene = common::one_mesh_scene(lidless_box(), Default::default(), Default::default());
    let one = scene.meshes.pop().unwrap();
    for k in 0..72 {
        let mut mesh = one.clone();
        let offset = Vec3::new((k % 9) as f32 * 1.5 - 6.0, (k / 9) as f32 * 1.5 - 5.25, 0.0);
        mesh.vertices
            .iter_mut()
            .for_each(|v| v.position = (Vec3::from(v.position) + offset).into());
        scene.meshes.push(mesh);
    }
    let above = camera_at(Vec3::new(0.3, 0.4, 16.0), Vec3::Y);
    assert!(faces(&scene, &above).iter().all(|&f| f == BackFaces::Tested));
    let frames = both_ways(&scene, &above);
    assert_eq!(differing(&frames), (0, 0));
    let inside = frames[0].1.normal.iter().filter(|n| n[2] > 0.8).count();
    assert!(inside > 5000, "only {inside} pixels of the boxes' floors seen from inside");
}

#[test]
fn a_holed_mesh_added_between_frames_tests_its_caps_too() {
    // The crown cup added behind a scene of closed meshes: its caps are uploaded with it.
    let scene = common::sphere_and_cube(1.0, 16);
    let ctx = common::context();
    let mut renderer = common::renderer(&ctx, &scene, W, H, Style::gongbi());
    let mut cup = crown_cup();
    let place = |p: Vec3| p * 2.0 + Vec3::new(0.0, 0.0, -6.0);
    cup.vertices.iter_mut().for_each(|v| v.position = place(Vec3::from(v.position)).into());
    renderer.add_mesh(&cup).unwrap();
    let side = camera_at(Vec3::new(0.0, 1.24, 8.0), Vec3::Y);
    let mut frame = |cull: bool| {
        renderer.set_cull_hidden_backs(cull);
        let image = renderer.render(&side).unwrap();
        (image, renderer.read_gbuffer().unwrap())
    };
    let frames = [frame(true), frame(false)];
    common::assert_silent(&ctx.validation());
    let (frame, gbuffer) = differing(&frames);
    assert!(gbuffer <= TIES && frame <= MAX_FRAME_DIFFERENCE, "{gbuffer} and {frame} differ");
    // The cup's inside, through its notches: beyond its axis (14 from the eye; the sphere and
    // the cube lie within 10).
    let inside = beyond(&frames[0], 14.0);
    assert!(inside > 100, "only {inside} pixels of the cup's inside");
}
