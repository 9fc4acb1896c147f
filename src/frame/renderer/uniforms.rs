//! The frame's uniforms and the material table, made from the style, the lights and the camera ([`crate::frame::inputs`]) for each recorded frame.

use super::*;

/// The point-light slots a frame sums: up to its last lit one (a point light of zero
/// intensity, and a slot past the scene's, adds nothing).
pub(super) fn point_slots(frame: &FrameUniforms) -> usize {
    frame.point_color.iter().rposition(|c| c[3] > 0.0).map_or(0, |j| j + 1)
}

/// The directional-light slots a frame uses: up to its last lit one.
pub(super) fn directional_slots(frame: &FrameUniforms) -> usize {
    frame.light_color.iter().rposition(|c| c[3] > 0.0).map_or(0, |j| j + 1)
}

/// Each line type's ink (linear) and width in pixels on an output `height` pixels high (0
/// when off), as the shaders take them.
pub(super) fn inks(lines: &[crate::style::LineType; 3], height: u32) -> [[f32; 4]; 3] {
    let scale = height as f32 / 1080.0;
    lines.map(|line| {
        let ink = line.ink.map(srgb_to_linear);
        let width = (line.width * scale).min(crate::style::MAX_LINE_WIDTH_PX);
        [ink[0], ink[1], ink[2], if line.enabled { width } else { 0.0 }]
    })
}

/// A material's entry of the material table on an output `height` pixels high.
pub(super) fn material_style(
    resolved: &crate::style::ResolvedMaterial,
    height: u32,
) -> MaterialStyle {
    let mut m = MaterialStyle { ink: inks(&resolved.lines, height), ..Default::default() };
    let profiles = resolved.lines.map(|l| l.profile.code() as f32);
    m.factors = [0.0, profiles[0], profiles[1], profiles[2]];
    m.interior_ink = inks(&resolved.interior, height);
    let profiles = resolved.interior.map(|l| l.profile.code() as f32);
    m.interior_profiles = [profiles[0], profiles[1], profiles[2], 0.0];
    // Unused thresholds are +inf: the shader compares against all of them.
    m.thresholds = [[f32::INFINITY; 4]; shared::MAX_STEP_LEVELS as usize / 4];
    for (i, t) in resolved.steps.thresholds.iter().enumerate() {
        m.thresholds[i / 4][i % 4] = *t;
    }
    for (i, l) in resolved.steps.levels.iter().enumerate() {
        m.levels[i / 4][i % 4] = *l;
    }
    let wash = &resolved.wash;
    let scale = height as f32 / 1080.0;
    m.wash = [
        if wash.enabled { wash.distance * scale } else { 0.0 },
        wash.strength,
        wash.curve,
        resolved.steps.feather,
    ];
    m.form = [if wash.enabled { wash.share } else { 0.0 }, 0.0, 0.0, 0.0];
    m
}

/// The nearest and farthest view depth of a box's corners.
pub(super) fn depth_range(bounds: &Bounds, view: Mat4) -> (f32, f32) {
    let mut range = (f32::MAX, f32::MIN);
    for corner in crate::scene::camera::corners(bounds) {
        let depth = -view.transform_point3(corner).z;
        range = (range.0.min(depth), range.1.max(depth));
    }
    (range.0.max(0.0), range.1)
}

impl Renderer {
    /// The shading inputs of a frame seen by `camera`: what the shading pass computes with. The
    /// lights are the style's rig where it has one, else the scene's.
    pub fn shading_inputs(&self, camera: &Camera) -> ShadingInputs {
        let view = camera.view();
        let lights = match &self.style.lights {
            Some(rig) => rig.to_lights(camera),
            None => self.scene.as_ref().map(|s| s.lights.clone()).unwrap_or_default(),
        };
        let mut inputs = ShadingInputs::new(&lights, view, &self.style);
        if let Some(scene) = &self.scene {
            inputs.material_steps =
                scene.materials.iter().map(|m| self.style.resolve(&m.name).steps).collect();
        }
        inputs
    }

    /// The edge-detection inputs of a frame seen by `camera`.
    pub fn edge_params(&self, camera: &Camera) -> EdgeParams {
        EdgeParams::new(&self.style.lines, camera, self.extent)
    }

    /// Each material's line widths in pixels at this output size (silhouette, crease,
    /// material boundary; 0 when off), by material id: what the composite draws the
    /// screen-space ink with ([`crate::check::reference::ink_coverage`]'s `widths`).
    pub fn ink_widths(&self) -> Vec<[f32; 3]> {
        self.material_table().iter().map(|m| m.ink.map(|ink| ink[3])).collect()
    }

    /// Each material's inks, linear RGB (silhouette, crease, material boundary), by material
    /// id.
    pub fn inks(&self) -> Vec<[[f32; 3]; 3]> {
        self.material_table().iter().map(|m| m.ink.map(|ink| [ink[0], ink[1], ink[2]])).collect()
    }

    pub(super) fn frame_uniforms(&self, camera: &Camera) -> FrameUniforms {
        let aspect = self.extent.width as f32 / self.extent.height as f32;
        let view = camera.view();
        let inputs = self.shading_inputs(camera);
        let mut u = FrameUniforms {
            view: view.to_cols_array_2d(),
            proj: camera.proj(aspect).to_cols_array_2d(),
            ambient: [
                inputs.ambient_color.x,
                inputs.ambient_color.y,
                inputs.ambient_color.z,
                inputs.ambient_intensity,
            ],
            extent: [self.extent.width as f32, self.extent.height as f32],
            curvature_strength: self.style.curvature_strength,
            smoothed: f32::from(self.style.shading.smoothing > 0.0),
            ..Default::default()
        };
        let lens = camera.lens(aspect);
        u.tan_half_fov = lens.half;
        u.orthographic = f32::from(lens.orthographic);
        u.host_cuts = f32::from(self.style.lines.host_cuts);
        for (j, light) in
            inputs.lights.iter().take(shared::MAX_DIRECTIONAL_LIGHTS as usize).enumerate()
        {
            u.light_dir[j] = light.direction.extend(0.0).to_array();
            u.light_color[j] = light.color.extend(light.intensity).to_array();
        }
        for (j, light) in inputs.points.iter().take(shared::MAX_POINT_LIGHTS as usize).enumerate() {
            u.point_position[j] = light.position.extend(1.0).to_array();
            u.point_color[j] = light.color.extend(light.intensity).to_array();
        }
        u.mean_light = inputs.mean_light_color().extend(1.0).to_array();
        let lines = &self.style.lines;
        u.ink = inks(&[lines.silhouette, lines.crease, lines.material], self.extent.height);
        let scale = self.extent.height as f32 / 1080.0;
        for (k, line) in lines.interior().iter().enumerate() {
            let ink = line.ink.map(srgb_to_linear);
            let width = (line.width * scale).min(crate::style::MAX_LINE_WIDTH_PX);
            u.interior_ink[k] = [ink[0], ink[1], ink[2], if line.enabled { width } else { 0.0 }];
            u.interior_params[k] = line.threshold;
        }
        u.strokes = [lines.stroke_taper * scale, lines.outer_weight, 0.0, 0.0];
        let profiles = [lines.silhouette, lines.crease, lines.material].map(|l| l.profile.code());
        u.profiles = [profiles[0] as f32, profiles[1] as f32, profiles[2] as f32, 0.0];
        let interior = lines.interior().map(|l| l.profile.code() as f32);
        u.interior_profiles = [interior[0], interior[1], interior[2], 0.0];
        let edges = self.edge_params(camera);
        u.edge_params =
            [edges.convex_limit, edges.concave_limit, edges.depth_threshold, edges.pixel_angle];
        let paper = self.style.paper_color.map(srgb_to_linear);
        u.paper = [paper[0], paper[1], paper[2], 1.0];
        let water = &self.style.water_line;
        u.water_line = [
            if water.enabled { water.width * scale } else { 0.0 },
            0.5 * self.style.widest_line(self.extent.height),
            water.variation,
            water.inner,
        ];
        // The distance view: white at twice the field's reach (a form's wash reaches past its
        // distance), or 32 px without a wash.
        let reach = self.style.distance_reach(self.extent.height);
        let washes = self.style.washes().next().is_some();
        u.distance_view = [if washes { 2.0 * reach } else { 32.0 }, 0.0, 0.0, 0.0];
        let silk = &self.style.silk;
        if let (true, Some(image)) = (silk.enabled, self.silk.as_ref().filter(|s| s.path.is_some()))
        {
            let scale = self.extent.height as f32 / 1080.0;
            u.silk_image = [image.size.0 as f32 * scale, image.size.1 as f32 * scale, 1.0, 0.0];
            u.silk_mean = [image.mean[0], image.mean[1], image.mean[2], 1.0];
        }
        if silk.enabled {
            u.silk =
                [silk.threads / self.extent.height as f32, silk.contrast, silk.slub, silk.ageing];
            u.silk_weave = [silk.irregularity, silk.stains, 0.0, 0.0];
        }
        let (near, far) = self.scene.as_ref().map_or((0.0, 1.0), |s| depth_range(&s.bounds, view));
        u.depth_range = [near, far.max(near * (1.0 + 1e-6) + f32::MIN_POSITIVE), 0.0, 0.0];
        u
    }

    /// The material table of the current style and scene: per material of the scene (at
    /// least one entry, for a renderer without a scene), its resolved style in pixels of this
    /// output size.
    pub(super) fn material_table(&self) -> Vec<MaterialStyle> {
        let fallback = [Material::default()];
        let materials = match &self.scene {
            Some(scene) if !scene.materials.is_empty() => &scene.materials[..],
            _ => &fallback[..],
        };
        material_table_of(&self.style, materials, self.extent.height)
    }

    /// Each material's ambient factor `m.k_a` as the shading pass multiplies the G-buffer's
    /// texture factor by it (the style's overrides applied, clamped to [0, 1]), by material id.
    pub fn ambient_factors(&self) -> Vec<f32> {
        self.material_table().iter().map(|m| m.factors[0]).collect()
    }
}
