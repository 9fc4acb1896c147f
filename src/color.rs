//! Colour and number encodings every layer shares: the sRGB transfer function, Rec. 709
//! luminance, IEEE half floats. (Re-exported by [`crate::check::reference`], where they were first.)

use glam::Vec3;

/// sRGB transfer function, decode (IEC 61966-2-1), input clamped to [0, 1].
pub fn srgb_to_linear(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c > 0.04045 {
        ((c + 0.055) / 1.055).powf(2.4)
    } else {
        c / 12.92
    }
}

/// sRGB transfer function, encode, input clamped to [0, 1].
pub fn linear_to_srgb(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c > 0.0031308 {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    } else {
        c * 12.92
    }
}

/// Linear RGB → 8-bit sRGB bytes, rounded to nearest.
pub fn linear_to_srgb8(rgb: Vec3) -> [u8; 3] {
    rgb.to_array().map(|c| (linear_to_srgb(c) * 255.0).round() as u8)
}

/// The Rec. 709 luminance of a linear RGB texel: how a `map_Ka` texel becomes `t(uv)`.
pub fn luminance(rgb: Vec3) -> f32 {
    rgb.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

/// IEEE 754 half → f32 (for reading back 16-bit float images).
pub fn f16_to_f32(bits: u16) -> f32 {
    let sign = if bits & 0x8000 != 0 { -1.0 } else { 1.0 };
    let exponent = ((bits >> 10) & 0x1f) as i32;
    let mantissa = (bits & 0x3ff) as f32;
    match exponent {
        0 => sign * mantissa * 2f32.powi(-24),
        31 if mantissa == 0.0 => sign * f32::INFINITY,
        31 => f32::NAN,
        e => sign * (1.0 + mantissa / 1024.0) * 2f32.powi(e - 15),
    }
}
