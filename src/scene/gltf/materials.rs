//! The glTF loader's materials: a glTF material as a scene [`Material`] (its base colour and
//! texture, its occlusion as `k_a`), and each texture decoded once.

use super::*;

impl<'a> Loader<'a> {
    /// The scene material of a glTF material, converted on first use, the texture coordinate
    /// set it reads, and the base colour texture's KHR_texture_transform of those coordinates.
    pub(super) fn material(
        &mut self,
        material: ::gltf::Material<'a>,
    ) -> std::result::Result<(usize, u32, Affine2), Refusal> {
        let key = material.index();
        if let Some(&known) = self.materials.get(&key) {
            return Ok(known);
        }
        let converted = match key {
            None => (Material::unpainted(), 0, Affine2::IDENTITY),
            Some(i) => {
                let name = material.name().map_or(format!("material {i}"), str::to_owned);
                let pbr = material.pbr_metallic_roughness();
                let [r, g, b, _] = pbr.base_color_factor();
                let base = pbr.base_color_texture();
                let occlusion = material.occlusion_texture();
                let transform = base.as_ref().and_then(|t| t.texture_transform());
                let set = base.as_ref().map(|t| {
                    transform.as_ref().and_then(|x| x.tex_coord()).unwrap_or(t.tex_coord())
                });
                let uv_transform = transform.map_or(Affine2::IDENTITY, |t| uv_transform(&t));
                let occlusion_set = occlusion.as_ref().map(|t| t.tex_coord());
                if let (Some(a), Some(b)) = (set, occlusion_set) {
                    if a != b {
                        let message = format!(
                            "{}: material {name}: its occlusion texture reads TEXCOORD_{b}, its \
                             base colour TEXCOORD_{a}; both read TEXCOORD_{a}",
                            self.file()
                        );
                        self.report.warn(message);
                    }
                }
                let diffuse_texture =
                    base.map(|t| t.texture()).and_then(|t| self.texture(&t, None, &name));
                let ambient_texture =
                    occlusion.map(|t| (t.texture(), t.strength())).and_then(|(t, strength)| {
                        self.texture(&t, Some(strength.clamp(0.0, 1.0)), &name)
                    });
                let material = Material {
                    name,
                    diffuse: [r, g, b].map(|c| if c.is_finite() { c.clamp(0.0, 1.0) } else { 0.0 }),
                    diffuse_texture,
                    ambient_factor: 1.0,
                    ambient_texture,
                    painted: true,
                };
                (material, set.or(occlusion_set).unwrap_or(0), uv_transform)
            }
        };
        self.scene.materials.push(converted.0);
        let known = (self.scene.materials.len() - 1, converted.1, converted.2);
        self.materials.insert(key, known);
        Ok(known)
    }

    /// The scene texture of a glTF texture: colour as it is (`occlusion` `None`), or the
    /// occlusion `1 + strength · (R − 1)` stored grey. `None`, with a warning, when its image
    /// cannot be used.
    fn texture(
        &mut self,
        texture: &::gltf::Texture<'a>,
        occlusion: Option<f32>,
        material: &str,
    ) -> Option<usize> {
        let image = texture.source();
        let key = (image.index(), occlusion.map(f32::to_bits));
        if let Some(&known) = self.textures.get(&key) {
            return known;
        }
        // The `gltf` crate's `Image::source` unwraps what its validation does not check.
        let json = &self.document.as_json().images[image.index()];
        let malformed = match (&json.buffer_view, &json.uri, &json.mime_type) {
            (Some(_), _, None) => Some("in a buffer view without its mimeType"),
            (None, None, _) => Some("with neither a buffer view nor a URI"),
            _ => None,
        };
        if let Some(reason) = malformed {
            self.report.warn(format!(
                "{}: image {} of material {material} is {reason}; the material is used without it",
                self.file(),
                image.index()
            ));
            self.textures.insert(key, None);
            return None;
        }
        let name = match image.source() {
            ::gltf::image::Source::Uri { uri, .. } if !uri.starts_with("data:") => {
                self.files.dir.join(percent_decode(uri)).display().to_string()
            }
            _ => format!("{} image {}", self.path.display(), image.index()),
        };
        let limits = *self.files.limits;
        let bytes = match image.source() {
            ::gltf::image::Source::View { view, .. } => {
                let buffer = &self.buffers[view.buffer().index()];
                let end = view.offset().checked_add(view.length());
                end.and_then(|end| buffer.get(view.offset()..end))
                    .map(<[u8]>::to_vec)
                    .ok_or_else(|| "its buffer view is out of its buffer".to_owned())
            }
            ::gltf::image::Source::Uri { uri, .. } => {
                self.files.uri_bytes(uri, limits.max_image_bytes, IMAGE_LIMIT)
            }
        };
        let loaded = bytes.and_then(|b| decode_texture(&b, name.clone(), &limits));
        let index = match loaded {
            Ok(mut decoded) => {
                if texture.sampler().mag_filter() == Some(::gltf::texture::MagFilter::Nearest) {
                    decoded.filter = Filter::Nearest;
                }
                if let Some(strength) = occlusion {
                    grey_occlusion(&mut decoded, strength);
                }
                self.scene.textures.push(decoded);
                Some(self.scene.textures.len() - 1)
            }
            Err(reason) => {
                self.report.warn(format!(
                    "{name}: texture of material {material} cannot be used ({reason}); the \
                     material is used without it"
                ));
                None
            }
        };
        self.textures.insert(key, index);
        index
    }
}

/// Turns an occlusion texture into grey `1 + strength · (R − 1)`, which the ambient
/// texture's luminance reads back.
fn grey_occlusion(texture: &mut Texture, strength: f32) {
    for texel in texture.rgba8.chunks_exact_mut(4) {
        let r = f32::from(texel[0]) / 255.0;
        let v = ((1.0 + strength * (r - 1.0)) * 255.0).round().clamp(0.0, 255.0) as u8;
        texel.copy_from_slice(&[v, v, v, 255]);
    }
}

/// KHR_texture_transform's matrix, translation × rotation × scale, as the extension defines it
/// (a rotation turns the coordinates counter-clockwise; not finite values are the identity's).
fn uv_transform(t: &::gltf::texture::TextureTransform) -> Affine2 {
    let finite = |v: [f32; 2], or: f32| Vec2::from(v.map(|x| if x.is_finite() { x } else { or }));
    let (offset, scale) = (finite(t.offset(), 0.0), finite(t.scale(), 1.0));
    let r = if t.rotation().is_finite() { t.rotation() } else { 0.0 };
    let rotation = Mat2::from_cols(Vec2::new(r.cos(), -r.sin()), Vec2::new(r.sin(), r.cos()));
    Affine2::from_translation(offset) * Affine2::from_mat2(rotation) * Affine2::from_scale(scale)
}
