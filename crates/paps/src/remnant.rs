//! Micro-quad mode's remnants: what is left of a piece too small to split on whose points
//! do not all map (a trim curve or the eye plane crosses it), sent as the exact mapped part
//! of its cell.
//!
//! ## Why
//! Moving a remnant's unmapped corners to the mean of its mapped ones keeps only part of
//! what maps: along every trim edge it loses a band a fraction of a piece wide, which over
//! a whole trim curve is a percent of a small disk's area. Instead, each edge of the piece
//! with one mapped and one unmapped corner is searched for where the mapped region ends,
//! and the cell's mapped part is sent as the polygon of its mapped corners and those
//! crossing points.
//!
//! ## The search
//! Bisection in u-v between the edge's mapped and unmapped ends, keeping the last point
//! that maps. Its first step is the edge's midpoint, mapped already by Step 2; then
//! [`ROUNDS`] more, each one batch through [`PixelSpaceSurface::map`] (pure) for every
//! remnant of a chunk at once. The crossing is that last mapped point, so it maps, lies on
//! the kept side, and the true end lies within `2^-(ROUNDS + 1)` of the edge beyond it.
//!
//! ## The polygon
//! Walking the boundary a → b → d → c, the mapped corners and the crossings make one
//! polygon of up to 6 vertices: a run of mapped corners between the crossing where the
//! boundary enters the mapped part and the one where it leaves. Two runs (two opposite
//! corners map, the other two not) are one hexagon where the centre maps (a band across
//! the cell) and two triangles where it does not (two separate corners). A lone mapped
//! corner whose centre maps too has the centre as a fourth vertex when it lies beyond the
//! chord between the two crossings: the mapped part then bulges past that chord (this
//! needs a trim curve bent on the scale of the piece; a straight one cannot leave a
//! single corner and the centre mapped), and the quadrilateral keeps more of it than the
//! triangle, still inside what maps. A remnant with no mapped corner sends nothing: what
//! maps of it does not reach its corners, so it is a sliver below the shading rate.
//!
//! The polygon is sent as a fan of quads from its first vertex (corners a b c d with
//! boundary a → b → d → c; a triangle as `[p, q, r, r]`). Colours at a crossing are
//! linear along its edge between the two corners' colours, or the mapped corner's where
//! the other's is unknown (not finite: shading a point that maps to nothing may give
//! nothing); the centre takes the mean of the corners' known colours.
//!
//! ## Grow
//! A polygon edge along the piece's edge grows as a leaf's edge does
//! ([`micro::chord_grow`]; its sag is measured where the edge's midpoint maps and lies on
//! it). An edge across the cell, along the trim, grows by the slack plus the distance its
//! crossings may lie inside the true end: the last interval's share of the edge's screen
//! length, estimated from the crossing's distance to its mapped corner over its fraction
//! along the edge (0 where the crossing is the corner itself: nothing is measured). The
//! trim curve's own sag between two crossings is not known and not added. A fan's inner
//! diagonals are shared exactly by its quads and grow by 0.

use crate::interface::{PixelSpaceSurface, SentQuads, UvRect};
use crate::measure::{A, B, C, CHANNELS, D, E, F, G, H, I};
use crate::micro;
use crate::soa::{Geo, Point};
use crate::stats::Stats;

/// Map rounds of each edge's bisection after its midpoint: a crossing lies within
/// 2^-9 of its edge of the true end.
pub(crate) const ROUNDS: usize = 8;

/// The piece's edges in boundary order a → b → d → c: (from, to, midpoint).
const EDGES: [(usize, usize, usize); 4] = [(A, B, H), (B, D, G), (D, C, I), (C, A, E)];

fn maps(p: &Point) -> bool {
    p.x.is_finite() && p.y.is_finite() && p.z.is_finite()
}

fn known(ch: &[f32; CHANNELS]) -> bool {
    ch.iter().all(|c| c.is_finite())
}

fn corner_uv(r: &UvRect, n: usize) -> (f64, f64) {
    match n {
        A => (r.u0, r.v0),
        B => (r.u1, r.v0),
        C => (r.u0, r.v1),
        _ => (r.u1, r.v1),
    }
}

/// Where the mapped part of one piece edge ends.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Crossing {
    /// The last mapped point found: position, depth, facing (its channels unset).
    at: Point,
    /// Its fraction along the edge from the edge's mapped corner.
    t: f64,
    /// The width of the last interval: the true end lies within `t .. t + w`.
    w: f64,
}

/// One bisection in progress.
#[derive(Debug, Clone, Copy)]
struct Search {
    slot: usize,
    from: (f64, f64),
    to: (f64, f64),
    lo: f64,
    hi: f64,
    at: Point,
}

/// The crossings of every remnant of a chunk, searched together.
#[derive(Debug, Default)]
pub(crate) struct Crossings {
    found: Vec<Option<Crossing>>,
    searches: Vec<Search>,
}

impl Crossings {
    /// Queues the search of each edge of the piece `r` (nine points `pts`) with one mapped
    /// and one unmapped corner; returns the piece's index for [`Crossings::of`].
    pub(crate) fn add(&mut self, r: &UvRect, pts: &[Point; 9]) -> usize {
        let first = self.found.len();
        for (p, q, m) in EDGES {
            let slot = self.found.len();
            self.found.push(None);
            if maps(&pts[p]) == maps(&pts[q]) {
                continue;
            }
            let (inside, outside) = if maps(&pts[p]) { (p, q) } else { (q, p) };
            let (lo, hi, at) = if maps(&pts[m]) {
                (0.5, 1.0, pts[m])
            } else {
                (0.0, 0.5, pts[inside])
            };
            self.searches.push(Search {
                slot,
                from: corner_uv(r, inside),
                to: corner_uv(r, outside),
                lo,
                hi,
                at,
            });
        }
        first
    }

    /// Runs every queued search: [`ROUNDS`] batches through the surface.
    pub(crate) fn run(&mut self, surface: &impl PixelSpaceSurface) {
        if self.searches.is_empty() {
            return;
        }
        for _ in 0..ROUNDS {
            let mut geo = Geo::with_capacity(self.searches.len());
            for s in &self.searches {
                let t = 0.5 * (s.lo + s.hi);
                geo.push_uv(
                    s.from.0 + (s.to.0 - s.from.0) * t,
                    s.from.1 + (s.to.1 - s.from.1) * t,
                );
            }
            geo.map(surface);
            for (k, s) in self.searches.iter_mut().enumerate() {
                let t = 0.5 * (s.lo + s.hi);
                if geo.finite(k) {
                    (s.lo, s.at) = (t, geo.point(k));
                } else {
                    s.hi = t;
                }
            }
        }
        for s in self.searches.drain(..) {
            self.found[s.slot] = Some(Crossing {
                at: s.at,
                t: s.lo,
                w: s.hi - s.lo,
            });
        }
    }

    /// The crossings of edges ab, bd, dc, ca of the piece [`Crossings::add`] numbered
    /// `piece` (after [`Crossings::run`]).
    pub(crate) fn of(&self, piece: usize) -> [Option<Crossing>; 4] {
        std::array::from_fn(|n| self.found[piece + n])
    }
}

/// A vertex of a remnant's polygon.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Vertex {
    /// Corner `ring[n]` of the boundary a b d c.
    Corner(usize),
    /// The crossing of edge `n` (ab, bd, dc, ca).
    Crossing(usize),
    Centre,
}

/// The boundary a → b → d → c: edge `n` runs from `RING[n]` to `RING[n + 1]`.
const RING: [usize; 4] = [A, B, D, C];

/// The polygons of a remnant's mapped part, in boundary order (see the module docs).
fn polygons(pts: &[Point; 9], cr: &[Option<Crossing>; 4]) -> Vec<Vec<Vertex>> {
    let mapped = RING.map(|c| maps(&pts[c]));
    if mapped.iter().all(|&m| !m) {
        return Vec::new();
    }
    let mut ring = Vec::with_capacity(8);
    for n in 0..4 {
        if mapped[n] {
            ring.push(Vertex::Corner(n));
        }
        if cr[n].is_some() {
            ring.push(Vertex::Crossing(n));
        }
    }
    // Start where the boundary enters a run of mapped corners: the crossing of an edge
    // whose first corner does not map.
    let Some(start) = ring
        .iter()
        .position(|v| matches!(*v, Vertex::Crossing(n) if !mapped[n]))
    else {
        return vec![ring];
    };
    ring.rotate_left(start);
    let runs = ring
        .iter()
        .filter(|v| matches!(**v, Vertex::Crossing(n) if !mapped[n]))
        .count();
    if runs == 2 && !maps(&pts[F]) {
        let second = 1 + ring[1..]
            .iter()
            .position(|v| matches!(*v, Vertex::Crossing(n) if !mapped[n]))
            .unwrap_or(0);
        let rest = ring.split_off(second);
        return vec![ring, rest];
    }
    if let [
        Vertex::Crossing(enter),
        Vertex::Corner(c),
        Vertex::Crossing(leave),
    ] = ring[..]
        && maps(&pts[F])
    {
        let xy = |n: usize| cr[n].map_or([f32::NAN; 2], |x| x.at.xy());
        let (p, q) = (xy(leave), xy(enter));
        if side(p, q, pts[F].xy()) * side(p, q, pts[RING[c]].xy()) < 0.0 {
            ring.push(Vertex::Centre);
        }
    }
    vec![ring]
}

/// Which side of the line p → q the point m lies on (the sign of the cross product).
fn side(p: [f32; 2], q: [f32; 2], m: [f32; 2]) -> f32 {
    (q[0] - p[0]) * (m[1] - p[1]) - (q[1] - p[1]) * (m[0] - p[0])
}

/// The channels at fraction `t` from corner `from` (mapped) toward `to` along an edge.
fn along(from: &Point, to: &Point, t: f64) -> [f32; CHANNELS] {
    if !known(&to.ch) {
        return from.ch;
    }
    let t = t as f32;
    std::array::from_fn(|k| from.ch[k] + (to.ch[k] - from.ch[k]) * t)
}

/// One resolved vertex: its point with channels, and how far inside the true end of the
/// mapped part it may lie (crossings only).
fn resolve(v: Vertex, pts: &[Point; 9], cr: &[Option<Crossing>; 4]) -> (Point, f32) {
    match v {
        Vertex::Corner(n) => (pts[RING[n]], 0.0),
        Vertex::Crossing(n) => {
            let (p, q, _) = EDGES[n];
            let (inside, outside) = if maps(&pts[p]) { (p, q) } else { (q, p) };
            let Some(x) = cr[n] else {
                return (pts[inside], 0.0);
            };
            let mut at = x.at;
            at.ch = along(&pts[inside], &pts[outside], x.t);
            let d = (at.x - pts[inside].x).hypot(at.y - pts[inside].y);
            let shortfall = if x.t > 0.0 {
                (f64::from(d) / x.t * x.w) as f32
            } else {
                0.0
            };
            (at, shortfall)
        }
        Vertex::Centre => {
            let corners: Vec<&Point> = RING
                .iter()
                .map(|&c| &pts[c])
                .filter(|p| known(&p.ch))
                .collect();
            let n = corners.len().max(1) as f32;
            let mut f = pts[F];
            f.ch = std::array::from_fn(|k| corners.iter().map(|p| p.ch[k]).sum::<f32>() / n);
            (f, 0.0)
        }
    }
}

/// The grow of the polygon edge from `v` to `w` (see the module docs).
fn edge_grow(
    (v, w): (Vertex, Vertex),
    (pv, pw): (&(Point, f32), &(Point, f32)),
    pts: &[Point; 9],
) -> f32 {
    let on_edge = match (v, w) {
        (Vertex::Corner(n), Vertex::Corner(m)) if m == (n + 1) % 4 => Some(n),
        (Vertex::Corner(n), Vertex::Crossing(m)) if m == n => Some(n),
        (Vertex::Crossing(n), Vertex::Corner(m)) if m == (n + 1) % 4 => Some(n),
        _ => None,
    };
    match on_edge {
        Some(n) => micro::chord_grow(pv.0.xy(), pw.0.xy(), pts[EDGES[n].2].xy()),
        None => micro::slack(pv.0.xy(), pw.0.xy()) + pv.1.max(pw.1),
    }
}

/// Sends the mapped part of a remnant (nine points `pts`, crossings `cr` of its edges ab,
/// bd, dc, ca) as a fan of quads per polygon. Facing: the centre's where it maps, else the
/// mapped corners' majority.
pub(crate) fn emit(
    out: &mut SentQuads,
    st: &mut Stats,
    one_sided: bool,
    pts: &[Point; 9],
    cr: &[Option<Crossing>; 4],
) {
    let corners: Vec<&Point> = pts[..4].iter().filter(|p| maps(p)).collect();
    let front = if maps(&pts[F]) {
        pts[F].front
    } else {
        2 * corners.iter().filter(|p| p.front).count() >= corners.len()
    };
    for poly in polygons(pts, cr) {
        let m = poly.len();
        if m < 3 {
            continue;
        }
        let at: Vec<(Point, f32)> = poly.iter().map(|&v| resolve(v, pts, cr)).collect();
        let grow: Vec<f32> = (0..m)
            .map(|j| {
                let k = (j + 1) % m;
                edge_grow((poly[j], poly[k]), (&at[j], &at[k]), pts)
            })
            .collect();
        // Fan from vertex 0: quads (0, k, k+1, k+2), the last a triangle where one vertex
        // is left; an edge to vertex 0 other than the polygon's own is an inner diagonal.
        let mut k = 1;
        while k + 1 < m {
            let last = (k + 2).min(m - 1);
            let ids = [0, k, k + 1, last];
            let boundary = |j: usize| grow[j];
            let g = [
                if k == 1 { boundary(0) } else { 0.0 },
                boundary(k),
                if last > k + 1 { boundary(k + 1) } else { 0.0 },
                if last == m - 1 { boundary(m - 1) } else { 0.0 },
            ];
            let p = ids.map(|i| &at[i].0);
            let quad = micro::of_points([p[0], p[1], p[3], p[2]], front, g);
            micro::send(out, st, one_sided, &quad);
            k += 2;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interface::{Bound3, PixelOut};

    /// The unit u-v square scaled to `SIZE` pixels, kept where `keep(u, v)`.
    struct Kept(fn(f64, f64) -> bool);

    const SIZE: f64 = 8.0;

    impl PixelSpaceSurface for Kept {
        fn map(&self, u: &[f64], v: &[f64], out: PixelOut<'_>) {
            for k in 0..u.len() {
                let ok = (self.0)(u[k], v[k]);
                out.x[k] = if ok { (u[k] * SIZE) as f32 } else { f32::NAN };
                out.y[k] = (v[k] * SIZE) as f32;
                out.z[k] = 0.5;
                out.front[k] = true;
            }
        }
        fn bound(&self, _: UvRect) -> Bound3 {
            Bound3 {
                min: [0.0; 3],
                max: [SIZE as f32, SIZE as f32, 0.5],
            }
        }
    }

    const UNIT: UvRect = UvRect {
        u0: 0.0,
        u1: 1.0,
        v0: 0.0,
        v1: 1.0,
    };

    /// The nine points of the unit square, colour channels u, v.
    fn nine(s: &Kept) -> [Point; 9] {
        let uv = crate::measure::NINE_UV;
        let mut g = Geo::with_capacity(9);
        for (u, v) in uv {
            g.push_uv(f64::from(u), f64::from(v));
        }
        g.map(s);
        std::array::from_fn(|k| {
            let mut p = g.point(k);
            p.ch = [uv[k].0, uv[k].1, 0.5, 1.0, 1.0, 1.0];
            p
        })
    }

    fn quads_of(s: &Kept) -> (SentQuads, Stats) {
        let pts = nine(s);
        let mut c = Crossings::default();
        let at = c.add(&UNIT, &pts);
        c.run(s);
        let (mut out, mut st) = (SentQuads::default(), Stats::default());
        emit(&mut out, &mut st, false, &pts, &c.of(at));
        (out, st)
    }

    /// The line u + v = 1.3 leaves the corner d unmapped: a pentagon of area
    /// 1 − 0.7² / 2, its two crossings on the line to 2^-9 of an edge, their colours
    /// the u-v there, the edge along the trim grown by no more than its crossings' doubt.
    #[test]
    fn a_straight_trim_gives_the_exact_pentagon() {
        let s = Kept(|u, v| u + v <= 1.3);
        let (out, st) = quads_of(&s);
        assert_eq!(out.len(), 2);
        let want = (1.0 - 0.49 / 2.0) * SIZE * SIZE;
        let tol = 2.0 * 0.7 * SIZE * SIZE / 512.0;
        assert!((st.projected_area() - want).abs() <= tol, "{st:?}");
        let mut crossings = 0;
        for k in 0..out.len() {
            let q = out.get(k);
            for n in 0..4 {
                let (u, v) = (f64::from(q.x[n]) / SIZE, f64::from(q.y[n]) / SIZE);
                assert!(u + v <= 1.3 + 1e-6);
                assert!((f64::from(q.colour[0][n]) - u).abs() < 1e-5, "{q:?}");
                assert!((f64::from(q.colour[1][n]) - v).abs() < 1e-5, "{q:?}");
                if u + v > 1.3 - 1.0 / 512.0 {
                    crossings += 1;
                }
            }
            assert!(q.grow.iter().all(|&g| (0.0..0.05).contains(&g)), "{q:?}");
        }
        assert!(crossings >= 2);
    }

    /// Two opposite corners mapped: two triangles where the centre does not map, one
    /// hexagon (two quads sharing a diagonal of grow 0) where it does.
    #[test]
    fn opposite_corners_are_two_triangles_or_one_band() {
        let corners = Kept(|u, v| (u + v - 1.0).abs() >= 0.8);
        let (out, st) = quads_of(&corners);
        assert_eq!(out.len(), 2);
        for k in 0..2 {
            let q = out.get(k);
            assert_eq!((q.x[2], q.y[2]), (q.x[3], q.y[3]), "a triangle");
        }
        // Two corner triangles of legs 0.2 (to the crossings' precision, from inside).
        let want = 2.0 * 0.02 * SIZE * SIZE;
        assert!(st.projected_area() <= want && st.projected_area() > 0.98 * want);
        let band = Kept(|u, v| (u - v).abs() <= 0.5);
        let (out, st) = quads_of(&band);
        assert_eq!(out.len(), 2);
        let want = (1.0 - 0.25) * SIZE * SIZE;
        assert!((st.projected_area() - want).abs() < 0.01 * SIZE * SIZE / 4.0);
        let zero: usize = (0..2)
            .map(|k| out.get(k).grow.iter().filter(|&&g| g == 0.0).count())
            .sum();
        assert_eq!(zero, 2, "the shared diagonal, from both sides");
    }

    /// A lone mapped corner whose centre maps too (a disk about a reaching past the
    /// centre) keeps the centre as a vertex: more than the triangle, no more than the
    /// quarter disk.
    #[test]
    fn a_lone_corner_with_its_centre_keeps_the_centre() {
        let s = Kept(|u, v| u.hypot(v) <= 0.9);
        let (out, st) = quads_of(&s);
        assert_eq!(out.len(), 1);
        let triangle = 0.5 * 0.81 * SIZE * SIZE;
        let quarter = std::f64::consts::FRAC_PI_4 * 0.81 * SIZE * SIZE;
        assert!(st.projected_area() > triangle * 1.1 && st.projected_area() < quarter);
        let q = out.get(0);
        assert_ne!((q.x[2], q.y[2]), (q.x[3], q.y[3]), "a quadrilateral");
    }

    #[test]
    fn nothing_without_a_mapped_corner() {
        let s = Kept(|u, v| (u - 0.5).hypot(v - 0.5) < 0.3);
        let (out, st) = quads_of(&s);
        assert!(out.is_empty() && st.quads == 0);
    }
}
