//! The images whose size is the output's, made together, and the call that resizes them.

use super::*;

pub(super) fn check_extent(ctx: &Context, extent: vk::Extent2D) -> Result<()> {
    let max = ctx.info().max_image_dimension_2d;
    if extent.width == 0 || extent.height == 0 || extent.width > max || extent.height > max {
        return Err(Error::invalid(
            "output size",
            format!("{}x{} (each side 1 to {max})", extent.width, extent.height),
        ));
    }
    // Before anything is allocated: the images of this size must fit the device's memory.
    let needed = sized_bytes(extent);
    let available = ctx.info().device_memory_bytes;
    if available > 0 && needed > available {
        return Err(Error::invalid(
            "output size",
            format!(
                "{}x{} needs {:.1} GB of images, the device has {:.1} GB",
                extent.width,
                extent.height,
                needed as f64 / 1e9,
                available as f64 / 1e9
            ),
        ));
    }
    Ok(())
}

/// The bytes of a texel of the formats the renderer's images use.
pub(super) fn texel_bytes(format: vk::Format) -> u64 {
    match format {
        vk::Format::R8_UNORM => 1,
        vk::Format::R16G16B16A16_SFLOAT
        | vk::Format::R32G32_SFLOAT
        | vk::Format::D32_SFLOAT_S8_UINT => 8,
        _ => 4,
    }
}

/// The bytes of every image and buffer whose size follows the output's, at `extent`: the
/// passes' images and [`Renderer::render`]'s target and readback.
pub fn sized_bytes(extent: vk::Extent2D) -> u64 {
    let formats = gbuffer::COLOR_FORMATS.into_iter().chain([
        vk::Format::D32_SFLOAT_S8_UINT,
        shading::SHADED_FORMAT,
        edges::EDGES_FORMAT,
        ground::GROUND_FORMAT,
        contours::CONTOURS_FORMAT,
        contours::CENTRES_FORMAT,
        interior::INTERIOR_FORMAT,
        vk::Format::R8G8B8A8_SRGB,
    ]);
    // The readback buffer of `render`: 4 bytes a pixel.
    let per_pixel: u64 = formats.map(texel_bytes).sum::<u64>() + 4;
    // The distance field: two quarter-resolution seed images and the line mask, 4 bytes a
    // texel each.
    let quarter = distance::seeds_extent(extent);
    let mask = distance::mask_extent(extent);
    let field = 4
        * (2 * u64::from(quarter.width) * u64::from(quarter.height)
            + u64::from(mask.width) * u64::from(mask.height));
    per_pixel * u64::from(extent.width) * u64::from(extent.height) + field
}

/// The images whose size is the output's, made together: a resize gets all of them or, on a
/// failure, changes nothing.
pub(super) struct SizedImages {
    pub(super) gbuffer: GBuffer,
    pub(super) shaded: Image,
    pub(super) edges: edges::EdgeImages,
    pub(super) ground: Image,
    pub(super) distance: DistanceImages,
    pub(super) contours: contours::ContourImages,
    pub(super) interior: Image,
    pub(super) specks: Image,
    pub(super) classes: ClassImages,
}

/// [`SizedImages`] as they are made, for the cleanup of a failed [`SizedImages::create`].
#[derive(Default)]
pub(super) struct PartialImages {
    pub(super) gbuffer: Option<GBuffer>,
    pub(super) shaded: Option<Image>,
    pub(super) edges: Option<edges::EdgeImages>,
    pub(super) ground: Option<Image>,
    pub(super) distance: Option<DistanceImages>,
    pub(super) contours: Option<contours::ContourImages>,
    pub(super) interior: Option<Image>,
    pub(super) specks: Option<Image>,
    pub(super) classes: Option<ClassImages>,
}

impl PartialImages {
    pub(super) fn destroy(self, ctx: &Context) {
        if let Some(gbuffer) = self.gbuffer {
            gbuffer::destroy_images(ctx, gbuffer);
        }
        for image in [self.shaded, self.ground, self.interior, self.specks].into_iter().flatten() {
            ctx.destroy_image(image);
        }
        if let Some(edges) = self.edges {
            edges.destroy(ctx);
        }
        if let Some(distance) = self.distance {
            distance.destroy(ctx);
        }
        if let Some(contours) = self.contours {
            contours.destroy(ctx);
        }
        if let Some(classes) = self.classes {
            classes.destroy(ctx);
        }
    }
}

impl SizedImages {
    pub(super) fn create(ctx: &Context, extent: vk::Extent2D) -> Result<Self> {
        let mut made = PartialImages::default();
        let result = (|| {
            made.gbuffer = Some(gbuffer::create_images(ctx, extent)?);
            made.shaded = Some(shading::create_image(ctx, extent)?);
            made.edges = Some(edges::create_images(ctx, extent)?);
            made.ground = Some(ground::create_image(ctx, extent)?);
            made.distance = Some(distance::create_images(ctx, extent)?);
            made.contours = Some(contours::create_images(ctx, extent)?);
            made.interior = Some(interior::create_image(ctx, extent)?);
            made.specks = Some(specks::create_masks(ctx, extent)?);
            made.classes = Some(classes::create_images(ctx, extent)?);
            Ok(())
        })();
        match (result, made) {
            (
                Ok(()),
                PartialImages {
                    gbuffer: Some(gbuffer),
                    shaded: Some(shaded),
                    edges: Some(edges),
                    ground: Some(ground),
                    distance: Some(distance),
                    contours: Some(contours),
                    interior: Some(interior),
                    specks: Some(specks),
                    classes: Some(classes),
                },
            ) => Ok(SizedImages {
                gbuffer,
                shaded,
                edges,
                ground,
                distance,
                contours,
                interior,
                specks,
                classes,
            }),
            (result, made) => {
                made.destroy(ctx);
                Err(result.err().unwrap_or_else(|| Error::invalid("images", "not all made")))
            }
        }
    }

    pub(super) fn destroy(self, ctx: &Context) {
        let SizedImages {
            gbuffer,
            shaded,
            edges,
            ground,
            distance,
            contours,
            interior,
            specks,
            classes,
        } = self;
        PartialImages {
            gbuffer: Some(gbuffer),
            shaded: Some(shaded),
            edges: Some(edges),
            ground: Some(ground),
            distance: Some(distance),
            contours: Some(contours),
            interior: Some(interior),
            specks: Some(specks),
            classes: Some(classes),
        }
        .destroy(ctx);
    }
}

impl Renderer {
    /// Recreates the size-dependent images for a new output size. Waits for the GPU.
    pub fn resize(&mut self, extent: vk::Extent2D) -> Result<()> {
        check_extent(&self.ctx, extent)?;
        if extent == self.extent {
            return Ok(());
        }
        self.prepare_composite(self.view, &self.style.clone(), extent)?;
        self.wait_idle()?;
        self.free_retired(None);
        let ctx = &self.ctx;
        let buffers = self.frame_buffers();
        let uniforms = buffers.frame_uniforms;
        // Every new image first, so that a failure changes nothing.
        let images = SizedImages::create(ctx, extent)?;
        if let (Some(g), Some(s), Some(e), Some(d), Some(k), Some(i), Some(ground), Some(classes)) = (
            &mut self.gbuffer,
            &mut self.shading,
            &mut self.edges,
            &mut self.distance,
            &mut self.contours,
            &mut self.interior,
            &mut self.ground,
            &mut self.classes,
        ) {
            g.replace_images(ctx, images.gbuffer);
            s.replace_image(ctx, images.shaded, &g.images, buffers);
            e.replace_images(ctx, images.edges, &g.images, buffers);
            k.replace_images(ctx, images.contours, &g.images, buffers);
            d.replace_images(ctx, images.distance, e, (&k.centres, &g.images.view_depth), uniforms);
            i.replace_image(ctx, images.interior, &g.images, buffers);
            if let Some(specks) = &mut self.specks {
                let lines = specks::Lines {
                    edges: e.edges(),
                    tiles: e.tiles(),
                    contours: &k.contours,
                    interior: &i.coverage,
                    centres: &k.centres,
                };
                specks.replace_images(ctx, images.specks, lines);
            } else {
                ctx.destroy_image(images.specks);
            }
            let coverage =
                crate::passes::classes::Coverage { interior: &i.coverage, contours: &k.contours };
            classes.replace_images(ctx, images.classes, e, coverage);
            ground.replace_image(ctx, images.ground, uniforms);
            self.write_composite_set();
        } else {
            images.destroy(ctx);
        }
        if let Some(offscreen) = self.offscreen.take() {
            destroy_offscreen(ctx, offscreen);
        }
        self.extent = extent;
        Ok(())
    }
}
