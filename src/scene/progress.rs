//! Watching and cancelling a scene's preparation ([`crate::Renderer::set_scene_with`]): a
//! big model's smoothing, ordering, upload and line records take seconds, and a caller may
//! want to say how far along they are, or to stop them.
//!
//! The library prints nothing: it calls the caller's [`Preparation::progress`] callback with
//! each [`Stage`] and the share of it done, from whichever thread does the work (so the
//! callback is `Sync`), and polls the caller's cancellation flag between steps of the work (at
//! least once per smoothing iteration, per mesh ordered and per mesh whose curvature is
//! estimated). A cancelled preparation returns [`crate::Error::Cancelled`] and leaves the
//! renderer as it was, with the scene it had before.

use std::sync::atomic::{AtomicBool, Ordering};

use crate::error::{Error, Result};

/// A stage of preparing a scene, in the order they start (some run at the same time: the
/// smoothing, the ordering and the upload do).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Stage {
    /// The shading field smoothed at the model's scale (`shading.smoothing`): the
    /// conjugate-gradient solves, by far the longest on a scan.
    Smoothing,
    /// The triangles put in drawing order and each mesh's holes closed for culling
    /// ([`crate::scene::closure`]).
    Ordering,
    /// The vertices, instances, materials and textures copied to the device.
    Upload,
    /// The object-space lines' edge records (only with `lines.method = "object"`).
    Lines,
    /// The interior lines' curvature, ridges and valleys (only when the style draws any).
    Curvature,
}

impl Stage {
    /// Every stage, in order.
    pub const ALL: [Stage; 5] =
        [Stage::Smoothing, Stage::Ordering, Stage::Upload, Stage::Lines, Stage::Curvature];

    /// Its name, as a progress display shows it.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Smoothing => "smoothing",
            Stage::Ordering => "ordering",
            Stage::Upload => "upload",
            Stage::Lines => "line records",
            Stage::Curvature => "curvature",
        }
    }
}

/// How a caller watches and cancels a preparation: a progress callback and a cancellation
/// flag, each optional. [`Preparation::default`] has neither.
#[derive(Clone, Copy, Default)]
pub struct Preparation<'a> {
    progress: Option<&'a (dyn Fn(Stage, f32) + Sync)>,
    cancel: Option<&'a AtomicBool>,
}

impl std::fmt::Debug for Preparation<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Preparation")
            .field("progress", &self.progress.is_some())
            .field("cancelled", &self.cancelled())
            .finish()
    }
}

impl<'a> Preparation<'a> {
    /// Neither progress nor cancellation.
    pub fn new() -> Self {
        Self::default()
    }

    /// The same, calling `progress(stage, share)` as the work goes: each stage that runs is
    /// reported at 0 when it starts and at 1 when it ends, and shares in between (non-
    /// decreasing within a stage) where the stage can tell.
    pub fn progress(self, progress: &'a (dyn Fn(Stage, f32) + Sync)) -> Self {
        Preparation { progress: Some(progress), ..self }
    }

    /// The same, stopping once `cancel` is true.
    pub fn cancel_on(self, cancel: &'a AtomicBool) -> Self {
        Preparation { cancel: Some(cancel), ..self }
    }

    /// Reports `share` (0 to 1) of `stage` done.
    pub fn report(&self, stage: Stage, share: f32) {
        if let Some(progress) = self.progress {
            progress(stage, share.clamp(0.0, 1.0));
        }
    }

    /// Whether the caller asked to stop.
    pub fn cancelled(&self) -> bool {
        self.cancel.is_some_and(|c| c.load(Ordering::Relaxed))
    }

    /// [`Error::Cancelled`] once the caller asked to stop.
    pub fn check(&self) -> Result<()> {
        if self.cancelled() {
            return Err(Error::Cancelled);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    #[test]
    fn reports_clamped_shares_and_stops_when_asked() {
        let seen = Mutex::new(Vec::new());
        let record = |stage: Stage, share: f32| seen.lock().unwrap().push((stage, share));
        let flag = AtomicBool::new(false);
        let prep = Preparation::new().progress(&record).cancel_on(&flag);
        prep.report(Stage::Smoothing, 1.5);
        prep.report(Stage::Upload, -1.0);
        assert_eq!(*seen.lock().unwrap(), [(Stage::Smoothing, 1.0), (Stage::Upload, 0.0)]);
        assert!(prep.check().is_ok());
        flag.store(true, Ordering::Relaxed);
        assert!(matches!(prep.check(), Err(Error::Cancelled)));
        assert!(!Preparation::new().cancelled());
    }
}
