//! Which pixel samples a render takes, and in which passes.

use std::ops::Range;

use crate::settings::{RenderSettings, MAX_SPP};

/// A part of a frame, or a sample range, that cannot be rendered as asked.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PlanError {
    #[error("{spp} spp in passes of {per_pass} make {passes} passes, too few for {parts} parts")]
    TooFewPasses { spp: u32, per_pass: u32, passes: u64, parts: u32 },
    #[error("--samples {start}..{end}: A must be a multiple of samples_per_pass ({per_pass}), so that the parts merge exactly")]
    MisalignedStart { start: u32, end: u32, per_pass: u32 },
    #[error("--samples {start}..{end}: B must be at most {MAX_SPP}")]
    EndTooLarge { start: u32, end: u32 },
}

/// Which pixel samples a render takes and in which passes: samples `start..end` of every pixel,
/// in passes that begin at multiples of `per_pass` (the first and last may be shorter).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SamplePlan {
    pub start: u32,
    pub end: u32,
    pub per_pass: u32,
}

impl SamplePlan {
    /// All of `spp` in passes of `samples_per_pass`; with a time budget, passes of `spp` until it
    /// is spent.
    pub fn whole(settings: &RenderSettings, budgeted: bool) -> Self {
        match budgeted {
            true => SamplePlan { start: 0, end: u32::MAX, per_pass: settings.spp },
            false => SamplePlan { start: 0, end: settings.spp, per_pass: settings.samples_per_pass },
        }
    }

    /// Samples `range` of every pixel in passes of `samples_per_pass`; the range must start on
    /// a pass, so that parts merge to the bits of one render.
    pub fn samples(settings: &RenderSettings, range: Range<u32>) -> Result<Self, PlanError> {
        let (start, end, per_pass) = (range.start, range.end, settings.samples_per_pass);
        if start % per_pass != 0 {
            return Err(PlanError::MisalignedStart { start, end, per_pass });
        }
        if end > MAX_SPP {
            return Err(PlanError::EndTooLarge { start, end });
        }
        Ok(SamplePlan { start, end, per_pass })
    }

    /// Part `index` of `of` of all of `spp`: whole passes, shared out as evenly as they go.
    pub fn part(settings: &RenderSettings, index: u32, of: u32) -> Result<Self, PlanError> {
        let per_pass = settings.samples_per_pass;
        let passes = settings.spp.div_ceil(per_pass) as u64;
        if passes < of as u64 {
            return Err(PlanError::TooFewPasses { spp: settings.spp, per_pass, passes, parts: of });
        }
        let pass_at = |part: u32| (part as u64 * passes / of as u64) as u32;
        let start = pass_at(index) * per_pass;
        let end = (pass_at(index + 1).saturating_mul(per_pass)).min(settings.spp);
        Ok(SamplePlan { start, end, per_pass })
    }

    /// The samples of the pass that follows sample `done`, if any are left.
    pub fn pass_after(&self, done: u32) -> Option<Range<u32>> {
        let end = (done / self.per_pass).checked_add(1)?.saturating_mul(self.per_pass);
        (done < self.end).then(|| done..end.min(self.end))
    }
}
