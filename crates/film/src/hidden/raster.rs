//! The coverage test: which samples a triangle of a micro-quad covers, and the plane that
//! interpolates a corner value across it.
//!
//! Each edge function is evaluated in one canonical form per edge, from its lexicographically
//! smaller endpoint, and negated for the triangle that runs the other way along it. Negation
//! is exact, so two triangles sharing an edge compute exactly opposite values at every
//! sample: a sample on the edge (value 0) is given to exactly one of them by the top-left
//! rule below, and no sample off it can fall in both or neither. An edge with a grow margin
//! `g > 0` instead accepts values down to `−g·|edge|` (the signed distance times the edge's
//! length), and its triangle is clipped to its corners' box grown by its largest margin, so
//! that a sliver's grown corner does not reach far past the quad.
//!
//! The tie rule: after orienting the triangle so that inside is positive, a sample exactly
//! on an exact edge belongs to the triangle when the edge's direction `(dx, dy)` has
//! `dy > 0`, or `dy = 0` and `dx > 0`. This equals moving the sample by an infinitesimal
//! step in one fixed direction, which is why shared vertices too go to exactly one triangle
//! of a closed fan.

use super::samples::SampleGrid;

/// One edge of an oriented triangle: inside where `value(x, y) >= threshold`.
#[derive(Debug, Clone, Copy)]
struct Edge {
    origin: [f32; 2],
    delta: [f32; 2],
    sign: f32,
    threshold: f32,
}

impl Edge {
    /// The edge from `p` to `q` of a triangle whose inside lies to its positive side.
    fn new(p: [f32; 2], q: [f32; 2], grow: f32) -> Self {
        let (origin, end, sign) = if (p[0], p[1]) <= (q[0], q[1]) {
            (p, q, 1.0)
        } else {
            (q, p, -1.0)
        };
        let delta = [end[0] - origin[0], end[1] - origin[1]];
        let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
        let threshold = if grow > 0.0 {
            -grow * delta[0].hypot(delta[1])
        } else if dy > 0.0 || (dy == 0.0 && dx > 0.0) {
            0.0
        } else {
            // The smallest positive float: `value >= it` is `value > 0`.
            f32::from_bits(1)
        };
        Self {
            origin,
            delta,
            sign,
            threshold,
        }
    }

    #[inline(always)]
    fn inside(&self, x: f32, y: f32) -> bool {
        let v = self.delta[0] * (y - self.origin[1]) - self.delta[1] * (x - self.origin[0]);
        self.sign * v >= self.threshold
    }
}

/// A linear function of raster position: `value + gx (x − x0) + gy (y − y0)`.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Plane {
    value: f32,
    gx: f32,
    gy: f32,
}

impl Plane {
    #[inline(always)]
    pub fn at(&self, x: f32, y: f32, origin: [f32; 2]) -> f32 {
        self.value + self.gx * (x - origin[0]) + self.gy * (y - origin[1])
    }
}

/// A triangle ready for the coverage test and for interpolation.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Triangle {
    corners: [[f32; 2]; 3],
    edges: [Edge; 3],
    /// The box samples must lie in: `[xmin, ymin, xmax, ymax]`.
    bounds: [f32; 4],
    /// `1 / (twice the signed area)` in the corners' given order.
    inverse_area: f32,
}

impl Triangle {
    /// The triangle `p0 p1 p2` whose edges `p0p1`, `p1p2`, `p2p0` grow by `grow`; `None` if
    /// its area is zero or not finite.
    pub fn new(corners: [[f32; 2]; 3], grow: [f32; 3]) -> Option<Self> {
        let [p0, p1, p2] = corners;
        let (d1, d2) = (
            [p1[0] - p0[0], p1[1] - p0[1]],
            [p2[0] - p0[0], p2[1] - p0[1]],
        );
        let area2 = d1[0] * d2[1] - d1[1] * d2[0];
        if area2 == 0.0 || !area2.is_finite() {
            return None;
        }
        let edges = if area2 > 0.0 {
            [
                Edge::new(p0, p1, grow[0]),
                Edge::new(p1, p2, grow[1]),
                Edge::new(p2, p0, grow[2]),
            ]
        } else {
            [
                Edge::new(p0, p2, grow[2]),
                Edge::new(p2, p1, grow[1]),
                Edge::new(p1, p0, grow[0]),
            ]
        };
        let margin = grow.iter().fold(0.0f32, |m, &g| m.max(g));
        let bounds = [
            p0[0].min(p1[0]).min(p2[0]) - margin,
            p0[1].min(p1[1]).min(p2[1]) - margin,
            p0[0].max(p1[0]).max(p2[0]) + margin,
            p0[1].max(p1[1]).max(p2[1]) + margin,
        ];
        Some(Self {
            corners,
            edges,
            bounds,
            inverse_area: 1.0 / area2,
        })
    }

    /// The first corner, the origin of every [`Plane`] of this triangle.
    #[inline]
    pub fn origin(&self) -> [f32; 2] {
        self.corners[0]
    }

    /// The plane through the corner values `v` (linear, so it extrapolates into the grow
    /// margin).
    #[inline]
    pub fn plane(&self, v: [f32; 3]) -> Plane {
        let [p0, p1, p2] = self.corners;
        let (d1, d2) = (
            [p1[0] - p0[0], p1[1] - p0[1]],
            [p2[0] - p0[0], p2[1] - p0[1]],
        );
        let (dv1, dv2) = (v[1] - v[0], v[2] - v[0]);
        Plane {
            value: v[0],
            gx: (dv1 * d2[1] - dv2 * d1[1]) * self.inverse_area,
            gy: (dv2 * d1[0] - dv1 * d2[0]) * self.inverse_area,
        }
    }

    /// Calls `hit(sample, x, y)` for every sample of `grid` the triangle covers, visiting only
    /// the strata its box reaches.
    #[inline]
    pub fn for_each_covered(&self, grid: &SampleGrid, mut hit: impl FnMut(usize, f32, f32)) {
        let [xmin, ymin, xmax, ymax] = self.bounds;
        let (Some((c0, c1)), Some((r0, r1))) =
            (grid.column_range(xmin, xmax), grid.row_range(ymin, ymax))
        else {
            return;
        };
        let [e0, e1, e2] = self.edges;
        for row in r0..=r1 {
            let start = row * grid.columns;
            let (xs, ys) = (
                &grid.xs[start + c0..=start + c1],
                &grid.ys[start + c0..=start + c1],
            );
            for (offset, (&x, &y)) in xs.iter().zip(ys).enumerate() {
                let in_box = x >= xmin && x <= xmax && y >= ymin && y <= ymax;
                if in_box && e0.inside(x, y) && e1.inside(x, y) && e2.inside(x, y) {
                    hit(start + c0 + offset, x, y);
                }
            }
        }
    }
}
