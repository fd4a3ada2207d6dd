//! The thesis's object-image array (Step 0, Step 6) and its finalization (Step 1).
//!
//! One `ObjectImage` per primitive (Step 0: "initialized once and only once per geometric
//! primitive object"). Unlike the thesis, whose object image was the size of the frame (the
//! CM-200 gave every pixel a processor), this one covers only the primitive's raster bounding
//! box grown by the filter radius and clipped to the frame, so memory is proportional to the
//! object's size and many object images can be in flight at once (the thesis's MIMD future
//! work).
//!
//! What each pixel keeps, per side (front, and back when both sides are shown):
//! - the *filtered sums* that Step 6's "running weighted average of color and z-depth" needs:
//!   `Σw`, `Σw·C`, `Σw·O`, `Σw·z`, over every point whose filter footprint covers the pixel;
//! - the *tallies* that Step 1 needs for α: the count `n` of points whose own pixel (the
//!   floor of x and y) this is, and their plain sums of position within the pixel, z, colour
//!   and opacity ("the average 2D-pixel-space location and z-depth value of each of these two
//!   sets of points").
//!
//! The plain colour sums are a fallback, not part of the thesis: a pixel that owns points but
//! whose filtered weight sum is zero or negligible (a filter narrower than a pixel, or a
//! negative lobe) would otherwise have no defined colour. Likewise a pixel that has coverage
//! but received no point at all (a sliver of surface at an edge) takes the pooled filtered
//! colour of its eight neighbours, so that its coverage is not lost.
//!
//! **Coverage samples** (an extension of the thesis, for adaptive samplers): the thesis's
//! `α = n / N` is exact only when the density of points is uniform, which an adaptive
//! sampler's is not (pieces just under and just over the rate differ by up to 4× in points
//! per pixel, so counted α shows the subdivision pattern). A sampler may therefore also send
//! [`CoverageBatch`]es: the projected boundary polygon of each leaf piece of surface. Once
//! any coverage was sent, a side's α in a pixel is its *filtered coverage*: each polygon is
//! cut exactly along the pixel grid and each piece's area goes through the filter integrated
//! over its cell (for a box 1×1, the exact area of the polygons inside the pixel; for wider
//! filters, exact for fully covered cells and first order in the piece's offset within a
//! partly covered one, see [`crate::cellfilter`]), in place of `n / N` both in Case 1 and in
//! the Sides-2
//! constructed squares. Colour and z stay the weighted averages of the points. An image that
//! receives no coverage keeps the thesis's count formula.
//!
//! Colour is the point's `Ci` and opacity its `Oi`; RenderMan shaders produce `Ci`
//! premultiplied by `Oi`, which is why the finalized layer multiplies both by the coverage
//! α only. With `Oi = 1` this is exactly the thesis's `(αR, αG, αB, α, z)`.

use std::sync::Arc;

use crate::clip::GridClipper;
use crate::composite::Layer;
use crate::error::{FilmError, Result};
use crate::filter::PixelFilter;
use crate::rect::PixelRect;

/// Which sides of a surface are shown (`Sides 1` or `Sides 2`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Sides {
    /// Only front-facing points are sent (Step 6, Case 1 of Step 1).
    One,
    /// Front and back are tallied apart and resolved with the two constructed squares
    /// (Case 2 of Step 1, fig. 2.3).
    Two,
}

/// A batch of points to send, as structure of arrays: every slice has the same length.
///
/// `x`, `y` are raster coordinates (pixel (i, j) covers `[i, i+1) x [j, j+1)`), `z` the
/// thesis's scaled depth in `[0, 1]` (0 nearest). `front` is the sign test of Step 6: true if
/// the point's 3D-pixel-space normal faces the camera.
#[derive(Debug, Clone, Copy)]
pub struct PointBatch<'a> {
    /// Raster x.
    pub x: &'a [f32],
    /// Raster y.
    pub y: &'a [f32],
    /// Scaled depth, 0 near, 1 far.
    pub z: &'a [f32],
    /// Colour `Ci`, one slice per channel.
    pub color: [&'a [f32]; 3],
    /// Opacity `Oi`, one slice per channel.
    pub opacity: [&'a [f32]; 3],
    /// Front-facing flags.
    pub front: &'a [bool],
}

impl PointBatch<'_> {
    /// Number of points, after checking that every array has the same length.
    pub fn checked_len(&self) -> Result<usize> {
        let n = self.x.len();
        let lens = [
            ("y", self.y.len()),
            ("z", self.z.len()),
            ("color[0]", self.color[0].len()),
            ("color[1]", self.color[1].len()),
            ("color[2]", self.color[2].len()),
            ("opacity[0]", self.opacity[0].len()),
            ("opacity[1]", self.opacity[1].len()),
            ("opacity[2]", self.opacity[2].len()),
            ("front", self.front.len()),
        ];
        for (name, l) in lens {
            if l != n {
                return Err(FilmError::BatchLength(format!(
                    "x has {n} points, {name} has {l}"
                )));
            }
        }
        Ok(n)
    }
}

/// Vertices per coverage polygon in a [`CoverageBatch`]: enough for a leaf's octagon through
/// its nine points; a polygon with fewer corners repeats vertices (a repeated vertex adds a
/// zero-length edge and changes nothing).
pub const COVERAGE_VERTICES: usize = 8;

/// A batch of coverage samples, as structure of arrays: the boundary polygon, in raster
/// space, of each leaf piece of surface, with the depth and facing of its centre. Sample `k`
/// has the closed polygon `(poly_x[8k + v], poly_y[8k + v])` for `v` in `0..8`
/// ([`COVERAGE_VERTICES`]); `z` and `front` have one entry per sample. The polygon may be
/// concave or fold over itself (a leaf across a silhouette): its coverage is its signed area
/// (see [`ObjectImage::send_coverage`]).
#[derive(Debug, Clone, Copy)]
pub struct CoverageBatch<'a> {
    /// Vertex x, [`COVERAGE_VERTICES`] per sample.
    pub poly_x: &'a [f32],
    /// Vertex y, [`COVERAGE_VERTICES`] per sample.
    pub poly_y: &'a [f32],
    /// Scaled depth (samples outside `[0, 1]` are outside the view volume and dropped).
    pub z: &'a [f32],
    /// Front-facing flags.
    pub front: &'a [bool],
}

impl CoverageBatch<'_> {
    /// Number of samples, after checking that the arrays agree (`z` and `front` one per
    /// sample, the vertex arrays [`COVERAGE_VERTICES`] per sample).
    pub fn checked_len(&self) -> Result<usize> {
        let n = self.z.len();
        let lens = [
            ("front", self.front.len(), n),
            (
                "poly_x",
                self.poly_x.len(),
                n.saturating_mul(COVERAGE_VERTICES),
            ),
            (
                "poly_y",
                self.poly_y.len(),
                n.saturating_mul(COVERAGE_VERTICES),
            ),
        ];
        for (name, l, want) in lens {
            if l != want {
                return Err(FilmError::BatchLength(format!(
                    "coverage z has {n} samples, so {name} needs {want} entries, it has {l}"
                )));
            }
        }
        Ok(n)
    }
}

/// What one `send` did with its points.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SendStats {
    /// Points tallied in their own pixel (these make α).
    pub tallied: u64,
    /// Points that sent filtered values to at least one pixel.
    pub splatted: u64,
    /// Back-facing points skipped because only one side is shown.
    pub culled_back: u64,
    /// Points with a non-finite coordinate or z outside `[0, 1]` (outside the view volume).
    pub outside_volume: u64,
    /// Points whose own pixel is in the frame but outside this object image's rectangle:
    /// the bounding box the caller gave was too small, and their coverage is lost.
    pub outside_bounds: u64,
}

impl std::ops::AddAssign for SendStats {
    fn add_assign(&mut self, o: Self) {
        self.tallied += o.tallied;
        self.splatted += o.splatted;
        self.culled_back += o.culled_back;
        self.outside_volume += o.outside_volume;
        self.outside_bounds += o.outside_bounds;
    }
}

/// Filtered sums per pixel and side: `Σw, Σw·C (3), Σw·O (3), Σw·z`.
const ACC: usize = 8;
/// Tallies per pixel and side: `n, Σx, Σy, Σz, ΣC (3), ΣO (3)` (x, y within the pixel).
const TAL: usize = 10;
/// Below this filtered weight sum a pixel's colour falls back to the plain mean.
const WEIGHT_EPS: f32 = 1e-6;

/// One primitive's object image over its raster bounding box.
#[derive(Debug, Clone)]
pub struct ObjectImage {
    rect: PixelRect,
    frame: PixelRect,
    sides: Sides,
    samples_per_pixel: f32,
    filter: Arc<PixelFilter>,
    acc: Vec<f32>,
    tally: Vec<f32>,
    tallied: u64,
    /// Filtered coverage per pixel and side (used once `coverage_sent`).
    cov: Vec<f32>,
    coverage_sent: bool,
    covered: bool,
    clipper: GridClipper,
    banding: Banding,
    /// Scratch for serial sends: one point's filter factors.
    factors: splat::Factors,
    /// Scratch for parallel sends, kept from one send to the next (not counted in
    /// [`ObjectImage::memory_bytes`]; about the size of the largest send's items).
    scratch: bands::Scratch,
}

impl ObjectImage {
    /// Step 0: an empty object image for a primitive whose projection lies in the raster box
    /// `bounds = [xmin, ymin, xmax, ymax]`, in a scene whose pixels are `frame`.
    ///
    /// `samples_per_pixel` is the number of points the sampler sends to a fully covered pixel
    /// (the sampling rate of Step 4); α is a pixel's tally divided by it (Step 1).
    pub fn new(
        bounds: [f32; 4],
        frame: PixelRect,
        filter: Arc<PixelFilter>,
        sides: Sides,
        samples_per_pixel: f32,
    ) -> Result<Self> {
        if !(samples_per_pixel.is_finite() && samples_per_pixel > 0.0) {
            return Err(FilmError::BadSetting {
                what: "samples per pixel",
                why: format!("{samples_per_pixel} is not a positive number"),
            });
        }
        let (hx, hy) = filter.radius();
        let rect = PixelRect::covering(bounds[0], bounds[1], bounds[2], bounds[3], hx, hy)
            .intersect(&frame);
        let ns = Self::nsides(sides);
        let area = rect.area();
        Ok(Self {
            rect,
            frame,
            sides,
            samples_per_pixel,
            filter,
            acc: written_zeros(area * ns * ACC),
            tally: written_zeros(area * ns * TAL),
            tallied: 0,
            cov: written_zeros(area * ns),
            coverage_sent: false,
            covered: false,
            clipper: GridClipper::default(),
            banding: Banding::default(),
            factors: splat::Factors::default(),
            scratch: bands::Scratch::default(),
        })
    }

    fn nsides(sides: Sides) -> usize {
        match sides {
            Sides::One => 1,
            Sides::Two => 2,
        }
    }

    /// The pixels this object image covers.
    pub fn rect(&self) -> PixelRect {
        self.rect
    }

    /// Bytes held by the per-pixel arrays (for memory accounting).
    pub fn memory_bytes(&self) -> usize {
        (self.acc.len() + self.tally.len() + self.cov.len()) * std::mem::size_of::<f32>()
    }

    /// Step 6: sends every point of the batch to the object image through the pixel filter.
    ///
    /// A point is skipped if it lies outside the view volume in z or is not finite; a
    /// back-facing point is skipped under `Sides::One`. Otherwise it is tallied in its own
    /// pixel (if that pixel is in the frame) and its colour, opacity and z are added, with
    /// filter weight `w = filter(centre - point)`, to every pixel of this image whose centre
    /// its filter support reaches, even when its own pixel is outside the frame ("even when a
    /// u-v point doesn't send values to its own pixel, because it is out of bounds, it may be
    /// involved in sending information to neighbor pixels"). Points are processed in batch
    /// order, so the sums (and the image) do not depend on how the caller scheduled its work
    /// as long as it sends in a fixed order.
    pub fn send(&mut self, batch: &PointBatch<'_>) -> Result<SendStats> {
        self.send_all(std::slice::from_ref(batch))
    }

    /// [`ObjectImage::send`] for several batches, in order: the same image as sending them
    /// one by one, but one send (split into bands of rows across the rayon pool when it is
    /// large enough, see [`Banding`]) instead of many small ones. All batches are checked
    /// before any is sent.
    pub fn send_all(&mut self, batches: &[PointBatch<'_>]) -> Result<SendStats> {
        let mut n = 0;
        for b in batches {
            n += b.checked_len()?;
        }
        if self.rect.is_empty() {
            return Ok(SendStats {
                outside_bounds: n as u64,
                ..SendStats::default()
            });
        }
        Ok(self.send_checked(batches, n))
    }

    /// Sends coverage samples (see the module docs): from now on α is the filtered coverage
    /// instead of the point count.
    ///
    /// Each sample's polygon is cut along the pixel grid ([`crate::clip`]); each piece adds
    /// its area, through the filter integrated over its cell ([`crate::cellfilter`]), to
    /// every pixel of this image the filter reaches from that cell, on the sample's side.
    /// With a box 1×1 a pixel receives exactly the area of the polygon inside it, so pixels
    /// inside an unoccluded surface get α = 1 up to rounding; with any filter a pixel whose
    /// whole filter reach is covered does.
    ///
    /// Sign: a piece's signed (shoelace) area is counted with the sign of its whole
    /// polygon's signed area, so a sample's coverage sums to `|signed area|` whichever way
    /// its vertices turn (which depends on the surface's parametrisation, not its facing),
    /// and the part of a folded polygon that turns against the rest (the back-facing turn
    /// of a leaf across a silhouette) subtracts where it overlaps. The side comes from the
    /// `front` flag: back-facing samples are skipped under `Sides::One`.
    ///
    /// Samples with z outside `[0, 1]` or a non-finite vertex are skipped, as are
    /// polygons of zero signed area. Stats count `splatted` (reached a pixel),
    /// `culled_back` and `outside_volume`.
    pub fn send_coverage(&mut self, batch: &CoverageBatch<'_>) -> Result<SendStats> {
        self.send_coverage_all(std::slice::from_ref(batch))
    }

    /// [`ObjectImage::send_coverage`] for several batches, in order (the same image as
    /// sending them one by one; parallel when large enough, see [`Banding`]). All batches
    /// are checked before any is sent.
    pub fn send_coverage_all(&mut self, batches: &[CoverageBatch<'_>]) -> Result<SendStats> {
        let mut n = 0;
        for b in batches {
            n += b.checked_len()?;
        }
        self.coverage_sent = true;
        if self.rect.is_empty() {
            return Ok(SendStats {
                outside_bounds: n as u64,
                ..SendStats::default()
            });
        }
        Ok(self.send_coverage_checked(batches, n))
    }

    /// Step 1: turns the sums into colour, α and z per pixel, as the thesis defines them.
    ///
    /// Returns `None` if no point was tallied: "If the object-array has not been written into,
    /// then the primitive geometric object being rendered is not visible to the synthetic
    /// camera and this … algorithm terminates without performing compositing."
    ///
    /// **Case 1 (one side).** Colour and z are the running weighted averages of Step 6,
    /// `C = Σw·C / Σw`, `z = Σw·z / Σw`, and
    /// "the α (pixel coverage) value for each pixel is determined by dividing the actual
    /// number of points (samples) made for the pixel by the number of points (samples) of a
    /// fully covered pixel": `α = min(n / N, 1)`, with N = `samples_per_pixel`. When coverage
    /// samples were sent, `n / N` is replaced by the side's filtered coverage here and in
    /// Case 2, and the image counts as written if any coverage reached it.
    ///
    /// **Case 2 (both sides).** Each side's points make a constructed square centred at their
    /// average location in the pixel, of area `n_side / N` of the pixel (fig. 2.3). "The
    /// constructed square on top … is the square with the smallest average z-depth value";
    /// the bottom square is visible where the top one does not cover it. "The α value for each
    /// pixel is calculated by dividing the visible shaded area … by the area of a single
    /// pixel" (each square is kept inside its pixel: see `inside_pixel`), and "the pixel's
    /// color and z-depth values are determined by the average of the outside and inside
    /// surface square's color and z-depth values weighted by the amount of visible surface
    /// area of each square."
    pub fn finalize(&self) -> Option<Layer> {
        let written = if self.coverage_sent {
            self.covered
        } else {
            self.tallied > 0
        };
        if !written {
            return None;
        }
        let ns = Self::nsides(self.sides);
        let area = self.rect.area();
        let mut layer = Layer::empty(self.rect);
        let inv_n = 1.0 / self.samples_per_pixel;
        for p in 0..area {
            let front = self.side(p, 0, ns, inv_n);
            let resolved = match self.sides {
                Sides::One => front.map(|f| (f.cover, f.color, f.opacity, f.z_filtered)),
                Sides::Two => {
                    let back = self.side(p, 1, ns, inv_n);
                    resolve_two_sides(front, back)
                }
            };
            if let Some((alpha, color, opacity, z)) = resolved {
                let a = alpha.min(1.0);
                if a > 0.0 {
                    layer.color[p] = color.map(|v| v * a);
                    layer.opacity[p] = opacity.map(|v| v * a);
                    layer.z[p] = z;
                }
            }
        }
        Some(layer)
    }

    /// The finished averages of one side of pixel `p`, if the side covers any of it: point
    /// tallies (`n > 0`) in the count mode, filtered coverage with some colour in the
    /// coverage mode. `inv_n` is `1 / samples_per_pixel`.
    fn side(&self, p: usize, side: usize, ns: usize, inv_n: f32) -> Option<SideSummary> {
        let t = &self.tally[(p * ns + side) * TAL..][..TAL];
        let n = t[0];
        let cover = if self.coverage_sent {
            self.cov[p * ns + side]
        } else {
            n * inv_n
        };
        if cover <= 0.0 {
            return None;
        }
        let a = &self.acc[(p * ns + side) * ACC..][..ACC];
        let (color, opacity, z_filtered) = if a[0] > WEIGHT_EPS {
            let inv = 1.0 / a[0];
            (
                [a[1] * inv, a[2] * inv, a[3] * inv],
                [a[4] * inv, a[5] * inv, a[6] * inv],
                a[7] * inv,
            )
        } else if n > 0.0 {
            let inv_t = 1.0 / n;
            (
                [t[4] * inv_t, t[5] * inv_t, t[6] * inv_t],
                [t[7] * inv_t, t[8] * inv_t, t[9] * inv_t],
                t[3] * inv_t,
            )
        } else {
            // Coverage but not a single point's colour reached the pixel (a sliver of
            // surface at an edge, with a filter narrower than the spacing of the points).
            self.borrowed_colour(p, side, ns)?
        };
        let (centre, z_mean) = if n > 0.0 {
            let inv_t = 1.0 / n;
            ([t[1] * inv_t, t[2] * inv_t], t[3] * inv_t)
        } else {
            ([0.5, 0.5], z_filtered)
        };
        Some(SideSummary {
            cover,
            centre,
            z_mean,
            z_filtered,
            color,
            opacity,
        })
    }
}

impl ObjectImage {
    /// The filtered colour, opacity and z of the eight neighbours of pixel `p` on `side`,
    /// pooled: the colour of a pixel that has coverage but received no point. `None` if no
    /// neighbour received one either.
    fn borrowed_colour(
        &self,
        p: usize,
        side: usize,
        ns: usize,
    ) -> Option<([f32; 3], [f32; 3], f32)> {
        let (w, h) = (self.rect.width() as usize, self.rect.height() as usize);
        let (col, row) = (p % w, p / w);
        let mut sum = [0.0f32; ACC];
        for r in row.saturating_sub(1)..(row + 2).min(h) {
            for c in col.saturating_sub(1)..(col + 2).min(w) {
                let a = &self.acc[((r * w + c) * ns + side) * ACC..][..ACC];
                for (s, v) in sum.iter_mut().zip(a) {
                    *s += v;
                }
            }
        }
        (sum[0] > WEIGHT_EPS).then(|| {
            let inv = 1.0 / sum[0];
            (
                [sum[1] * inv, sum[2] * inv, sum[3] * inv],
                [sum[4] * inv, sum[5] * inv, sum[6] * inv],
                sum[7] * inv,
            )
        })
    }
}

/// `n` zeros, written rather than allocated zeroed.
///
/// Why: `vec![0.0; n]` asks the allocator for zeroed memory, which for a large block is
/// fresh pages that the kernel maps to its shared zero page until first written; the
/// object image's first `+=` on each page then takes a copy-on-write fault whose TLB flush
/// interrupts every other thread of the process. Measured on the 1920 × 1080 full-frame
/// sphere with 2 threads: those flushes were 19% of all CPU time (`perf`:
/// `smp_call_function_many_cond` under `do_wp_page`). Writing the zeros up front faults
/// each page in once, writable, with no flush.
fn written_zeros(n: usize) -> Vec<f32> {
    let mut v = Vec::with_capacity(n);
    v.resize(n, 0.0);
    v
}

fn clamp_i32(v: f32) -> i32 {
    // `as` saturates; the clamp keeps later `+ 1` and differences away from overflow.
    (v as i32).clamp(i32::MIN / 4, i32::MAX / 4)
}

/// One side of one pixel, finished.
#[derive(Debug, Clone, Copy)]
struct SideSummary {
    /// The side's share of the pixel before clamping: `n / N`, or its filtered coverage.
    cover: f32,
    /// Their mean position within the pixel, each coordinate in `[0, 1)`.
    centre: [f32; 2],
    /// Their plain mean z (decides which square is on top).
    z_mean: f32,
    /// The running weighted average z of Step 6 (the pixel's z).
    z_filtered: f32,
    color: [f32; 3],
    opacity: [f32; 3],
}

/// Case 2 of Step 1: `(α, colour, opacity, z)` from the two constructed squares.
fn resolve_two_sides(
    front: Option<SideSummary>,
    back: Option<SideSummary>,
) -> Option<(f32, [f32; 3], [f32; 3], f32)> {
    let (top, bottom) = match (front, back) {
        (None, None) => return None,
        (Some(s), None) | (None, Some(s)) => {
            return Some((s.cover, s.color, s.opacity, s.z_filtered));
        }
        // Ties go to the front side.
        (Some(f), Some(b)) => {
            if b.z_mean < f.z_mean {
                (b, f)
            } else {
                (f, b)
            }
        }
    };
    let (a_top, a_bottom) = (top.cover.min(1.0), bottom.cover.min(1.0));
    let (s_top, s_bottom) = (a_top.sqrt(), a_bottom.sqrt());
    let overlap = square_overlap(
        inside_pixel(top.centre, s_top),
        s_top,
        inside_pixel(bottom.centre, s_bottom),
        s_bottom,
    );
    let (v_top, v_bottom) = (a_top, (a_bottom - overlap).max(0.0));
    let visible = v_top + v_bottom;
    if visible <= 0.0 {
        return None;
    }
    let mix = |t: f32, b: f32| (v_top * t + v_bottom * b) / visible;
    let color = [0, 1, 2].map(|c| mix(top.color[c], bottom.color[c]));
    let opacity = [0, 1, 2].map(|c| mix(top.opacity[c], bottom.opacity[c]));
    Some((
        visible,
        color,
        opacity,
        mix(top.z_filtered, bottom.z_filtered),
    ))
}

/// The centre of a constructed square of side `side` moved (as little as possible) so that
/// the square lies inside its pixel.
///
/// The thesis lets the squares leave the pixel ("these constructed squares are only for
/// calculation purposes"), but then a side that fully covers the pixel (a square of the
/// pixel's size whose points' mean is a little off-centre) leaves part of the other side's
/// square uncovered, and a closed surface's hidden back shows through its front in every
/// pixel (measured: a back colour weight of 0.23 under a front of α = 1). Kept inside the
/// pixel, the two squares' union is at most the pixel, α needs no clamp, and a full front
/// hides the back exactly; for partial coverage the squares sit where the thesis puts
/// them whenever they fit.
fn inside_pixel(centre: [f32; 2], side: f32) -> [f32; 2] {
    let half = 0.5 * side;
    centre.map(|c| c.clamp(half, 1.0 - half))
}

/// Area shared by two axis-aligned squares given by centre and side length.
pub(crate) fn square_overlap(c1: [f32; 2], s1: f32, c2: [f32; 2], s2: f32) -> f32 {
    let span = |a: f32, b: f32| {
        let lo = (a - s1 * 0.5).max(b - s2 * 0.5);
        let hi = (a + s1 * 0.5).min(b + s2 * 0.5);
        (hi - lo).max(0.0)
    };
    span(c1[0], c2[0]) * span(c1[1], c2[1])
}

mod bands;
mod merge;
mod splat;

pub use bands::Banding;

#[cfg(test)]
mod tests;
