//! The per-item kernels of Step 6: what one point, or one coverage piece, adds to the rows
//! of one band of the object image.
//!
//! Why a module of its own: the serial send and the parallel (binned) send of
//! [`super::bands`] must add exactly the same operands in the same order to every pixel, so
//! both call these functions and nothing else touches the per-pixel arrays. A point's
//! footprint and filter factors are always computed whole, from the point alone, whatever
//! part of it lies in the band; a piece's weights come from its cell alone. The band only
//! limits which rows receive the additions.

use super::{ACC, COVERAGE_VERTICES, CoverageBatch, PointBatch, SendStats, TAL, clamp_i32};
use crate::cellfilter::CellWeights;
use crate::clip::{GridClipper, signed_area};
use crate::filter::PixelFilter;
use crate::floor::{floor_f32, floor_f64};
use crate::rect::PixelRect;

/// What a send needs of the image, shared by its bands.
#[derive(Debug, Clone, Copy)]
pub(super) struct Geometry {
    pub rect: PixelRect,
    pub frame: PixelRect,
    /// Sides kept per pixel (1 or 2).
    pub ns: usize,
    /// Row length of the image, in pixels.
    pub rw: usize,
}

/// Rows `y0..y1` of the image and its slices of the per-pixel arrays.
#[derive(Debug)]
pub(super) struct Band<'a> {
    pub y0: i32,
    pub y1: i32,
    pub acc: &'a mut [f32],
    pub tally: &'a mut [f32],
    pub cov: &'a mut [f32],
}

/// Where one usable point goes: its side, own pixel and filter footprint (all in the
/// image; the footprint `i0..i1 × j0..j1` may be empty).
#[derive(Debug, Clone, Copy)]
pub(super) struct Reach {
    side: u32,
    /// The point's own pixel, if it is in the frame and in the image (it is tallied there).
    own: Option<(i32, i32)>,
    i0: i32,
    i1: i32,
    j0: i32,
    j1: i32,
}

impl Reach {
    /// Whether the point is tallied in its own pixel.
    pub(super) fn owns(&self) -> bool {
        self.own.is_some()
    }

    /// The rows this point adds anything to (own row and footprint), `lo..hi`; empty
    /// (`lo >= hi`) if it adds nothing.
    pub(super) fn rows(&self) -> (i32, i32) {
        let (mut lo, mut hi) = if self.i0 < self.i1 && self.j0 < self.j1 {
            (self.j0, self.j1)
        } else {
            (i32::MAX, i32::MIN)
        };
        if let Some((_, pj)) = self.own {
            lo = lo.min(pj);
            hi = hi.max(pj + 1);
        }
        (lo, hi)
    }
}

/// A point's fate: skipped (and why) or where it goes.
#[derive(Debug, Clone, Copy)]
pub(super) enum Class {
    /// Non-finite coordinate or z outside `[0, 1]`.
    OutsideVolume,
    /// Back-facing under `Sides::One`.
    Culled,
    /// Usable; `outside_bounds` if its own pixel is in the frame but not in the image.
    Point { reach: Reach, outside_bounds: bool },
}

/// Classifies point `k` of `batch` (see [`super::ObjectImage::send`]).
#[inline]
pub(super) fn classify(g: &Geometry, h: (f32, f32), batch: &PointBatch<'_>, k: usize) -> Class {
    let (hx, hy) = h;
    let (x, y, z) = (batch.x[k], batch.y[k], batch.z[k]);
    if !(x.is_finite() && y.is_finite() && (0.0..=1.0).contains(&z)) {
        return Class::OutsideVolume;
    }
    let side = if batch.front[k] {
        0
    } else if g.ns == 2 {
        1
    } else {
        return Class::Culled;
    };
    let rect = g.rect;
    let (pi, pj) = (clamp_i32(floor_f32(x)), clamp_i32(floor_f32(y)));
    let in_frame = g.frame.contains(pi, pj);
    let in_rect = rect.contains(pi, pj);
    // The footprint: pixels whose centre c has -h < c - p <= h, in the image.
    let lo =
        |v: f32, h: f32, min: i32| clamp_i32(floor_f32(v - h - 0.5)).saturating_add(1).max(min);
    let hi =
        |v: f32, h: f32, max: i32| clamp_i32(floor_f32(v + h - 0.5)).saturating_add(1).min(max);
    Class::Point {
        reach: Reach {
            side,
            own: (in_frame && in_rect).then_some((pi, pj)),
            i0: lo(x, hx, rect.x0),
            i1: hi(x, hx, rect.x1),
            j0: lo(y, hy, rect.y0),
            j1: hi(y, hy, rect.y1),
        },
        outside_bounds: in_frame && !in_rect,
    }
}

/// Scratch for [`splat_point`]: the filter factors of one footprint.
#[derive(Debug, Clone, Default)]
pub(super) struct Factors {
    wx: Vec<f32>,
    wy: Vec<f32>,
}

/// Adds point `k` of `batch`, which reaches `reach`, to the rows of `band`: its tally if
/// its own pixel is in the band (returns `tallied`), and its filtered colour, opacity and
/// z to the band's rows of its footprint. Returns `(tallied, splatted)`: whether it was
/// tallied here, and whether it added a non-zero filtered weight here.
#[inline]
pub(super) fn splat_point(
    g: &Geometry,
    filter: &PixelFilter,
    band: &mut Band<'_>,
    scratch: &mut Factors,
    batch: &PointBatch<'_>,
    k: usize,
    reach: &Reach,
) -> (bool, bool) {
    let (rect, ns, rw, side) = (g.rect, g.ns, g.rw, reach.side as usize);
    let (x, y, z) = (batch.x[k], batch.y[k], batch.z[k]);
    let c = [batch.color[0][k], batch.color[1][k], batch.color[2][k]];
    let o = [
        batch.opacity[0][k],
        batch.opacity[1][k],
        batch.opacity[2][k],
    ];
    let mut tallied = false;
    if let Some((pi, pj)) = reach.own
        && (band.y0..band.y1).contains(&pj)
    {
        let p = (pj - band.y0) as usize * rw + (pi - rect.x0) as usize;
        let t = &mut band.tally[(p * ns + side) * TAL..][..TAL];
        t[0] += 1.0;
        t[1] += x - floor_f32(x);
        t[2] += y - floor_f32(y);
        t[3] += z;
        t[4] += c[0];
        t[5] += c[1];
        t[6] += c[2];
        t[7] += o[0];
        t[8] += o[1];
        t[9] += o[2];
        tallied = true;
    }
    let (i0, i1, j0, j1) = (reach.i0, reach.i1, reach.j0, reach.j1);
    let (r0, r1) = (j0.max(band.y0), j1.min(band.y1));
    if i0 >= i1 || r0 >= r1 {
        return (tallied, false);
    }
    // Factors over the whole footprint, whatever part of it is in this band, so that
    // every band computes the same weights.
    let (cols, rows) = ((i1 - i0) as usize, (j1 - j0) as usize);
    if scratch.wx.len() < cols {
        scratch.wx.resize(cols, 0.0);
    }
    if scratch.wy.len() < rows {
        scratch.wy.resize(rows, 0.0);
    }
    let (wx, wy) = (&mut scratch.wx[..cols], &mut scratch.wy[..rows]);
    filter.factors(i0 as f32 + 0.5 - x, wx, j0 as f32 + 0.5 - y, wy);
    let vals = [1.0, c[0], c[1], c[2], o[0], o[1], o[2], z];
    let mut any = false;
    for row in r0..r1 {
        let fyw = wy[(row - j0) as usize];
        let base = (row - band.y0) as usize * rw + (i0 - rect.x0) as usize;
        let span = &mut band.acc[(base * ns) * ACC..((base + cols) * ns) * ACC];
        for (cell, &fxw) in span.chunks_exact_mut(ns * ACC).zip(wx.iter()) {
            let w = filter.combine(fxw, fyw);
            if w == 0.0 {
                continue;
            }
            any = true;
            let a = &mut cell[side * ACC..][..ACC];
            // `w * 1.0` is `w`: the same operands as `a[0] += w`.
            for (a, v) in a.iter_mut().zip(vals) {
                *a += w * v;
            }
        }
    }
    (tallied, any)
}

/// A coverage polygon's share of one cell, signed and in pixel units, ready to add.
#[derive(Debug, Clone, Copy)]
pub(super) struct CovPiece {
    pub side: u32,
    pub i: i32,
    pub j: i32,
    pub a: f64,
    pub mx: f64,
    pub my: f64,
}

/// Cuts sample `k` of `batch` along the grid and calls `f` with each piece, in order;
/// counts `outside_volume` and `culled_back`.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(super) fn clip_sample(
    clipper: &mut GridClipper,
    weights: &CellWeights,
    cells: PixelRect,
    ns: usize,
    batch: &CoverageBatch<'_>,
    k: usize,
    stats: &mut SendStats,
    f: impl FnMut(CovPiece),
) {
    let Some(side) = sample_side(ns, batch, k, stats) else {
        return;
    };
    let xs = &batch.poly_x[k * COVERAGE_VERTICES..][..COVERAGE_VERTICES];
    let ys = &batch.poly_y[k * COVERAGE_VERTICES..][..COVERAGE_VERTICES];
    let total = signed_area(xs, ys);
    if total == 0.0 {
        return;
    }
    let sign = total.signum();
    let scale = weights.scale();
    // Pieces are in cell units: area / s², moments / s³.
    let (ka, km) = (
        1.0 / f64::from(scale * scale),
        1.0 / f64::from(scale * scale * scale),
    );
    let mut f = f;
    clipper.clip(xs, ys, scale, cells, |p| {
        f(CovPiece {
            side,
            i: p.i,
            j: p.j,
            a: sign * ka * p.area,
            mx: sign * km * p.mx,
            my: sign * km * p.my,
        });
    });
}

/// The side sample `k` of `batch` is cut for, or `None` (counting `outside_volume` or
/// `culled_back`) if it is skipped.
#[inline]
pub(super) fn sample_side(
    ns: usize,
    batch: &CoverageBatch<'_>,
    k: usize,
    stats: &mut SendStats,
) -> Option<u32> {
    let xs = &batch.poly_x[k * COVERAGE_VERTICES..][..COVERAGE_VERTICES];
    let ys = &batch.poly_y[k * COVERAGE_VERTICES..][..COVERAGE_VERTICES];
    let usable = (0.0..=1.0).contains(&batch.z[k]) && xs.iter().chain(ys).all(|v| v.is_finite());
    if !usable {
        stats.outside_volume += 1;
        return None;
    }
    if batch.front[k] {
        Some(0)
    } else if ns == 2 {
        Some(1)
    } else {
        stats.culled_back += 1;
        None
    }
}

/// The image rows, `lo..=hi` (possibly empty), that every piece of (usable) sample `k`
/// can reach: those that see the cell rows of its bounding box within `cells`, computed
/// as [`GridClipper::clip`] finds them.
#[inline]
pub(super) fn sample_rows(
    weights: &CellWeights,
    rect: PixelRect,
    cells: PixelRect,
    batch: &CoverageBatch<'_>,
    k: usize,
) -> (i32, i32) {
    let ys = &batch.poly_y[k * COVERAGE_VERTICES..][..COVERAGE_VERTICES];
    let s = f64::from(weights.scale());
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &y in ys {
        let v = f64::from(y) * s;
        lo = lo.min(v);
        hi = hi.max(v);
    }
    let cell = |v: f64| floor_f64(v).clamp(-4.0e9, 4.0e9) as i64;
    let j0 = cell(lo).max(i64::from(cells.y0));
    let j1 = cell(hi).min(i64::from(cells.y1) - 1);
    if j0 > j1 {
        return (0, -1);
    }
    let (q0, _) = weights.pixels(j0 as i32, false);
    let (_, q1) = weights.pixels(j1 as i32, false);
    (q0.max(rect.y0), q1.min(rect.y1 - 1))
}

/// The image rows whose pixels see the piece's cell row, `lo..=hi` (possibly empty).
#[inline]
pub(super) fn piece_rows(weights: &CellWeights, rect: PixelRect, p: &CovPiece) -> (i32, i32) {
    let (q0, q1) = weights.pixels(p.j, false);
    (q0.max(rect.y0), q1.min(rect.y1 - 1))
}

/// Adds piece `p` to the band's pixels that see its cell. Returns `(any, positive)`:
/// whether it added something non-zero here, and something positive.
#[inline]
pub(super) fn splat_piece(
    weights: &CellWeights,
    g: &Geometry,
    band: &mut Band<'_>,
    p: &CovPiece,
) -> (bool, bool) {
    let (rect, ns, rw) = (g.rect, g.ns, g.rw);
    let (q0, q1) = piece_rows(weights, rect, p);
    let (q0, q1) = (q0.max(band.y0), q1.min(band.y1 - 1));
    let (mut any, mut positive) = (false, false);
    if q0 > q1 {
        return (any, positive);
    }
    let (px0, px1) = weights.pixels(p.i, true);
    let (px0, px1) = (px0.max(rect.x0), px1.min(rect.x1 - 1));
    let side = p.side as usize;
    for q in q0..=q1 {
        let row = (q - band.y0) as usize * rw;
        for pp in px0..=px1 {
            let [w, dx, dy] = weights.at(pp, q, p.i, p.j);
            let add = p.a * f64::from(w) + p.mx * f64::from(dx) + p.my * f64::from(dy);
            if add == 0.0 {
                continue;
            }
            any = true;
            positive |= add > 0.0;
            band.cov[(row + (pp - rect.x0) as usize) * ns + side] += add as f32;
        }
    }
    (any, positive)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filter::{FilterKind, PixelFilter};

    /// The parallel coverage path lists a sample only in the bands of
    /// [`sample_rows`]: every piece it is cut into must reach only those rows.
    #[test]
    fn sample_rows_hold_every_piece_row() {
        let rect = PixelRect::new(-3, 2, 30, 25);
        let mut clipper = GridClipper::default();
        for (kind, w) in [
            (FilterKind::Box, 1.0),
            (FilterKind::Gaussian, 2.0),
            (FilterKind::CatmullRom, 4.0),
        ] {
            let filter = PixelFilter::new(kind, w, w).unwrap();
            let weights = filter.cells();
            let cells = weights.cell_range(rect);
            let mut checked = 0;
            for k in 0..400 {
                // Octagons of 0.3 to 3 px around points scattered over and past the image.
                let (cx, cy) = ((k * 37 % 41) as f32 - 6.0, (k * 53 % 31) as f32 - 2.7);
                let r = 0.15 + (k % 10) as f32 * 0.15;
                let (mut xs, mut ys) = (vec![], vec![]);
                for v in 0..COVERAGE_VERTICES {
                    let a = v as f32 * 0.785 + k as f32 * 0.1;
                    xs.push(cx + r * a.cos() + 0.31 * (k % 3) as f32);
                    ys.push(cy + r * a.sin() + 0.17 * (k % 5) as f32);
                }
                let (z, front) = ([0.5], [true]);
                let batch = CoverageBatch {
                    poly_x: &xs,
                    poly_y: &ys,
                    z: &z,
                    front: &front,
                };
                let (lo, hi) = sample_rows(weights, rect, cells, &batch, 0);
                let mut stats = SendStats::default();
                clip_sample(
                    &mut clipper,
                    weights,
                    cells,
                    1,
                    &batch,
                    0,
                    &mut stats,
                    |p| {
                        let (q0, q1) = piece_rows(weights, rect, &p);
                        if q0 <= q1 {
                            assert!(lo <= q0 && q1 <= hi, "{} sample {k}", kind.name());
                            checked += 1;
                        }
                    },
                );
            }
            assert!(checked > 400, "{checked}");
        }
    }
}
