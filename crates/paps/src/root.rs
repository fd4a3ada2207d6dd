//! The root piece: the primitive's associated u-v rectangle, whose four corners a b c d
//! "are determined and stored in the object-image array" before the loop starts (thesis
//! Step 4, footnote 6).
//!
//! One deliberate addition: the root is culled (Step 3) *before* its corners are shaded, so
//! that a primitive off the frame is "quickly dismissed" (thesis §2.1) without running its
//! shader at all.

use crate::interface::{PixelSpaceSurface, PointShader, UvRect};
use crate::options::Options;
use crate::soa::{Cells, Geo, Point};
use crate::stats::Stats;

/// The root's u-v corners in the order a b c d.
pub(crate) const ROOT_UV: [(f64, f64); 4] = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)];

/// The start of a run: fresh statistics, and the root culled, mapped and shaded; no
/// corners, the statistics finished (the thesis's table `1, 0`), when nothing of the
/// primitive can be seen.
pub(crate) fn start(
    surface: &impl PixelSpaceSurface,
    shader: &impl PointShader,
    opts: &Options,
) -> (Stats, Option<[Point; 4]>) {
    let mut stats = Stats {
        shading_rate: opts.shading_rate,
        ..Stats::default()
    };
    let corners = root(surface, shader, opts, &mut stats);
    if corners.is_none() {
        stats.pieces_per_loop = vec![1, 0];
    }
    (stats, corners)
}

/// Culls, maps and shades the root. `None` when nothing of the primitive can be seen; the
/// stats say so.
pub(crate) fn root(
    surface: &impl PixelSpaceSurface,
    shader: &impl PointShader,
    opts: &Options,
    stats: &mut Stats,
) -> Option<[Point; 4]> {
    let whole = UvRect {
        u0: 0.0,
        u1: 1.0,
        v0: 0.0,
        v1: 1.0,
    };
    if !opts.may_be_visible(&surface.bound(whole)) {
        stats.culled += 1;
        return None;
    }
    let mut g = Geo::default();
    for (u, v) in ROOT_UV {
        g.push_uv(u, v);
    }
    g.map(surface);
    // Corners that map to nothing (trimmed away, through the eye plane) do not end the
    // primitive: the pieces holding them are split on until the part that maps is found
    // (`optimised`), or dropped (`fourway`, as the thesis does).
    // The corners belong to the whole square: spacing 1 (see `ShadeIn::du`).
    g.fill_spacing(1.0, 1.0);
    let ch = g.shade(shader);
    stats.shaded += 4;
    let pts: [Point; 4] = std::array::from_fn(|k| {
        let mut p = g.point(k);
        p.ch = std::array::from_fn(|c| ch[c][k]);
        p
    });
    Some(pts)
}

/// The root as the walk's first piece (made only when the walk is needed: a primitive of
/// one leaf never builds it).
pub(crate) fn root_cells(pts: &[Point; 4]) -> Cells {
    let mut cells = Cells::default();
    cells.push(0, 0, 0, 0, [&pts[0], &pts[1], &pts[2], &pts[3]]);
    cells
}
