//! Resizing a dice from its mapped shading lattice: the shading lattice by *area*, the
//! sampling lattice by the true lengths of its rows, and whether its interior positions
//! must be mapped rather than interpolated.
//!
//! ## Why
//! A dice is first sized from a piece's nine points ([`crate::optimised`]). On a primitive
//! only a few pixels across those nine points say little: a sphere seen from its pole has
//! all nine on one line (zero area), and its equator's u-line through three points is 4r
//! long where the circle is 2πr. Sizing by the nine points' *edges* then both oversamples
//! the shading (cells of 0.6 px² at ShadingRate 1, 1.77 shaded points per required one on
//! a sphere of radius 1.76 px) and undersamples the sampling lattice (the equator cut in
//! 16 where the 0.5 px sampling spacing asks for 22), so its coverage polygon fell 10%
//! short of the disk.
//!
//! ## Shading: by area, edges bounded
//! RISpec defines ShadingRate as "the area in pixels of the region a shading sample
//! covers". Once the first shading lattice is mapped, its cells' areas and its rows' and
//! columns' chains of chords are known. [`resize`] picks the coarser lattice `mu' × mv'`
//! (at most the first one's size, an even number of rows where the first had one) with the
//! fewest points `(mu' + 1)(mv' + 1)` where each shading point's region — the mean area
//! of the cells around it — is at most ShadingRate, no single cell more than
//! [`CELL_FACTOR`] times it, and no edge longer than [`EDGE_FACTOR`] · √ShadingRate, so
//! the shading stays smooth. (A uniform lattice in u-v cannot make a perspective sphere's
//! cells even: its largest cell is half as large again as its mean, so a bound on every
//! cell would keep the first lattice there.) All three are *estimated* on the first
//! lattice: a new cell's area as the first cells' areas it overlaps (their area spread
//! evenly over each cell: the prefix sums, bilinear), a new edge's length as the chain of
//! the first lattice's chords under it (lerped between the two rows or columns it lies
//! between), within [`ESTIMATE_MARGIN`] of the bounds. The resized lattice is then mapped
//! and checked ([`meets`]); where it breaks a bound the dice falls back to its first
//! shading lattice.
//!
//! ## Sampling: by the chains and the curvature
//! The sampling intervals per shading interval are `ceil(chain / m' / sampling spacing)`,
//! the chain being the longest row's (column's) chain of chords, never fewer than the
//! first sizing had, within [`crate::optimised::DICE_LATTICE_MAX`]. Coverage polygons are
//! inscribed in the surface's outline, so on a silhouette of radius of curvature R a few
//! pixels wide the sampling spacing's chords cut off a visible fraction (`c² / 6R²`: 2.6%
//! for 16 chords round a sphere of radius 1.76 px); where the shading lattice's bends say
//! R is that small, the sampling chords are also kept to [`CURVE`] · R.
//!
//! ## Exact positions where chords sag
//! The sampling lattice's interior positions are interpolated from the shading lattice
//! (the `lattice` module), off the surface by `h² / 8 · |P''|` at most. [`needs_exact`]
//! estimates that sag from the mapped lattice's second differences (`Δ²P ≈ h² P''`) and
//! asks for the interior to be mapped when it exceeds [`SAG_TOL`] pixels, so coverage
//! follows the true silhouette of small, curved primitives; on large ones the chords' sag
//! is far below a pixel's hundredth and the interpolation stands.

use crate::lattice::Dims;
use crate::measure;
use crate::optimised::DICE_LATTICE_MAX;
use crate::options::Spacings;

/// A shading cell's edge may reach this many shading spacings (√ShadingRate).
pub const EDGE_FACTOR: f32 = 2.0;
/// A single cell may cover this many times ShadingRate, where the cells around its corners
/// are smaller (the mean around each shading point is still at most ShadingRate).
pub const CELL_FACTOR: f32 = 1.5;
/// Estimated areas and edges must stay within this fraction of their bounds.
pub const ESTIMATE_MARGIN: f32 = 1.0;
/// Sampling chords along a curve are at most this fraction of its radius of curvature R
/// (estimated from the shading lattice's bends): the inscribed polygon of a curved
/// silhouette then falls short of it by about `c² / 6R²` ≤ 1.2% of its area.
pub const CURVE: f32 = 0.27;
/// A turn between chords above this (radians, about 97°) is a fold, not a curve.
pub const FOLD_BEND: f32 = 1.7;
/// Interpolated interior positions stand while their estimated sag is at most this (px).
pub const SAG_TOL: f32 = 0.01;

/// The mapped shading lattice of a dice: rows of `mu + 1` points, `mv + 1` rows.
pub(crate) struct Mapped<'a> {
    pub x: &'a [f32],
    pub y: &'a [f32],
    pub d: Dims,
}

impl Mapped<'_> {
    fn at(&self, k: usize, l: usize) -> [f32; 2] {
        let w = (self.d.nu / self.d.ru) as usize + 1;
        [self.x[l * w + k], self.y[l * w + k]]
    }
}

/// `a ≤ b`, false when either is NaN.
fn le<T: PartialOrd>(a: T, b: T) -> bool {
    a <= b
}

fn dist(p: [f32; 2], q: [f32; 2]) -> f32 {
    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt()
}

/// Bilinear lookup in a `(rows) × (cols)` table at fractional (col, row).
fn bilerp(t: &[f32], cols: usize, rows: usize, c: f32, r: f32) -> f32 {
    let k = (c.floor() as usize).min(cols - 2);
    let l = (r.floor() as usize).min(rows - 2);
    let (fu, fv) = (c - k as f32, r - l as f32);
    let g = |k: usize, l: usize| t[l * cols + k];
    let top = g(k, l) + (g(k + 1, l) - g(k, l)) * fu;
    let bottom = g(k, l + 1) + (g(k + 1, l + 1) - g(k, l + 1)) * fu;
    top + (bottom - top) * fv
}

/// The dice's sizes after resizing (see the module docs), and the sizes to fall back on
/// should the resized lattice, once mapped, not meet the bounds ([`meets`]): the first
/// shading lattice with the sampling resized. Both `d` when the lattice has a non-finite
/// point.
pub(crate) fn resize(m: &Mapped<'_>, sp: Spacings) -> (Dims, Dims) {
    let d = m.d;
    let (mu, mv) = d.shading();
    let (mu, mv) = (mu as usize, mv as usize);
    let (w, h) = (mu + 1, mv + 1);
    if !m.x.iter().chain(m.y).all(|v| v.is_finite()) {
        return (d, d);
    }
    // Prefix tables: area from the origin, chain along each row, chain down each column.
    let mut area = vec![0.0f32; w * h];
    let mut cu = vec![0.0f32; w * h];
    let mut cv = vec![0.0f32; w * h];
    for l in 0..h {
        for k in 0..w {
            let n = l * w + k;
            if k > 0 {
                cu[n] = cu[n - 1] + dist(m.at(k - 1, l), m.at(k, l));
            }
            if l > 0 {
                cv[n] = cv[n - w] + dist(m.at(k, l - 1), m.at(k, l));
            }
            if k > 0 && l > 0 {
                let a = measure::quad_area(
                    m.at(k - 1, l - 1),
                    m.at(k, l - 1),
                    m.at(k, l),
                    m.at(k - 1, l),
                ) as f32;
                area[n] = a + area[n - 1] + area[n - w] - area[n - w - 1];
            }
        }
    }
    let lu = (0..h).map(|l| cu[l * w + mu]).fold(0.0, f32::max);
    let lv = (0..w).map(|k| cv[mv * w + k]).fold(0.0, f32::max);
    let sr = sp.shading * sp.shading;
    let (max_area, max_edge) = (
        ESTIMATE_MARGIN * sr,
        ESTIMATE_MARGIN * EDGE_FACTOR * sp.shading,
    );
    let mut cells = Vec::new();
    let mut fits = |nu: usize, nv: usize| {
        let (su, sv) = (mu as f32 / nu as f32, mv as f32 / nv as f32);
        let s = |t: &[f32], c: usize, r: usize| bilerp(t, w, h, c as f32 * su, r as f32 * sv);
        cells.clear();
        for r in 0..=nv {
            for c in 0..=nu {
                if c < nu && s(&cu, c + 1, r) - s(&cu, c, r) > max_edge {
                    return false;
                }
                if r < nv && s(&cv, c, r + 1) - s(&cv, c, r) > max_edge {
                    return false;
                }
                if c < nu && r < nv {
                    let a = s(&area, c + 1, r + 1) - s(&area, c, r + 1) - s(&area, c + 1, r)
                        + s(&area, c, r);
                    cells.push(a);
                }
            }
        }
        regions_fit(&cells, nu, nv, max_area)
    };
    let total = area[w * h - 1];
    let (mut best, mut cost) = ((mu, mv), (mu + 1) * (mv + 1));
    let min_u = ((lu / max_edge).ceil() as usize).clamp(1, mu);
    for nu in min_u..=mu {
        let by_area = (total / (max_area * nu as f32)).ceil() as usize;
        let min_v = ((lv / max_edge).ceil() as usize).max(by_area).max(1);
        for nv in (min_v..=mv).filter(|&n| keeps_middle(mv, n)) {
            if (nu + 1) * (nv + 1) >= cost {
                break;
            }
            if fits(nu, nv) {
                (best, cost) = ((nu, nv), (nu + 1) * (nv + 1));
                break;
            }
        }
    }
    let (bend_u, bend_v) = bends(m);
    let (curve_u, curve_v) = (mu as f32 * bend_u / CURVE, mv as f32 * bend_v / CURVE);
    let r = |chain: f32, curve: f32, m: usize, first: u32| {
        let want = ((chain / m as f32 / sp.sampling).ceil() as u32).max(1);
        let bent = (curve / m as f32).ceil() as u32;
        let had = first.div_ceil(m as u32);
        want.max(bent)
            .max(had)
            .min((DICE_LATTICE_MAX as u32 / m as u32).max(1))
    };
    let sized = |(mu, mv): (usize, usize)| {
        let (ru, rv) = (r(lu, curve_u, mu, d.nu), r(lv, curve_v, mv, d.nv));
        Dims {
            nu: mu as u32 * ru,
            nv: mv as u32 * rv,
            ru,
            rv,
        }
    };
    (sized(best), sized((mu, mv)))
}

/// The largest bend (the turning angle between two successive chords, in radians: a
/// circle's chord over its radius) along the rows and along the columns of the mapped
/// lattice. Uneven speed along a straight line is no bend; a turn over [`FOLD_BEND`] is a
/// fold, and there is no curve to follow.
fn bends(m: &Mapped<'_>) -> (f32, f32) {
    let (mu, mv) = m.d.shading();
    let (mu, mv) = (mu as usize, mv as usize);
    let bend = |p: [f32; 2], q: [f32; 2], r: [f32; 2]| {
        let (a, b) = ([q[0] - p[0], q[1] - p[1]], [r[0] - q[0], r[1] - q[1]]);
        let turn = (a[0] * b[1] - a[1] * b[0])
            .abs()
            .atan2(a[0] * b[0] + a[1] * b[1]);
        // Written so that a NaN or a degenerate chord (a pole's row) counts as no bend.
        let long = dist(p, q).min(dist(q, r)) > 1e-4;
        if long && turn <= FOLD_BEND { turn } else { 0.0 }
    };
    let (mut bu, mut bv) = (0.0f32, 0.0f32);
    for l in 0..=mv {
        for k in 0..=mu {
            if k > 0 && k < mu {
                bu = bu.max(bend(m.at(k - 1, l), m.at(k, l), m.at(k + 1, l)));
            }
            if l > 0 && l < mv {
                bv = bv.max(bend(m.at(k, l - 1), m.at(k, l), m.at(k, l + 1)));
            }
        }
    }
    (bu, bv)
}

/// Does `m` intervals keep the middle line that `first` intervals have (both even, or
/// `first` odd)? A piece's middle lines are where a pole-on quadric folds (its silhouette,
/// v = ½ on a whole sphere): a lattice line there keeps the coverage on the silhouette,
/// where a line beside it would cut the fold off by the sagitta of its angle.
fn keeps_middle(first: usize, m: usize) -> bool {
    !first.is_multiple_of(2) || m.is_multiple_of(2)
}

/// Does each shading point of a `nu × nv` lattice of cell areas `cells` (row-major) cover
/// at most `max_area`, its region being the mean of the cells around it, and no cell more
/// than [`CELL_FACTOR`] times that?
fn regions_fit(cells: &[f32], nu: usize, nv: usize, max_area: f32) -> bool {
    if !cells.iter().all(|&a| le(a, CELL_FACTOR * max_area)) {
        return false;
    }
    for r in 0..=nv {
        for c in 0..=nu {
            let (c0, c1) = (c.saturating_sub(1), c.min(nu - 1));
            let (r0, r1) = (r.saturating_sub(1), r.min(nv - 1));
            let (mut sum, mut n) = (0.0, 0.0);
            for rr in r0..=r1 {
                for cc in c0..=c1 {
                    sum += cells[rr * nu + cc];
                    n += 1.0;
                }
            }
            if sum > max_area * n {
                return false;
            }
        }
    }
    true
}

/// Does the mapped lattice meet the bounds [`resize`] estimated: every shading point's
/// region (the mean of its cells) at most ShadingRate, every cell at most [`CELL_FACTOR`]
/// times that, every edge at most [`EDGE_FACTOR`] · √ShadingRate?
pub(crate) fn meets(m: &Mapped<'_>, sp: Spacings) -> bool {
    let (mu, mv) = m.d.shading();
    let (mu, mv) = (mu as usize, mv as usize);
    let (sr, edge) = (sp.shading * sp.shading, EDGE_FACTOR * sp.shading);
    let mut cells = Vec::with_capacity(mu * mv);
    for l in 0..=mv {
        for k in 0..=mu {
            if k < mu && !le(dist(m.at(k, l), m.at(k + 1, l)), edge) {
                return false;
            }
            if l < mv && !le(dist(m.at(k, l), m.at(k, l + 1)), edge) {
                return false;
            }
            if k < mu && l < mv {
                let (a, b) = (m.at(k, l), m.at(k + 1, l));
                cells.push(measure::quad_area(a, b, m.at(k + 1, l + 1), m.at(k, l + 1)) as f32);
            }
        }
    }
    regions_fit(&cells, mu, mv, sr)
}

/// Should the dice's interior lattice points be mapped? When the interpolation's sag,
/// estimated as an eighth of the largest second difference along the shading rows and
/// columns, exceeds [`SAG_TOL`], when a direction cut into sampling intervals has a
/// single shading interval (no second difference to tell), or when a point is not finite
/// (mapped, the points beside it stay finite and exact).
pub(crate) fn needs_exact(m: &Mapped<'_>) -> bool {
    let d = m.d;
    let (mu, mv) = d.shading();
    let finite = m.x.iter().chain(m.y).all(|v| v.is_finite());
    if !finite || (mu < 2 && d.ru > 1) || (mv < 2 && d.rv > 1) {
        return true;
    }
    let [su, sv] = interpolation_sags(m);
    su.max(sv) > SAG_TOL
}

/// Micro-quad mode: does the dice keep its sampling lattice `m.d` (mapped exactly, one quad
/// per sampling cell) instead of sending one quad per shading cell? When its chords sag:
/// the estimate of [`needs_exact`] over the directions cut into sampling intervals, or,
/// along such a direction with a single shading interval, `line_sags` (along u, along v:
/// the piece's own lines through its nine points, `micro::line_sags`), above [`SAG_TOL`].
/// Unlike [`needs_exact`], points that map to nothing count as no sag: the quads' concern
/// is the silhouette, and a trimmed dice stays one quad per shading cell.
pub(crate) fn keeps_sampling_lattice(m: &Mapped<'_>, line_sags: [f32; 2]) -> bool {
    let d = m.d;
    let (mu, mv) = d.shading();
    let [su, sv] = interpolation_sags(m);
    let su = if mu < 2 && d.ru > 1 { line_sags[0] } else { su };
    let sv = if mv < 2 && d.rv > 1 { line_sags[1] } else { sv };
    // `max` drops a NaN; two NaNs compare false.
    su.max(sv) > SAG_TOL
}

/// The interpolation's estimated sag along u and along v: an eighth of the largest second
/// difference along the shading rows (columns), for the directions cut into sampling
/// intervals (0 for the others, and for a direction of a single shading interval).
fn interpolation_sags(m: &Mapped<'_>) -> [f32; 2] {
    let d = m.d;
    let (mu, mv) = d.shading();
    let (mu, mv) = (mu as usize, mv as usize);
    let second = |p: [f32; 2], q: [f32; 2], r: [f32; 2]| {
        dist([p[0] + r[0], p[1] + r[1]], [2.0 * q[0], 2.0 * q[1]])
    };
    let (mut su, mut sv) = (0.0f32, 0.0f32);
    for l in 0..=mv {
        for k in 0..=mu {
            if d.ru > 1 && k > 0 && k < mu {
                su = su.max(second(m.at(k - 1, l), m.at(k, l), m.at(k + 1, l)));
            }
            if d.rv > 1 && l > 0 && l < mv {
                sv = sv.max(second(m.at(k, l - 1), m.at(k, l), m.at(k, l + 1)));
            }
        }
    }
    [su / 8.0, sv / 8.0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const SP: Spacings = Spacings {
        shading: 1.0,
        sampling: 0.5,
    };

    /// The shading lattice of `d` over the unit square, mapped through `f`.
    fn map(d: Dims, f: impl Fn(f64, f64) -> [f64; 2]) -> (Vec<f32>, Vec<f32>) {
        let (mu, mv) = d.shading();
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for l in 0..=mv {
            for k in 0..=mu {
                let p = f(f64::from(k) / f64::from(mu), f64::from(l) / f64::from(mv));
                x.push(p[0] as f32);
                y.push(p[1] as f32);
            }
        }
        (x, y)
    }

    fn dims(mu: u32, mv: u32, ru: u32, rv: u32) -> Dims {
        Dims {
            nu: mu * ru,
            nv: mv * rv,
            ru,
            rv,
        }
    }

    /// Every mapped cell's edges at most 2 √ShadingRate and its area at most 1.5
    /// ShadingRate, the regions of the points at most ShadingRate ([`meets`]).
    fn assert_bounds(d: Dims, f: impl Fn(f64, f64) -> [f64; 2]) {
        let (x, y) = map(d, f);
        let m = Mapped { x: &x, y: &y, d };
        let (mu, mv) = d.shading();
        for l in 0..=mv as usize {
            for k in 0..=mu as usize {
                if k < mu as usize {
                    assert!(dist(m.at(k, l), m.at(k + 1, l)) <= EDGE_FACTOR * SP.shading);
                }
                if l < mv as usize {
                    assert!(dist(m.at(k, l), m.at(k, l + 1)) <= EDGE_FACTOR * SP.shading);
                    if k < mu as usize {
                        let a = measure::quad_area(
                            m.at(k, l),
                            m.at(k + 1, l),
                            m.at(k + 1, l + 1),
                            m.at(k, l + 1),
                        );
                        assert!(a <= 1.5, "cell ({k}, {l}): {a}");
                    }
                }
            }
        }
        assert!(meets(&m, SP));
    }

    /// A sphere of radius 1.76 px seen from its pole (u the longitude, v pole to pole).
    fn pole(u: f64, v: f64) -> [f64; 2] {
        let rho = 1.76 * (PI * v).sin();
        [rho * (2.0 * PI * u).cos(), rho * (2.0 * PI * u).sin()]
    }

    /// The 10,000-sphere scene's sphere: the nine points sized it 8 × 4 shading cells of
    /// about 0.6 px² each. By area it needs 6 × 4 (cells about 0.8 px², equator chords
    /// 2 · 1.76 · sin 30° = 1.76 px ≤ 2); 5 × 4 would make 2.1 px chords, 6 × 3 breaks the
    /// equator line (and cells of 1.1 px²). The sampling follows the equator's true
    /// length: 10.8 px of chords over 6, and its bend (45° per chord) to keep chords a
    /// quarter of the radius: 4 sampling intervals per shading interval.
    #[test]
    fn a_tiny_sphere_is_shaded_by_area() {
        let d = dims(8, 4, 2, 2);
        let (x, y) = map(d, pole);
        let (e, fallback) = resize(&Mapped { x: &x, y: &y, d }, SP);
        assert_eq!(e.shading(), (6, 4));
        assert_eq!((e.ru, e.rv), (4, 2));
        assert_eq!(fallback.shading(), (8, 4));
        assert_bounds(e, pole);
        assert!(needs_exact(&Mapped { x: &x, y: &y, d }));
    }

    /// A flat, foreshortened patch 7.9 × 4 px given 8 × 8 cells of 0.49 px²: by hand, the
    /// fewest points with an even count of rows (the middle line kept), each point's
    /// region ≤ 1 px² and edges ≤ 2 px are 4 × 8 (cells 1.975 × 0.5 px = 0.99 px²: 45
    /// points for 81; 6 × 6 would take 49, 5 × 6 cells of 1.05 px²). A flat map has no sag
    /// and no bend: interpolation stands, the sampling is by length only.
    #[test]
    fn a_foreshortened_patch_keeps_its_area_per_point() {
        let f = |u: f64, v: f64| [7.9 * u, 4.0 * v];
        let d = dims(8, 8, 2, 1);
        let (x, y) = map(d, f);
        let m = Mapped { x: &x, y: &y, d };
        let (e, _) = resize(&m, SP);
        assert_eq!(e.shading(), (4, 8));
        // 7.9 px / 4 / 0.5 → 4 (as the 16 it had); 4 px / 8 / 0.5 → 1.
        assert_eq!((e.nu, e.nv), (16, 8));
        assert_bounds(e, f);
        assert!(!needs_exact(&m));
    }

    /// Unit cells cannot grow: the lattice is kept as it is.
    #[test]
    fn unit_cells_are_kept() {
        let f = |u: f64, v: f64| [8.0 * u, 8.0 * v];
        let d = dims(8, 8, 2, 2);
        let (x, y) = map(d, f);
        assert_eq!(resize(&Mapped { x: &x, y: &y, d }, SP), (d, d));
    }

    /// A non-finite point leaves the sizes alone and counts as sagging.
    #[test]
    fn non_finite_lattice_is_left_alone() {
        let d = dims(4, 4, 2, 2);
        let (mut x, y) = map(d, |u, v| [40.0 * u, 40.0 * v]);
        x[7] = f32::NAN;
        let m = Mapped { x: &x, y: &y, d };
        assert_eq!(resize(&m, SP), (d, d));
        assert!(needs_exact(&m));
        assert!(!meets(&m, SP));
    }

    /// Micro-quad mode keeps the sampling lattice of the tiny sphere (its chords sag) and
    /// not that of the flat patch; a direction of one shading interval is judged by the
    /// piece's own lines (where [`needs_exact`] maps it whatever), and a non-finite point
    /// is no reason to refine.
    #[test]
    fn sampling_lattice_kept_only_where_chords_sag() {
        let d = dims(6, 4, 4, 2);
        let (x, y) = map(d, pole);
        assert!(keeps_sampling_lattice(
            &Mapped { x: &x, y: &y, d },
            [0.0, 0.0]
        ));
        let f = |u: f64, v: f64| [7.9 * u, 4.0 * v];
        let d = dims(4, 8, 4, 1);
        let (x, y) = map(d, f);
        assert!(!keeps_sampling_lattice(
            &Mapped { x: &x, y: &y, d },
            [0.0, 0.0]
        ));
        // One shading interval along u, cut in two: the lines through the nine points say.
        let d = dims(1, 8, 2, 1);
        let (x, y) = map(d, f);
        let m = Mapped { x: &x, y: &y, d };
        assert!(needs_exact(&m));
        assert!(!keeps_sampling_lattice(&m, [SAG_TOL, 0.0]));
        assert!(keeps_sampling_lattice(&m, [2.0 * SAG_TOL, 0.0]));
        // The along-v line sag does not count where v is not cut (rv = 1).
        assert!(!keeps_sampling_lattice(&m, [0.0, 1.0]));
        let mut x = x;
        x[3] = f32::NAN;
        let m = Mapped { x: &x, y: &y, d };
        assert!(needs_exact(&m) && !keeps_sampling_lattice(&m, [0.0, 0.0]));
    }
}
