//! The step function (SPEC §3): what it is applied to, its levels and thresholds, its soft band edges.

use super::*;

/// What the step function is applied to (SPEC §3). In style files `"reflectance"` or `"lit"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StepInput {
    /// The paper literally: `k_s = k_s(k_a)`, the lighting term stays continuous.
    Reflectance,
    /// The layered-wash look: the scalar exposure `E` (ambient plus Lambert, times `k_a`) is
    /// stepped, so light falls off in flat bands.
    Lit,
}

/// The step function `k_s`: `levels[i]` for inputs above `thresholds[i - 1]` and at most
/// `thresholds[i]` (an input equal to a threshold takes the lower level).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepFunction {
    /// The thresholds, unitless (the step input's scale, 0 to 1 for in-range inputs): finite,
    /// strictly increasing, one fewer than the levels. Default the paper's 0.18, 0.46, 0.71,
    /// 0.84.
    pub thresholds: Vec<f32>,
    /// The levels `k_s`, darkest band first: unitless factors, finite and ≥ 0, 1 to
    /// [`MAX_STEP_LEVELS`] of them. Default (and `paper`) the paper's 0.1, 0.3, 0.6, 0.8,
    /// 1.0; the `gongbi` preset 0.6, 0.72, 0.84, 0.93, 1.0, so that the light's bands are
    /// secondary to the wash.
    pub levels: Vec<f32>,
    /// How wide the transition between two bands is, in step-input units (Unity Toon Shader's
    /// "step & feather"): the level ramps linearly from one band's to the next's over
    /// `feather` around each threshold. Every band edge is anti-aliased whatever this is (the
    /// ramp is at least the step input's change across one pixel); 0 adds nothing to that.
    /// Range [0, 0.5]; 0.06 in the `gongbi` preset, 0 in `paper` (and by default).
    pub feather: f32,
}

impl StepFunction {
    /// The paper's five steps: 0.1, 0.3, 0.6, 0.8, 1.0 at 0.18, 0.46, 0.71, 0.84.
    pub fn paper() -> Self {
        StepFunction {
            thresholds: vec![0.18, 0.46, 0.71, 0.84],
            levels: vec![0.1, 0.3, 0.6, 0.8, 1.0],
            feather: 0.0,
        }
    }

    /// Checks the counts (1 to [`MAX_STEP_LEVELS`] levels) and that the thresholds are finite
    /// and strictly increasing and the levels finite and non-negative.
    pub fn validate(&self) -> Result<()> {
        let n = self.levels.len();
        if n == 0 || n > MAX_STEP_LEVELS as usize {
            return Err(Error::invalid(
                "steps.levels",
                format!("{n} levels (allowed: 1 to {MAX_STEP_LEVELS})"),
            ));
        }
        if self.thresholds.len() + 1 != n {
            return Err(Error::invalid(
                "steps.thresholds",
                format!("{} thresholds for {n} levels (need {})", self.thresholds.len(), n - 1),
            ));
        }
        if self.thresholds.iter().any(|t| !t.is_finite())
            || self.thresholds.windows(2).any(|w| w[0] >= w[1])
        {
            return Err(Error::invalid(
                "steps.thresholds",
                format!("{:?} (must be finite and strictly increasing)", self.thresholds),
            ));
        }
        if self.levels.iter().any(|l| !l.is_finite() || *l < 0.0) {
            return Err(Error::invalid(
                "steps.levels",
                format!("{:?} (must be finite and ≥ 0)", self.levels),
            ));
        }
        if !(0.0..=0.5).contains(&self.feather) {
            return Err(Error::invalid(
                "steps.feather",
                format!("{} (allowed: 0 to 0.5)", self.feather),
            ));
        }
        Ok(())
    }

    /// The index of the band `x` falls in: the number of thresholds strictly below `x`.
    /// NaN falls in band 0, as on the GPU.
    pub fn index(&self, x: f32) -> usize {
        self.thresholds.iter().filter(|&&t| x > t).count()
    }

    /// `k_s(x)`.
    pub fn level(&self, x: f32) -> f32 {
        self.levels[self.index(x)]
    }

    /// The level with soft band edges: `k_s(x)` wherever `x` is at least `width / 2` from
    /// every threshold; within `width / 2` of a threshold the level ramps linearly from the
    /// band below's to the band above's (half way at the threshold). Only a band's own
    /// thresholds blend, with its neighbours. `width` ≤ 0 gives the hard step. The shading
    /// pass computes the same, with `width = max(feather, the input's change over a pixel)`.
    pub fn soft_level(&self, x: f32, width: f32) -> f32 {
        let index = self.index(x);
        let level = self.levels[index];
        if width.is_nan() || width <= 0.0 {
            return level;
        }
        let half = 0.5 * width;
        if index > 0 && x - self.thresholds[index - 1] < half {
            let t = (x - self.thresholds[index - 1]) / width + 0.5;
            return mix(self.levels[index - 1], level, t);
        }
        if index < self.thresholds.len() && self.thresholds[index] - x < half {
            let t = (x - self.thresholds[index]) / width + 0.5;
            return mix(level, self.levels[index + 1], t);
        }
        level
    }
}

/// GLSL's `mix`: `a · (1 − t) + b · t`.
pub(super) fn mix(a: f32, b: f32, t: f32) -> f32 {
    a * (1.0 - t) + b * t
}

impl Default for StepFunction {
    fn default() -> Self {
        Self::paper()
    }
}
