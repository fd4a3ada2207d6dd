//! Cutting a small polygon along the pixel grid: the exact signed area (and first moment) of
//! the polygon inside each pixel cell it touches.
//!
//! Why: a coverage sample is the projected boundary of a leaf piece of surface (see
//! [`crate::object`]). Summing, per pixel, the exact area of every piece of surface inside
//! it makes a fully covered pixel's coverage exactly 1, whatever the shape, orientation or
//! foreshortening of the pieces; any approximation of the shape (a square of the same area,
//! a point at the centre) scatters it.
//!
//! How: the polygon is split by the horizontal grid lines into row strips, and each strip by
//! the vertical grid lines into cells, each split one Sutherland–Hodgman pass that keeps
//! *both* halves. Clipping a closed polygon against a half-plane keeps its winding number
//! inside the half-plane and makes it 0 outside, also for concave and self-intersecting
//! polygons (the added edges run along the cut line), so the shoelace area of each piece is
//! the integral of the winding number over the cell: the *signed* area. A folded polygon
//! (a leaf across a silhouette) thus nets its overlapping front and back turns; the caller
//! decides the sign (see `ObjectImage::send_coverage`).
//!
//! Precision: the work is done in f64, in coordinates relative to the first cell of the range
//! (exact for f32 input), and each piece's area and moment are taken about its cell's centre,
//! so a polygon far from the raster origin loses nothing to cancellation.

use crate::floor::floor_f64;
use crate::rect::PixelRect;

/// One polygon's share of one pixel cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Piece {
    /// Cell column (the cell is `[i, i+1) × [j, j+1)` in raster space).
    pub i: i32,
    /// Cell row.
    pub j: i32,
    /// Signed area inside the cell (positive for counter-clockwise in x-right, y-down
    /// raster axes taken as a plain x-y plane, i.e. the shoelace sign).
    pub area: f64,
    /// Signed first moment about the cell's centre: `∫ (x − (i + ½)) dA`.
    pub mx: f64,
    /// `∫ (y − (j + ½)) dA`.
    pub my: f64,
}

/// Twice the signed shoelace area of the closed polygon `(xs[k], ys[k])`, in f64, taken
/// about its first vertex (so large coordinates do not cancel). 0 for fewer than 3 vertices.
pub(crate) fn signed_area(xs: &[f32], ys: &[f32]) -> f64 {
    let n = xs.len().min(ys.len());
    if n < 3 {
        return 0.0;
    }
    let (ox, oy) = (f64::from(xs[0]), f64::from(ys[0]));
    let mut s = 0.0;
    for k in 1..n - 1 {
        let (ax, ay) = (f64::from(xs[k]) - ox, f64::from(ys[k]) - oy);
        let (bx, by) = (f64::from(xs[k + 1]) - ox, f64::from(ys[k + 1]) - oy);
        s += ax * by - bx * ay;
    }
    0.5 * s
}

/// Reusable buffers for [`GridClipper::clip`] (no allocation once warm).
#[derive(Debug, Clone, Default)]
pub(crate) struct GridClipper {
    rest: Vec<[f64; 2]>,
    rest_next: Vec<[f64; 2]>,
    strip: Vec<[f64; 2]>,
    row: Vec<[f64; 2]>,
    row_next: Vec<[f64; 2]>,
    cell: Vec<[f64; 2]>,
}

impl GridClipper {
    /// Cuts the closed polygon `(xs[k], ys[k])` (finite raster coordinates, equal lengths)
    /// along a grid of `scale` cells per pixel (cell `(i, j)` is `[i/s, (i+1)/s) ×
    /// [j/s, (j+1)/s)`) and calls `f` with each piece of non-zero area that lies in a cell
    /// of `cells` (in cell units); parts outside `cells` are dropped. Pieces come row by
    /// row, left to right, with area and moments in cell units (divide by `s²`, `s³`).
    pub(crate) fn clip(
        &mut self,
        xs: &[f32],
        ys: &[f32],
        scale: i32,
        cells: PixelRect,
        mut f: impl FnMut(Piece),
    ) {
        let n = xs.len().min(ys.len());
        if n < 3 || cells.is_empty() {
            return;
        }
        let s = f64::from(scale);
        self.rest.clear();
        self.rest.extend(
            xs.iter()
                .zip(ys)
                .take(n)
                .map(|(&x, &y)| [f64::from(x) * s, f64::from(y) * s]),
        );
        // Cells of the polygon's bounding box, within `cells`.
        let (mut xmin, mut xmax) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut ymin, mut ymax) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in &self.rest {
            xmin = xmin.min(v[0]);
            xmax = xmax.max(v[0]);
            ymin = ymin.min(v[1]);
            ymax = ymax.max(v[1]);
        }
        let floor_i = |v: f64| -> i64 { floor_f64(v).clamp(-4.0e9, 4.0e9) as i64 };
        let i0 = floor_i(xmin).max(i64::from(cells.x0));
        let i1 = floor_i(xmax).min(i64::from(cells.x1) - 1);
        let j0 = floor_i(ymin).max(i64::from(cells.y0));
        let j1 = floor_i(ymax).min(i64::from(cells.y1) - 1);
        if i0 > i1 || j0 > j1 {
            return;
        }
        // Local coordinates: cell (i0 + c, j0 + r) is [c, c+1] × [r, r+1] (exact: the
        // origin is an integer and the scale a small integer).
        let (ox, oy) = (i0 as f64, j0 as f64);
        for v in &mut self.rest {
            v[0] -= ox;
            v[1] -= oy;
        }
        let (xmin, xmax, ymin, ymax) = (xmin - ox, xmax - ox, ymin - oy, ymax - oy);
        let (cols, rows) = (i1 - i0 + 1, j1 - j0 + 1);
        let cut_top = ymin < 0.0;
        let cut = Cut {
            left: xmin < 0.0,
            right: xmax > cols as f64,
        };
        if cut_top && !keep_high(&mut self.rest, &mut self.rest_next, 1, 0.0) {
            return;
        }
        for r in 0..rows {
            let last_row = r + 1 == rows;
            // The strip of row r, and what lies below it.
            let (strip_has, below) = if last_row && ymax <= rows as f64 {
                std::mem::swap(&mut self.strip, &mut self.rest);
                self.rest_next.clear();
                (true, false)
            } else {
                split(
                    &self.rest,
                    1,
                    (r + 1) as f64,
                    &mut self.strip,
                    &mut self.rest_next,
                )
            };
            std::mem::swap(&mut self.rest, &mut self.rest_next);
            if strip_has {
                self.row_cells(r, cols, cut, j0 + r, i0, &mut f);
            }
            if !below {
                break;
            }
        }
    }

    /// Splits `self.strip` (row `r`) into its cells, calling `f` with each non-empty piece.
    fn row_cells(
        &mut self,
        r: i64,
        cols: i64,
        cut: Cut,
        j: i64,
        i0: i64,
        f: &mut impl FnMut(Piece),
    ) {
        std::mem::swap(&mut self.row, &mut self.strip);
        if cut.left && !keep_high(&mut self.row, &mut self.row_next, 0, 0.0) {
            return;
        }
        for c in 0..cols {
            let (cell_has, right) = if c + 1 == cols && !cut.right {
                std::mem::swap(&mut self.cell, &mut self.row);
                self.row_next.clear();
                (true, false)
            } else {
                split(
                    &self.row,
                    0,
                    (c + 1) as f64,
                    &mut self.cell,
                    &mut self.row_next,
                )
            };
            std::mem::swap(&mut self.row, &mut self.row_next);
            if cell_has && let Some(p) = piece(&self.cell, c as f64 + 0.5, r as f64 + 0.5) {
                f(Piece {
                    i: (i0 + c) as i32,
                    j: j as i32,
                    ..p
                });
            }
            if !right {
                break;
            }
        }
    }
}

/// Whether a row strip reaches past the cell range on the left or right.
#[derive(Debug, Clone, Copy)]
struct Cut {
    left: bool,
    right: bool,
}

/// Splits the closed polygon `src` by the line `coord[axis] = c` into the part on the low
/// side (`lo`) and on the high side (`hi`), both closed polygons; returns whether each side
/// has a vertex strictly off the line (otherwise that side has no area).
fn split(
    src: &[[f64; 2]],
    axis: usize,
    c: f64,
    lo: &mut Vec<[f64; 2]>,
    hi: &mut Vec<[f64; 2]>,
) -> (bool, bool) {
    lo.clear();
    hi.clear();
    let (mut any_lo, mut any_hi) = (false, false);
    for (k, &p) in src.iter().enumerate() {
        let q = next(src, k);
        let (dp, dq) = (p[axis] - c, q[axis] - c);
        if dp <= 0.0 {
            lo.push(p);
        }
        if dp >= 0.0 {
            hi.push(p);
        }
        any_lo |= dp < 0.0;
        any_hi |= dp > 0.0;
        if (dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0) {
            let x = crossing(p, q, dp, dq, axis, c);
            lo.push(x);
            hi.push(x);
        }
    }
    (any_lo, any_hi)
}

/// The vertex after `k` in the closed polygon `poly` (`k` in range). Not `(k + 1) % n`:
/// a division per vertex was a visible share of the clipping time.
#[inline(always)]
fn next(poly: &[[f64; 2]], k: usize) -> [f64; 2] {
    match poly.get(k + 1) {
        Some(&q) => q,
        None => poly[0],
    }
}

/// Replaces `poly` by its part on the high side of `coord[axis] = c`; whether that part
/// has any area. `tmp` is scratch.
fn keep_high(poly: &mut Vec<[f64; 2]>, tmp: &mut Vec<[f64; 2]>, axis: usize, c: f64) -> bool {
    tmp.clear();
    let mut any = false;
    for (k, &p) in poly.iter().enumerate() {
        let q = next(poly, k);
        let (dp, dq) = (p[axis] - c, q[axis] - c);
        if dp >= 0.0 {
            tmp.push(p);
        }
        any |= dp > 0.0;
        if (dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0) {
            tmp.push(crossing(p, q, dp, dq, axis, c));
        }
    }
    std::mem::swap(poly, tmp);
    any
}

/// Where the edge `p → q` (at signed distances `dp`, `dq` of opposite signs from the line
/// `coord[axis] = c`) crosses the line; exactly on it.
fn crossing(p: [f64; 2], q: [f64; 2], dp: f64, dq: f64, axis: usize, c: f64) -> [f64; 2] {
    let t = dp / (dp - dq);
    let mut x = [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
    x[axis] = c;
    x
}

/// Signed area and first moments of a closed polygon about `(cx, cy)`; `None` if the area
/// and moments are all 0.
fn piece(poly: &[[f64; 2]], cx: f64, cy: f64) -> Option<Piece> {
    let n = poly.len();
    if n < 3 {
        return None;
    }
    let (mut a, mut mx, mut my) = (0.0, 0.0, 0.0);
    for (k, &p) in poly.iter().enumerate() {
        let q = next(poly, k);
        let (px, py, qx, qy) = (p[0] - cx, p[1] - cy, q[0] - cx, q[1] - cy);
        let cross = px * qy - qx * py;
        a += cross;
        mx += (px + qx) * cross;
        my += (py + qy) * cross;
    }
    if a == 0.0 && mx == 0.0 && my == 0.0 {
        return None;
    }
    Some(Piece {
        i: 0,
        j: 0,
        area: 0.5 * a,
        mx: mx / 6.0,
        my: my / 6.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pieces(xs: &[f32], ys: &[f32], cells: PixelRect) -> Vec<Piece> {
        let mut out = vec![];
        GridClipper::default().clip(xs, ys, 1, cells, |p| out.push(p));
        out
    }

    fn big() -> PixelRect {
        PixelRect::new(-100, -100, 100, 100)
    }

    #[test]
    fn an_axis_aligned_square_splits_into_its_overlaps() {
        // [0.5, 2.0] × [0.25, 1.25]: cells (0,0) 0.5·0.75, (1,0) 1·0.75, (0,1) 0.5·0.25,
        // (1,1) 1·0.25.
        let xs = [0.5, 2.0, 2.0, 0.5];
        let ys = [0.25, 0.25, 1.25, 1.25];
        let p = pieces(&xs, &ys, big());
        let got: Vec<(i32, i32, f64)> = p.iter().map(|p| (p.i, p.j, p.area)).collect();
        assert_eq!(
            got,
            vec![(0, 0, 0.375), (1, 0, 0.75), (0, 1, 0.125), (1, 1, 0.25)]
        );
        // Moments: cell (0,0) holds [0.5,1]×[0.25,1]: centroid (0.75, 0.625), about the
        // centre (0.5, 0.5): area · (0.25, 0.125).
        assert!((p[0].mx - 0.375 * 0.25).abs() < 1e-12);
        assert!((p[0].my - 0.375 * 0.125).abs() < 1e-12);
        let total: f64 = p.iter().map(|p| p.area).sum();
        assert!((total - signed_area(&xs, &ys)).abs() < 1e-12);
    }

    #[test]
    fn clockwise_polygons_have_negative_pieces() {
        let xs = [0.5, 0.5, 2.0, 2.0];
        let ys = [0.25, 1.25, 1.25, 0.25];
        assert_eq!(signed_area(&xs, &ys), -1.5);
        assert!(pieces(&xs, &ys, big()).iter().all(|p| p.area < 0.0));
    }

    #[test]
    fn a_rotated_foreshortened_quad_sums_to_its_area_and_tiles_cells_exactly() {
        // A 3 × 0.4 rectangle rotated by 0.7 rad: pieces sum to 1.2 and none exceeds a cell.
        let (c, s) = (0.7f32.cos(), 0.7f32.sin());
        let corners = [(0.0f32, 0.0f32), (3.0, 0.0), (3.0, 0.4), (0.0, 0.4)];
        let xs: Vec<f32> = corners.iter().map(|&(x, y)| 5.3 + c * x - s * y).collect();
        let ys: Vec<f32> = corners.iter().map(|&(x, y)| 2.1 + s * x + c * y).collect();
        let p = pieces(&xs, &ys, big());
        assert!(p.len() >= 4);
        let total: f64 = p.iter().map(|p| p.area).sum();
        assert!((total - signed_area(&xs, &ys)).abs() < 1e-9);
        assert!((total - 1.2).abs() < 1e-5);
        assert!(p.iter().all(|p| p.area > 0.0 && p.area <= 1.0 + 1e-12));
    }

    #[test]
    fn the_cell_range_clips_and_far_coordinates_keep_precision() {
        // [0, 4]² restricted to cells [1, 3) × [0, 1): two full cells.
        let xs = [0.0, 4.0, 4.0, 0.0];
        let ys = [0.0, 0.0, 4.0, 4.0];
        let p = pieces(&xs, &ys, PixelRect::new(1, 0, 3, 1));
        assert_eq!(p.len(), 2);
        assert!(
            p.iter()
                .all(|p| p.area == 1.0 && p.mx == 0.0 && p.my == 0.0)
        );
        // A unit square at (100000.25, 50000.5): four quarter-ish pieces, exact.
        let (x0, y0) = (100_000.25f32, 50_000.5f32);
        let xs = [x0, x0 + 1.0, x0 + 1.0, x0];
        let ys = [y0, y0, y0 + 1.0, y0 + 1.0];
        let p = pieces(&xs, &ys, PixelRect::new(0, 0, 200_000, 100_000));
        let areas: Vec<f64> = p.iter().map(|p| p.area).collect();
        assert_eq!(areas, vec![0.375, 0.125, 0.375, 0.125]);
    }

    #[test]
    fn a_bow_tie_nets_its_two_turns() {
        // The bow tie (0,0) (2,0) (0,2) (2,2) crosses itself at (1,1): the top lobe
        // (0,0)-(2,0)-(1,1) has shoelace area +1, the bottom lobe (1,1)-(0,2)-(2,2) −1, so
        // the total is 0 while row 0 holds +1 and row 1 holds −1.
        let xs = [0.0, 2.0, 0.0, 2.0];
        let ys = [0.0, 0.0, 2.0, 2.0];
        assert_eq!(signed_area(&xs, &ys), 0.0);
        let p = pieces(&xs, &ys, big());
        let row = |j: i32| -> f64 { p.iter().filter(|p| p.j == j).map(|p| p.area).sum() };
        assert!((row(0) - 1.0).abs() < 1e-12, "{p:?}");
        assert!((row(1) + 1.0).abs() < 1e-12, "{p:?}");
    }

    #[test]
    fn half_pixel_cells_scale_areas_and_indices() {
        // [0.25, 1.0] × [0, 0.5] on half-pixel cells: cell (0, 0) holds [0.25, 0.5] × [0, 0.5],
        // cell (1, 0) [0.5, 1] × [0, 0.5]: areas 1/8 and 1/4 of a pixel, 1/2 and 1 in cell units.
        let mut out = vec![];
        GridClipper::default().clip(
            &[0.25, 1.0, 1.0, 0.25],
            &[0.0, 0.0, 0.5, 0.5],
            2,
            big(),
            |p| out.push(p),
        );
        let got: Vec<(i32, i32, f64)> = out.iter().map(|p| (p.i, p.j, p.area)).collect();
        assert_eq!(got, vec![(0, 0, 0.5), (1, 0, 1.0)]);
    }

    #[test]
    fn degenerate_polygons_give_nothing() {
        assert!(pieces(&[0.5, 0.7], &[0.5, 0.5], big()).is_empty());
        // Collinear: zero area everywhere.
        let p = pieces(&[0.5, 1.5, 2.5], &[0.5, 1.5, 2.5], big());
        assert!(p.iter().all(|p| p.area.abs() < 1e-12));
        // Repeated vertices (a quad sent as an octagon) change nothing.
        let xs = [0.2, 0.2, 1.7, 1.7, 1.7, 1.7, 0.2, 0.2];
        let ys = [0.1, 0.1, 0.1, 0.1, 0.9, 0.9, 0.9, 0.9];
        let total: f64 = pieces(&xs, &ys, big()).iter().map(|p| p.area).sum();
        assert!((total - 1.2).abs() < 1e-6);
    }
}
