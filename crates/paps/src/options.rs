//! Sampler options: the two rates of Step 4, the view volume of Step 3, the split mode and
//! the limits that keep hostile input from exhausting memory.
//!
//! The rates, as distances in 2D pixel space:
//! - **Shading rate.** RISpec's ShadingRate is an *area* in pixels per shaded point, so the
//!   largest allowed separation of shaded points is `sqrt(ShadingRate)` pixels.
//! - **Sampling rate.** The thesis's sampling rate comes from `RiPixelSamples` (its footnote
//!   5) but the thesis gives no formula. We take `1 / max(xsamples, ysamples)` pixels: the
//!   spacing of the densest of the two sample rows a pixel asks for. With the default
//!   PixelSamples 2 2 that is 0.5 pixel. The maximum keeps the test isotropic (the eight sums
//!   are isotropic distances, so one spacing is needed, and the finer one is the safe one).
//!   In micro-quad mode ([`Options::micro_quads`]) the hider samples the quads itself, so the
//!   sampling spacing is the shading spacing: pieces end at the shading rate. Only a dice
//!   whose chords sag (a small curved primitive's silhouette) is still cut at the true
//!   sampling spacing, so that its quads follow the outline.

use crate::error::PapsError;

/// How pieces are split (Step 7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SplitMode {
    /// The thesis's algorithm exactly: every non-pruned piece splits in four, the eight sums
    /// (2.1)–(2.8) are tested strictly, points are sent at Step 6 with the don't-send rules.
    FourWay,
    /// Our faster variant: split along the long screen direction only, dice nearly small
    /// pieces straight into a grid of the exact size needed. See [`crate::optimised`].
    Optimised,
}

/// Everything [`crate::sample`] needs besides the surface, shader and sink.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// RiShadingRate: area in pixels per shaded point (> 0).
    pub shading_rate: f64,
    /// RiPixelSamples (x, y), each ≥ 1.
    pub pixel_samples: (f64, f64),
    /// Image width and height in pixels: the view volume is [0, w] × [0, h] × [0, 1].
    pub frame: (u32, u32),
    /// How far (pixels) outside the frame a point can still reach a pixel through the pixel
    /// filter (half the filter width): culling keeps pieces within this margin (thesis
    /// Step 6 on wide filters).
    pub filter_margin: f32,
    /// Split mode.
    pub mode: SplitMode,
    /// Deepest subdivision level (u and v halvings each); a piece at this level that still
    /// fails the rates becomes a leaf (counted in [`crate::Stats::forced_leaves`]). ≤ 30.
    pub max_depth: u8,
    /// Memory bound of the adaptive modes: a loop larger than this is processed in blocks
    /// of at most `max_pieces / 4` parents (and never more than the modes' own block sizes),
    /// each block's children walked before the next block is taken, so at most about
    /// `max_pieces` pieces are held per level. The results (table, counts, points sent) do
    /// not depend on it; see `drive` in the crate source. The uniform sampler still refuses
    /// a grid of more points than this with [`crate::PapsError::TooManyPieces`].
    pub max_pieces: usize,
    /// RiSides 1: only the front faces can be seen, so the object image drops every
    /// back-facing point and coverage sample. The optimised mode then neither sends them
    /// nor shades a dice's back-facing shading points whose colour reaches no front-facing
    /// lattice point; their area still counts in [`crate::Stats::back_area`], so the
    /// projected area and the oversampling factor keep their meaning. `false` (RiSides 2,
    /// RenderMan's default) sends both faces. The four-way mode and the uniform sampler
    /// ignore it (they stay the thesis's), but in micro-quad mode, where every mode and the
    /// uniform sampler drop back-facing quads.
    pub one_sided: bool,
    /// Micro-quad mode, for RenderMan's "hidden" hider: only the shading rate matters (the
    /// sampling spacing is the shading spacing, so a dice's sampling lattice is its shading
    /// lattice and a leaf meets the shading rate; PixelSamples is the hider's), and each
    /// final shading cell is sent as one micro-quad ([`crate::SentBatch::quads`]) instead
    /// of points and coverage. `false` (the default) keeps the thesis's object images.
    pub micro_quads: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            shading_rate: 1.0,
            pixel_samples: (2.0, 2.0),
            frame: (640, 480),
            filter_margin: 1.0,
            mode: SplitMode::Optimised,
            max_depth: 24,
            max_pieces: 1 << 23,
            one_sided: false,
            micro_quads: false,
        }
    }
}

/// The deepest level [`Options::max_depth`] may name: midpoints of level-30 pieces are
/// dyadic with 31 bits, exact in `f64` and in the `u32` cell indices.
pub const MAX_DEPTH: u8 = 30;

/// The two spacings of Step 4, in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spacings {
    /// sqrt(ShadingRate).
    pub shading: f32,
    /// 1 / max(xsamples, ysamples); the shading spacing in micro-quad mode (from
    /// [`Options::spacings`]).
    pub sampling: f32,
}

impl Options {
    /// Checks every field and derives the Step 4 spacings (in micro-quad mode the sampling
    /// spacing is the shading spacing).
    pub fn spacings(&self) -> Result<Spacings, PapsError> {
        let sp = self.pixel_spacings()?;
        // Micro-quad mode: PixelSamples belongs to the hider, the shading rate is all.
        Ok(if self.micro_quads {
            Spacings {
                sampling: sp.shading,
                ..sp
            }
        } else {
            sp
        })
    }

    /// Checks every field and derives the spacings with the sampling spacing
    /// `1 / max(PixelSamples)` whatever the mode: micro-quad mode cuts a dice whose chords
    /// sag into that lattice (see [`crate::optimised`], point 6).
    pub(crate) fn pixel_spacings(&self) -> Result<Spacings, PapsError> {
        let sr = self.shading_rate;
        if !(sr.is_finite() && sr > 0.0) {
            return Err(PapsError::ShadingRate(sr));
        }
        let (px, py) = self.pixel_samples;
        if !(px.is_finite() && py.is_finite() && px >= 1.0 && py >= 1.0) {
            return Err(PapsError::PixelSamples(px, py));
        }
        if !(self.filter_margin.is_finite() && self.filter_margin >= 0.0) {
            return Err(PapsError::FilterMargin(self.filter_margin));
        }
        if self.max_depth > MAX_DEPTH {
            return Err(PapsError::MaxDepth(self.max_depth));
        }
        let shading = sr.sqrt();
        let sampling = 1.0 / px.max(py);
        if !(shading as f32).is_normal() {
            return Err(PapsError::ShadingRate(sr));
        }
        Ok(Spacings {
            shading: shading as f32,
            sampling: sampling as f32,
        })
    }

    /// Step 3's test: may the box reach the view volume (grown by the filter margin)?
    pub fn may_be_visible(&self, b: &crate::Bound3) -> bool {
        let m = self.filter_margin;
        let (w, h) = (self.frame.0 as f32, self.frame.1 as f32);
        // Written so that a NaN bound counts as visible: conservative.
        !(b.max[0] < -m
            || b.min[0] > w + m
            || b.max[1] < -m
            || b.min[1] > h + m
            || b.max[2] < 0.0
            || b.min[2] > 1.0)
    }
}
