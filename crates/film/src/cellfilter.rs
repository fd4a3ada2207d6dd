//! The pixel filter integrated over grid cells, for coverage.
//!
//! Why: coverage arrives cut along a grid (see [`crate::clip`]): per cell, the signed area
//! `a` of a piece of surface and its first moment `m` about the cell's centre. Weighting
//! each piece by the filter at its centroid (a point rule) leaves a fully covered pixel's α
//! at the mercy of how the pieces happen to tile the filter's support: with the gaussian
//! 2×2 the point rule scatters by about 1% between pixels. Instead each piece is weighted by
//! the filter *averaged over its cell*, corrected to first order by where in the cell the
//! piece lies:
//!
//! ```text
//! α(P) += a · W(e) + m_x · Dx(e) + m_y · Dy(e)       (e: the cell's place relative to P)
//! W  = (1/|C|) ∫_C w(P − x) dx                        (the cell-averaged weight)
//! Dx = (1/|C|) ∫_C ∂/∂x w(P − x) dx                   (the cell-averaged slope), likewise Dy
//! ```
//!
//! This is exact when the cell is fully covered (then `Σ a = |C|` and `Σ m = 0` over its
//! pieces, and the weights of all cells sum to 1, so an interior pixel's α is exactly 1 for
//! every filter) and when the filter is linear over the cell; otherwise it is first order in
//! the piece's offset within a partly covered cell.
//!
//! The grid: pixel cells for a box 1×1 (which is then exact everywhere: `W = 1` for the
//! pixel's own cell, all else 0), half-pixel cells (`scale` 2) for every other filter. The
//! support edges of an integer-width filter lie on half-pixel lines, so over a half-pixel
//! cell the filter is smooth and the first-order rule is good (on pixel cells, the gaussian
//! 2×2's cut at ±1 falls mid-cell and the slope term overshoots by ~1% next to an edge).
//!
//! The tables are built once per filter by midpoint integration of the continuous filter
//! function (not of the interpolation tables), normalised so that the weights sum to 1
//! exactly; the slopes are differences of the filter across the cell, taken just inside it,
//! so that a support edge on a cell edge (the box 1×1) gives no slope.
//!
//! Indexing: with `s` cells per pixel, cell column `i` spans `[i/s, (i+1)/s)` and pixel `p`
//! sees it at `e = s·p − i`; the cell's offsets `p + ½ − x` then run over
//! `[e/s + ½ − 1/s, e/s + ½]`.

use crate::rect::PixelRect;

/// Midpoint samples per cell for the 1D integrals of separable filters.
const SAMPLES_1D: usize = 1024;
/// Midpoint samples per cell side for non-separable filters (2D integrals).
const SAMPLES_2D: usize = 32;
/// How far inside a cell the slope's end values are taken.
const INSIDE: f64 = 1e-9;

/// The cells one pixel sees along one axis: `e` in `e0..=e1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Span {
    e0: i32,
    e1: i32,
}

impl Span {
    /// Cells whose offset range `[e/s + ½ − 1/s, e/s + ½]` meets the support `(−h, h]`.
    fn new(h: f64, s: i32) -> Self {
        let sf = f64::from(s);
        // e/s + ½ > −h  and  e/s + ½ − 1/s < h.
        let e0 = (sf * (-h - 0.5)).floor() as i32 + 1;
        let e1 = (sf * (h - 0.5) + 1.0).ceil() as i32 - 1;
        Self { e0, e1: e1.max(e0) }
    }

    fn len(self) -> usize {
        (self.e1 - self.e0 + 1) as usize
    }

    /// The offset range `(lo, hi)` of cell `e`.
    fn range(self, e: i32, s: i32) -> (f64, f64) {
        let sf = f64::from(s);
        let hi = f64::from(e) / sf + 0.5;
        (hi - 1.0 / sf, hi)
    }
}

/// Cell-averaged weights `W`, `Dx`, `Dy` of a filter for the cells a pixel sees.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CellWeights {
    scale: i32,
    x: Span,
    y: Span,
    /// `(w, dx, dy)` at index `(ey − y.e0) · x.len() + (ex − x.e0)`.
    table: Vec<[f32; 3]>,
}

impl CellWeights {
    /// Tables for a separable filter `fx(x) · fy(y)` with half widths `hx`, `hy`
    /// (unnormalised factors, 0 outside their support), on `scale` cells per pixel.
    pub(crate) fn separable(
        fx: impl Fn(f64) -> f64,
        hx: f64,
        fy: impl Fn(f64) -> f64,
        hy: f64,
        scale: i32,
    ) -> Self {
        let (sx, x) = axis_table(fx, hx, scale);
        let (sy, y) = axis_table(fy, hy, scale);
        let mut table = Vec::with_capacity(x.len() * y.len());
        for &(gy, dgy) in &y {
            for &(gx, dgx) in &x {
                table.push([(gx * gy) as f32, (dgx * gy) as f32, (gx * dgy) as f32]);
            }
        }
        Self {
            scale,
            x: sx,
            y: sy,
            table,
        }
    }

    /// Tables for a non-separable filter `f(dx, dy)` (unnormalised, 0 outside the box of
    /// half widths `hx`, `hy`), on `scale` cells per pixel.
    pub(crate) fn general(f: impl Fn(f64, f64) -> f64, hx: f64, hy: f64, scale: i32) -> Self {
        let (sx, sy) = (Span::new(hx, scale), Span::new(hy, scale));
        let m = SAMPLES_2D;
        let at = |lo: f64, hi: f64, k: usize| lo + (k as f64 + 0.5) * (hi - lo) / m as f64;
        let mut raw = Vec::with_capacity(sx.len() * sy.len());
        let mut total = 0.0;
        for ey in sy.e0..=sy.e1 {
            let (ylo, yhi) = sy.range(ey, scale);
            for ex in sx.e0..=sx.e1 {
                let (xlo, xhi) = sx.range(ex, scale);
                let (mut w, mut dx, mut dy) = (0.0, 0.0, 0.0);
                for a in 0..m {
                    let (ty, tx) = (at(ylo, yhi, a), at(xlo, xhi, a));
                    for b in 0..m {
                        w += f(at(xlo, xhi, b), ty);
                    }
                    dx += f(xlo + INSIDE, ty) - f(xhi - INSIDE, ty);
                    dy += f(tx, ylo + INSIDE) - f(tx, yhi - INSIDE);
                }
                // Per unit area: the mean over the cell; slopes per unit length across it.
                let s = f64::from(scale);
                let (w, dx, dy) = (w / (m * m) as f64, dx * s / m as f64, dy * s / m as f64);
                total += w;
                raw.push([w, dx, dy]);
            }
        }
        // The weights of one pixel's cells, each times the cell area, sum to 1.
        let cell_area = 1.0 / f64::from(scale * scale);
        let inv = if total != 0.0 {
            1.0 / (total * cell_area)
        } else {
            0.0
        };
        let table = raw
            .into_iter()
            .map(|e| e.map(|v| (v * inv) as f32))
            .collect();
        Self {
            scale,
            x: sx,
            y: sy,
            table,
        }
    }

    /// Cells per pixel along each axis.
    pub(crate) fn scale(&self) -> i32 {
        self.scale
    }

    /// The cells whose pieces reach a pixel of `rect` (in cell units).
    pub(crate) fn cell_range(&self, rect: PixelRect) -> PixelRect {
        // Pixel p sees cells i = s·p − e for e in e0..=e1.
        let s = self.scale;
        let lo = |p: i32, span: Span| p.saturating_mul(s).saturating_sub(span.e1);
        let hi = |p: i32, span: Span| {
            p.saturating_sub(1)
                .saturating_mul(s)
                .saturating_sub(span.e0)
                .saturating_add(1)
        };
        PixelRect::new(
            lo(rect.x0, self.x),
            lo(rect.y0, self.y),
            hi(rect.x1, self.x),
            hi(rect.y1, self.y),
        )
    }

    /// The pixels that see cell column `i` (`x`) or row `i` (`!x`): `p0..=p1`.
    #[inline]
    pub(crate) fn pixels(&self, i: i32, x: bool) -> (i32, i32) {
        let span = if x { self.x } else { self.y };
        // e0 <= s·p − i <= e1: p from ⌈(i + e0) / s⌉ to ⌊(i + e1) / s⌋. The scale is 1 or 2
        // (see `PixelFilter::new`); a division by a run-time divisor was a visible part of
        // each coverage piece's cost.
        let (a, b) = (i + span.e0, i + span.e1);
        match self.scale {
            1 => (a, b),
            2 => ((a >> 1) + (a & 1), b >> 1),
            s => (
                a.div_euclid(s) + i32::from(a.rem_euclid(s) != 0),
                b.div_euclid(s),
            ),
        }
    }

    /// `(W, Dx, Dy)` for cell `(i, j)` seen from pixel `(p, q)`; 0 when it does not see it.
    #[inline]
    pub(crate) fn at(&self, p: i32, q: i32, i: i32, j: i32) -> [f32; 3] {
        let (ex, ey) = (self.scale * p - i, self.scale * q - j);
        if ex < self.x.e0 || ex > self.x.e1 || ey < self.y.e0 || ey > self.y.e1 {
            return [0.0; 3];
        }
        let idx = (ey - self.y.e0) as usize * self.x.len() + (ex - self.x.e0) as usize;
        self.table.get(idx).copied().unwrap_or([0.0; 3])
    }
}

/// `(W(e), D(e))` for the cells of [`Span::new`]: `W` the mean of `f` over the cell and `D`
/// its change across the cell per unit length, `(f(lo⁺) − f(hi⁻)) · s`, normalised so that
/// `Σ W / s = 1`.
fn axis_table(f: impl Fn(f64) -> f64, h: f64, s: i32) -> (Span, Vec<(f64, f64)>) {
    let span = Span::new(h, s);
    let n = SAMPLES_1D;
    let mut raw = Vec::with_capacity(span.len());
    let mut total = 0.0;
    for e in span.e0..=span.e1 {
        let (lo, hi) = span.range(e, s);
        let step = (hi - lo) / n as f64;
        let w: f64 = (0..n).map(|k| f(lo + (k as f64 + 0.5) * step)).sum::<f64>() / n as f64;
        let d = (f(lo + INSIDE) - f(hi - INSIDE)) * f64::from(s);
        total += w;
        raw.push((w, d));
    }
    let inv = if total != 0.0 {
        f64::from(s) / total
    } else {
        0.0
    };
    (
        span,
        raw.into_iter().map(|(w, d)| (w * inv, d * inv)).collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Σ W · cell area` over the cells one pixel sees.
    fn sum_w(c: &CellWeights) -> f64 {
        let s = f64::from(c.scale);
        c.table.iter().map(|e| f64::from(e[0])).sum::<f64>() / (s * s)
    }

    fn close(a: f32, b: f32) -> bool {
        (a - b).abs() < 1e-6
    }

    #[test]
    fn box_one_by_one_on_pixel_cells_is_the_identity() {
        let boxf = |t: f64| if t.abs() > 0.5 { 0.0 } else { 1.0 };
        let c = CellWeights::separable(boxf, 0.5, boxf, 0.5, 1);
        let r = PixelRect::new(2, 3, 5, 7);
        assert_eq!(c.cell_range(r), r);
        assert_eq!(c.at(3, 4, 3, 4), [1.0, 0.0, 0.0]);
        assert_eq!(c.at(3, 4, 4, 4), [0.0; 3]);
        assert_eq!(c.pixels(7, true), (7, 7));
    }

    #[test]
    fn box_two_by_two_on_half_cells_by_hand() {
        // Normalised factor 1/2 on [−1, 1]. Pixel 0 (centre ½) sees half-cells [−½, 0),
        // [0, ½), [½, 1), [1, 3/2): each fully inside, mean 1/2 per axis, W = 1/4; no slope
        // inside; the slope at the support edges: the cell [−½, 0) has offsets [½, 1], and
        // f(½⁺) − f(1⁻) = 0.
        let boxf = |t: f64| if t.abs() > 1.0 { 0.0 } else { 1.0 };
        let c = CellWeights::separable(boxf, 1.0, boxf, 1.0, 2);
        for i in -1..=2 {
            assert!(
                close(c.at(0, 0, i, 0)[0], 0.25),
                "{i}: {:?}",
                c.at(0, 0, i, 0)
            );
            assert!(close(c.at(0, 0, i, 0)[1], 0.0));
        }
        assert_eq!(c.at(0, 0, 3, 0), [0.0; 3]);
        assert_eq!(c.at(0, 0, -2, 0), [0.0; 3]);
        // Half-cell 2, [1, 3/2), is seen by pixels 0 (offsets [−1, −½]) and 1.
        assert_eq!(c.pixels(2, true), (0, 1));
        // Pixels 0..2 see half-cells −1..=4.
        assert_eq!(
            c.cell_range(PixelRect::new(0, 0, 2, 1)),
            PixelRect::new(-1, -1, 5, 3)
        );
        assert!((sum_w(&c) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn pixels_and_at_agree() {
        let g = |t: f64| {
            if t.abs() > 1.0 {
                0.0
            } else {
                (-2.0 * t * t).exp()
            }
        };
        let c = CellWeights::separable(g, 1.0, g, 1.0, 2);
        for i in -5..5 {
            let (p0, p1) = c.pixels(i, true);
            for p in -6..6 {
                let seen = c.at(p, 0, i, 0)[0] != 0.0;
                assert_eq!(seen, (p0..=p1).contains(&p), "cell {i} pixel {p}");
            }
        }
    }

    #[test]
    fn pixels_on_half_cells_agree_with_the_division() {
        let g = |t: f64| (1.0 - t.abs() / 2.0).max(0.0);
        for scale in [1, 2, 3] {
            let c = CellWeights::separable(g, 2.0, g, 1.5, scale);
            for i in -40..40 {
                for (x, span) in [(true, c.x), (false, c.y)] {
                    let (a, b) = (i + span.e0, i + span.e1);
                    let s = f64::from(scale);
                    let want = (
                        (f64::from(a) / s).ceil() as i32,
                        (f64::from(b) / s).floor() as i32,
                    );
                    assert_eq!(c.pixels(i, x), want, "scale {scale} cell {i}");
                }
            }
        }
    }

    #[test]
    fn slopes_match_a_shifted_point_where_the_filter_is_linear() {
        // A triangle of half width 2 on pixel cells: over the cell at offsets [½, 3/2] it is
        // the line 1 − t/2. Normalised by ∫ = 2: W = f(1)/2 = 1/4, and a point at δ right of
        // the cell centre has f(1 − δ)/2 = 1/4 + δ/4, so Dx = 1/4.
        let tri = |t: f64| (1.0 - t.abs() / 2.0).max(0.0);
        let one = |_t: f64| 1.0;
        let c = CellWeights::separable(tri, 2.0, one, 0.5, 1);
        let [w, dx, _] = c.at(1, 0, 0, 0);
        assert!(close(w, 0.25) && close(dx, 0.25), "{w} {dx}");
    }

    #[test]
    fn general_tables_sum_to_one_and_are_symmetric() {
        let disk = |x: f64, y: f64| if x * x + y * y < 1.0 { 1.0 } else { 0.0 };
        let c = CellWeights::general(disk, 1.0, 1.0, 2);
        assert!((sum_w(&c) - 1.0).abs() < 1e-6);
        // Pixel 0's half-cells −1 and 2 are mirror images; their slopes are opposite.
        let (a, b) = (c.at(0, 0, -1, 0), c.at(0, 0, 2, 0));
        assert!(
            close(a[0], b[0]) && close(a[1], -b[1]) && a[1] != 0.0,
            "{a:?} {b:?}"
        );
        assert!(close(c.at(0, 0, 0, 2)[0], b[0]));
        // The separable and general paths agree on a separable filter.
        let g = |t: f64| {
            if t.abs() > 1.0 {
                0.0
            } else {
                (-2.0 * t * t).exp()
            }
        };
        let sep = CellWeights::separable(g, 1.0, g, 1.0, 2);
        let two_d = CellWeights::general(|x, y| g(x) * g(y), 1.0, 1.0, 2);
        for (s, q) in sep.table.iter().zip(&two_d.table) {
            for k in 0..3 {
                assert!((s[k] - q[k]).abs() < 2e-3, "{s:?} {q:?}");
            }
        }
    }
}
