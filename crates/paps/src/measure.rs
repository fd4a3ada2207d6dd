//! The geometry of one subrectangle in 2D pixel space: the eight sums of Step 4, the
//! interpolation table of Step 5 and the projected area used for coverage.
//!
//! Labelling (thesis fig. 2.6, deduced from the eight sums and the interpolation table):
//!
//! ```text
//!   v0   a ─── h ─── b        a = (u0, v0)   b = (u1, v0)
//!        │     │     │        c = (u0, v1)   d = (u1, v1)
//!   vm   e ─── f ─── g        e = mid(a, c)  g = mid(b, d)
//!        │     │     │        h = mid(a, b)  i = mid(c, d)
//!   v1   c ─── i ─── d        f = centre
//!       u0    um    u1
//! ```
//!
//! Nine points are indexed in that order everywhere in this crate: a b c d e f g h i.

/// Index of each labelled point in a nine-point array.
pub const A: usize = 0;
/// Corner (u1, v0).
pub const B: usize = 1;
/// Corner (u0, v1).
pub const C: usize = 2;
/// Corner (u1, v1).
pub const D: usize = 3;
/// Midpoint of the left edge (u0).
pub const E: usize = 4;
/// Centre.
pub const F: usize = 5;
/// Midpoint of the right edge (u1).
pub const G: usize = 6;
/// Midpoint of the top edge (v0).
pub const H: usize = 7;
/// Midpoint of the bottom edge (v1).
pub const I: usize = 8;

/// The nine points' (u, v) on the unit square, in the order [`A`] … [`I`] (for tests that
/// build a piece by hand).
#[cfg(test)]
pub(crate) const NINE_UV: [(f32, f32); 9] = [
    (0.0, 0.0),
    (1.0, 0.0),
    (0.0, 1.0),
    (1.0, 1.0),
    (0.0, 0.5),
    (0.5, 0.5),
    (1.0, 0.5),
    (0.5, 0.0),
    (0.5, 1.0),
];

fn dist(p: [f32; 2], q: [f32; 2]) -> f32 {
    let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
    (dx * dx + dy * dy).sqrt()
}

/// The eight sums (2.1)–(2.8) of Step 4, in the thesis's order:
/// |ah|+|hb|, |ae|+|ec|, |af|+|fd|, |dg|+|gb|, |bf|+|fc|, |di|+|ic|, |ef|+|fg|, |hf|+|fi|.
pub fn eight_sums(p: &[[f32; 2]; 9]) -> [f32; 8] {
    let s = |x: usize, m: usize, y: usize| dist(p[x], p[m]) + dist(p[m], p[y]);
    [
        s(A, H, B),
        s(A, E, C),
        s(A, F, D),
        s(D, G, B),
        s(B, F, C),
        s(D, I, C),
        s(E, F, G),
        s(H, F, I),
    ]
}

/// True when every sum is strictly below `spacing` (the thesis's "less than").
/// A NaN sum is never below, so a non-finite piece never passes.
pub fn all_below(sums: &[f32; 8], spacing: f32) -> bool {
    sums.iter().all(|&s| s < spacing)
}

/// The longest screen extent along u (the three u-lines: sums 2.1, 2.6, 2.7) and its
/// shortest, then the same along v (the three v-lines: sums 2.2, 2.4, 2.8).
pub fn line_extents(sums: &[f32; 8]) -> ([f32; 2], [f32; 2]) {
    let u = [sums[0], sums[5], sums[6]];
    let v = [sums[1], sums[3], sums[7]];
    let mm = |w: [f32; 3]| [w[0].max(w[1]).max(w[2]), w[0].min(w[1]).min(w[2])];
    (mm(u), mm(v))
}

/// Twice the signed area of a polygon by the shoelace formula, in f64.
fn shoelace2(poly: &[[f32; 2]]) -> f64 {
    let n = poly.len();
    let mut s = 0.0f64;
    for k in 0..n {
        let p = poly[k];
        let q = poly[(k + 1) % n];
        s += f64::from(p[0]) * f64::from(q[1]) - f64::from(q[0]) * f64::from(p[1]);
    }
    s
}

/// Area of the quadrilateral p0 p1 p2 p3 (in boundary order), never negative.
pub fn quad_area(p0: [f32; 2], p1: [f32; 2], p2: [f32; 2], p3: [f32; 2]) -> f64 {
    0.5 * shoelace2(&[p0, p1, p2, p3]).abs()
}

/// Projected area of a subrectangle: the four sub-quads through its nine points
/// (a h f e, h b g f, e f i c, f g d i), each by the shoelace formula, summed unsigned.
pub fn leaf_area(p: &[[f32; 2]; 9]) -> f64 {
    quad_area(p[A], p[H], p[F], p[E])
        + quad_area(p[H], p[B], p[G], p[F])
        + quad_area(p[E], p[F], p[I], p[C])
        + quad_area(p[F], p[G], p[D], p[I])
}

/// The boundary of a subrectangle through its nine points, a h b g d i c e: its signed
/// shoelace area is the sum of the signed areas of the four sub-quads of [`leaf_area`]
/// (their inner edges cancel), so it folds over itself where the piece does.
pub fn leaf_octagon(p: &[[f32; 2]; 9]) -> [[f32; 2]; 8] {
    [p[A], p[H], p[B], p[G], p[D], p[I], p[C], p[E]]
}

/// A quad in boundary order as an eight-vertex coverage polygon: its last vertex repeated.
pub fn quad_polygon(p0: [f32; 2], p1: [f32; 2], p2: [f32; 2], p3: [f32; 2]) -> [[f32; 2]; 8] {
    [p0, p1, p2, p3, p3, p3, p3, p3]
}

/// Number of shaded channels carried per point: colour r g b, opacity r g b.
pub const CHANNELS: usize = 6;

/// The interpolation table of Step 5 (thesis p. 41): e from a, c; g from b, d; h from a, b;
/// i from c, d; f bilinearly from a, b, c, d (at the centre, the mean of the four).
/// `corners` holds a b c d; the result holds e f g h i.
pub fn interpolate(corners: &[[f32; CHANNELS]; 4]) -> [[f32; CHANNELS]; 5] {
    let [a, b, c, d] = *corners;
    let mut out = [[0.0; CHANNELS]; 5];
    for k in 0..CHANNELS {
        out[0][k] = 0.5 * (a[k] + c[k]);
        out[1][k] = 0.25 * (a[k] + b[k] + c[k] + d[k]);
        out[2][k] = 0.5 * (b[k] + d[k]);
        out[3][k] = 0.5 * (a[k] + b[k]);
        out[4][k] = 0.5 * (c[k] + d[k]);
    }
    out
}

/// Bilinear interpolation of the four corners at fractions (s, t) in [0, 1]², s along u.
pub fn bilinear(corners: &[[f32; CHANNELS]; 4], s: f32, t: f32) -> [f32; CHANNELS] {
    let [a, b, c, d] = *corners;
    let mut out = [0.0; CHANNELS];
    for k in 0..CHANNELS {
        let top = a[k] + (b[k] - a[k]) * s;
        let bottom = c[k] + (d[k] - c[k]) * s;
        out[k] = top + (bottom - top) * t;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The nine points of the axis-aligned rectangle [0, w] × [0, h].
    fn rect(w: f32, h: f32) -> [[f32; 2]; 9] {
        let (mw, mh) = (w / 2.0, h / 2.0);
        [
            [0.0, 0.0],
            [w, 0.0],
            [0.0, h],
            [w, h],
            [0.0, mh],
            [mw, mh],
            [w, mh],
            [mw, 0.0],
            [mw, h],
        ]
    }

    #[test]
    fn eight_sums_of_a_rectangle() {
        let s = eight_sums(&rect(3.0, 4.0));
        // Edges along u are 3 long, along v 4 long, both diagonals 5 long.
        assert_eq!(s, [3.0, 4.0, 5.0, 4.0, 5.0, 3.0, 3.0, 4.0]);
        assert!(all_below(&s, 5.01));
        assert!(!all_below(&s, 5.0));
        assert_eq!(line_extents(&s), ([3.0, 3.0], [4.0, 4.0]));
    }

    #[test]
    fn bent_centre_is_seen_by_the_sums() {
        // Fig. 2.8: corners close together, centre far away.
        let mut p = rect(1.0, 1.0);
        p[F] = [0.5, 40.5];
        let s = eight_sums(&p);
        assert!(s[2] > 80.0 && s[4] > 80.0 && s[6] > 80.0 && s[7] > 40.0);
        assert!(!all_below(&s, 2.0));
    }

    #[test]
    fn nan_never_passes() {
        let mut p = rect(0.1, 0.1);
        p[G] = [f32::NAN, 0.0];
        assert!(!all_below(&eight_sums(&p), 1.0));
    }

    #[test]
    fn leaf_area_of_rectangle_and_of_a_triangle() {
        assert_eq!(leaf_area(&rect(3.0, 4.0)), 12.0);
        // A cell collapsed to a triangle (a = b at the apex), as at the disk's centre.
        let apex = [0.0, 0.0];
        let p = [
            apex,
            apex,
            [0.0, 2.0],
            [2.0, 2.0],
            [0.0, 1.0],
            [0.5, 1.0],
            [1.0, 1.0],
            apex,
            [1.0, 2.0],
        ];
        assert_eq!(leaf_area(&p), 2.0);
    }

    #[test]
    fn octagon_area_is_the_signed_sum_of_the_sub_quads() {
        // An irregular nine-point piece (not a parallelogram, centre off the middle).
        let p = [
            [0.0, 0.0],
            [3.0, 0.4],
            [0.3, 2.0],
            [3.5, 2.6],
            [0.1, 1.1],
            [1.9, 1.0],
            [3.1, 1.5],
            [1.4, -0.2],
            [1.8, 2.5],
        ];
        let signed = |q: &[[f32; 2]]| 0.5 * shoelace2(q);
        let quads = signed(&[p[A], p[H], p[F], p[E]])
            + signed(&[p[H], p[B], p[G], p[F]])
            + signed(&[p[E], p[F], p[I], p[C]])
            + signed(&[p[F], p[G], p[D], p[I]]);
        let oct = signed(&leaf_octagon(&p));
        assert!((oct - quads).abs() < 1e-9, "{oct} vs {quads}");
        assert!(
            (oct.abs() - leaf_area(&p)).abs() < 1e-9,
            "unfolded: same as the unsigned sum"
        );
        // A rectangle's octagon; a quad's polygon keeps its area.
        assert_eq!(signed(&leaf_octagon(&rect(3.0, 4.0))).abs(), 12.0);
        let q = quad_polygon([0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]);
        assert_eq!(signed(&q), 2.0);
    }

    #[test]
    fn interpolation_table() {
        let corners = [
            [1.0, 0.0, 0.0, 1.0, 1.0, 1.0],
            [0.0, 1.0, 0.0, 1.0, 1.0, 1.0],
            [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
            [1.0, 1.0, 1.0, 0.0, 0.0, 0.0],
        ];
        let [e, f, g, h, i] = interpolate(&corners);
        assert_eq!(e, [0.5, 0.0, 0.5, 0.5, 0.5, 0.5]); // a, c
        assert_eq!(g, [0.5, 1.0, 0.5, 0.5, 0.5, 0.5]); // b, d
        assert_eq!(h, [0.5, 0.5, 0.0, 1.0, 1.0, 1.0]); // a, b
        assert_eq!(i, [0.5, 0.5, 1.0, 0.0, 0.0, 0.0]); // c, d
        assert_eq!(f, [0.5, 0.5, 0.5, 0.5, 0.5, 0.5]); // a, b, c, d
        assert_eq!(bilinear(&corners, 0.5, 0.5), f);
        assert_eq!(bilinear(&corners, 0.0, 0.5), e);
        assert_eq!(bilinear(&corners, 1.0, 1.0), corners[3]);
    }
}
