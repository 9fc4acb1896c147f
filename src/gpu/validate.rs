//! What a scene must be before it is uploaded: its lights, materials and meshes checked, each
//! failure an error naming the mesh, the vertex or the value (untrusted input: never a panic
//! or a validation error later). Pure CPU: nothing of Vulkan.

use crate::error::{Error, Result};
use crate::gpu::scene::MAX_MATERIALS;
use crate::scene::{Bounds, Lights, Mesh, Scene, MAX_COORDINATE, MIN_EXTENT};

/// Checks the light counts (at most [`crate::MAX_DIRECTIONAL_LIGHTS`] directional and
/// [`crate::MAX_POINT_LIGHTS`] point lights) and that every value is finite and every intensity
/// non-negative.
pub fn validate_lights(lights: &Lights) -> Result<()> {
    let max = crate::MAX_DIRECTIONAL_LIGHTS;
    if lights.directional.len() > max {
        return Err(Error::invalid(
            "lights",
            format!("{} directional lights (at most {max})", lights.directional.len()),
        ));
    }
    if lights.point.len() > crate::MAX_POINT_LIGHTS {
        return Err(Error::invalid(
            "lights",
            format!("{} point lights (at most {})", lights.point.len(), crate::MAX_POINT_LIGHTS),
        ));
    }
    let ambient = &lights.ambient;
    let bad = |i: f32, c: &[f32; 3]| {
        !(i.is_finite() && i >= 0.0 && c.iter().all(|v| v.is_finite() && *v >= 0.0))
    };
    if bad(ambient.intensity, &ambient.color) {
        return Err(Error::invalid(
            "lights.ambient",
            "intensity and colour must be finite and ≥ 0",
        ));
    }
    for (j, light) in lights.directional.iter().enumerate() {
        let direction = glam::Vec3::from(light.direction);
        if bad(light.intensity, &light.color) || !direction.is_finite() || direction.length() < 1e-6
        {
            return Err(Error::invalid(
                format!("lights.directional[{j}]"),
                "intensity and colour must be finite and ≥ 0, direction finite and non-zero",
            ));
        }
    }
    for (j, light) in lights.point.iter().enumerate() {
        if bad(light.intensity, &light.color) || !glam::Vec3::from(light.position).is_finite() {
            return Err(Error::invalid(
                format!("lights.point[{j}]"),
                "intensity and colour must be finite and ≥ 0, position finite",
            ));
        }
    }
    Ok(())
}

/// Checks a scene for what would make the GPU read out of bounds or draw garbage.
pub fn validate(scene: &Scene) -> Result<()> {
    validate_lights(&scene.lights)?;
    if scene.materials.len() > MAX_MATERIALS {
        return Err(Error::invalid(
            "scene.materials",
            format!("{} materials (at most {MAX_MATERIALS})", scene.materials.len()),
        ));
    }
    for (i, mesh) in scene.meshes.iter().enumerate() {
        validate_mesh(mesh, &format!("mesh {i} ({})", mesh.name), scene.materials.len())?;
    }
    let drawn = scene.meshes.iter().filter(|m| !m.indices.is_empty());
    let extent = Bounds::of_points(drawn.flat_map(Mesh::placed_positions)).map(|b| b.diagonal());
    if let Some(extent) = extent.filter(|&e| e < MIN_EXTENT) {
        return Err(Error::invalid(
            "scene",
            format!("{extent:e} across (gongbi draws scenes from {MIN_EXTENT:e} across)"),
        ));
    }
    for (i, material) in scene.materials.iter().enumerate() {
        for texture in [material.diffuse_texture, material.ambient_texture].into_iter().flatten() {
            if texture >= scene.textures.len() {
                return Err(Error::invalid(
                    format!("material {i} ({})", material.name),
                    format!("texture {texture} does not exist"),
                ));
            }
        }
    }
    for texture in &scene.textures {
        let expected = texture.width as usize * texture.height as usize * 4;
        if texture.width == 0 || texture.height == 0 || texture.rgba8.len() != expected {
            return Err(Error::invalid(
                format!("texture {}", texture.name),
                format!("{}x{} with {} bytes", texture.width, texture.height, texture.rgba8.len()),
            ));
        }
    }
    Ok(())
}

/// Checks one mesh (named `what` in errors) against a scene of `materials` materials: whole
/// triangles, indices in range, an existing material, finite vertices.
pub fn validate_mesh(mesh: &Mesh, what: &str, materials: usize) -> Result<()> {
    if mesh.indices.len() % 3 != 0 {
        return Err(Error::invalid(what, "index count is not a multiple of 3"));
    }
    if let Some(&bad) = mesh.indices.iter().find(|&&ix| ix as usize >= mesh.vertices.len()) {
        return Err(Error::invalid(
            what,
            format!("index {bad} out of range ({} vertices)", mesh.vertices.len()),
        ));
    }
    if mesh.material >= materials {
        return Err(Error::invalid(what, format!("material {} does not exist", mesh.material)));
    }
    let finite = mesh.vertices.iter().all(|v| {
        v.position.iter().chain(&v.normal).chain(&v.uv).all(|c| c.is_finite())
            && v.curvature.is_finite()
    });
    if !finite {
        return Err(Error::invalid(what, "a vertex has a NaN or infinite value"));
    }
    for (i, t) in mesh.instances.iter().enumerate() {
        if let Some(problem) = crate::scene::instance_problem(t) {
            return Err(Error::invalid(
                what,
                format!(
                    "instance {i} is {problem} (it must be a finite, affine, invertible matrix)"
                ),
            ));
        }
    }
    let beyond = |p: glam::Vec3| p.abs().max_element() > MAX_COORDINATE || !p.is_finite();
    if let Some(p) = mesh.placed_positions().find(|&p| beyond(p)) {
        return Err(Error::invalid(
            what,
            format!("a vertex at {:?} lies beyond ±{MAX_COORDINATE:e}", p.to_array()),
        ));
    }
    Ok(())
}
