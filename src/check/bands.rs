//! How broad a frame's bands are: the figures SPEC §5's "broad washes" are judged by.
//!
//! The input is the step level index per pixel (what `--view steps` shows: the shading pass's
//! discrete band, `None` for the ground). [`band_quality`] counts
//!
//! - the **regions**: maximal 4-connected sets of model pixels in the same band, and how many of
//!   them are smaller than [`SMALL_REGION_PX`] pixels (specks of confetti, not washes);
//! - the **boundary length**: the number of 4-neighbour pixel pairs, both on the model, whose
//!   bands differ, in pixels, and the same over the square root of the model's area in pixels
//!   (the number of model pixels), which makes it a property of the picture, not of its size: a
//!   disc split in two by one straight band edge gives about 1.1, a clean mesh lit by one light
//!   about 15–20.

/// Regions smaller than this many pixels are counted as specks.
pub const SMALL_REGION_PX: usize = 64;

/// The band figures of one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandQuality {
    /// Pixels of the model (those with a band).
    pub area_px: usize,
    /// 4-connected regions of one band.
    pub regions: usize,
    /// Regions smaller than [`SMALL_REGION_PX`].
    pub small_regions: usize,
    /// 4-neighbour pairs of model pixels in different bands.
    pub boundary_px: usize,
}

impl BandQuality {
    /// The boundary length over the square root of the model's area (0 without a model).
    pub fn boundary_ratio(&self) -> f64 {
        if self.area_px == 0 {
            0.0
        } else {
            self.boundary_px as f64 / (self.area_px as f64).sqrt()
        }
    }
}

/// The band figures of a `width` × `height` image of band indices, rows top to bottom (`None`:
/// the ground). Panics if `bands` is not `width · height` long (a caller's mistake).
pub fn band_quality(bands: &[Option<u32>], width: usize, height: usize) -> BandQuality {
    assert_eq!(bands.len(), width * height, "one band per pixel");
    let mut region = vec![u32::MAX; bands.len()];
    let (mut regions, mut small_regions, mut boundary_px) = (0, 0, 0);
    let mut stack = Vec::new();
    for start in 0..bands.len() {
        let Some(band) = bands[start] else { continue };
        if start % width + 1 < width {
            boundary_px += usize::from(bands[start + 1].is_some_and(|b| b != band));
        }
        if start + width < bands.len() {
            boundary_px += usize::from(bands[start + width].is_some_and(|b| b != band));
        }
        if region[start] != u32::MAX {
            continue;
        }
        // A flood fill of this pixel's region.
        let id = regions as u32;
        regions += 1;
        region[start] = id;
        stack.push(start);
        let mut size = 0;
        while let Some(i) = stack.pop() {
            size += 1;
            let (x, y) = (i % width, i / width);
            let neighbours = [
                (x > 0).then(|| i - 1),
                (x + 1 < width).then(|| i + 1),
                (y > 0).then(|| i - width),
                (y + 1 < height).then(|| i + width),
            ];
            for j in neighbours.into_iter().flatten() {
                if region[j] == u32::MAX && bands[j] == Some(band) {
                    region[j] = id;
                    stack.push(j);
                }
            }
        }
        small_regions += usize::from(size < SMALL_REGION_PX);
    }
    let area_px = bands.iter().filter(|b| b.is_some()).count();
    BandQuality { area_px, regions, small_regions, boundary_px }
}

/// Renders a frame of `renderer`'s scene from `camera` and measures its bands (the shading
/// pass's level index, as `--view steps` shows it).
pub fn measure(
    renderer: &mut crate::Renderer,
    camera: &crate::Camera,
) -> crate::Result<BandQuality> {
    renderer.render(camera)?;
    let shaded = renderer.read_shaded()?;
    let extent = renderer.extent();
    let bands: Vec<Option<u32>> =
        shaded.iter().map(|texel| (texel[3] >= 0.0).then_some(texel[3] as u32)).collect();
    Ok(band_quality(&bands, extent.width as usize, extent.height as usize))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_disc_cut_in_two_has_two_regions_and_one_straight_edge() {
        let (w, h) = (64usize, 64usize);
        let bands: Vec<Option<u32>> = (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as f32 - 31.5, (i / w) as f32 - 31.5);
                (x * x + y * y < 30.0 * 30.0).then_some(u32::from(x > 0.0))
            })
            .collect();
        let q = band_quality(&bands, w, h);
        assert_eq!(q.regions, 2);
        assert_eq!(q.small_regions, 0);
        // The cut runs down the middle: one pair per row the disc spans.
        assert_eq!(q.boundary_px, 60);
        assert!((q.boundary_ratio() - 60.0 / (q.area_px as f64).sqrt()).abs() < 1e-12);
        assert!(q.boundary_ratio() > 1.0 && q.boundary_ratio() < 1.3, "{}", q.boundary_ratio());
    }

    #[test]
    fn specks_are_counted_and_the_ground_is_not_a_region() {
        let (w, h) = (32usize, 32usize);
        let mut bands = vec![Some(0u32); w * h];
        bands[0] = None;
        // A 3×3 speck of band 1 and a single pixel of band 2 inside it.
        for y in 10..13 {
            for x in 10..13 {
                bands[y * w + x] = Some(1);
            }
        }
        bands[11 * w + 11] = Some(2);
        let q = band_quality(&bands, w, h);
        assert_eq!(q.area_px, w * h - 1);
        assert_eq!(q.regions, 3);
        assert_eq!(q.small_regions, 2);
        // The speck's outline (12 pairs) and the pixel's (4).
        assert_eq!(q.boundary_px, 16);
    }
}
