//! The face-set primitives (polygons, patches, patch meshes, NURBS with trim curves) through
//! the whole renderer, against closed forms: covered area, interpolated primitive
//! variables, shading normals, instancing, a ground plane through the eye plane, errors
//! with their place, and thread-count determinism.
//!
//! Most scenes are orthographic with `ScreenWindow -2 2 -2 2` over 64 × 64 pixels and a
//! box filter, so camera (x, y) maps to pixel (16 (x + 2), 16 (2 − y)) and the summed α of
//! a constant, opaque primitive is its area × 256. Colours are compared un-premultiplied
//! (colour / α) with the closed form at the pixel centre, within what the shading points'
//! lattice allows (see [`assert_field`]).
//!
//! The `#[ignore]`d tests state what should hold and does not yet: each names the renderer
//! defect it found and what was measured (`cargo test -p render --release --test
//! primitives -- --ignored` runs them).

mod common;

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::io::Cursor;

use common::{alpha_at, alpha_sum, render_image};
use film::FloatImage;
use render::{Notice, RenderConfig, Renderer};

const SIZE: u32 = 64;
const PX_PER_UNIT: f64 = 16.0;

/// The orthographic frame; `{dir}` is the test's temporary directory.
const ORTHO: &str = r#"Display "{dir}/out.exr" "exr" "rgba"
Format 64 64 1
ScreenWindow -2 2 -2 2
Projection "orthographic"
PixelFilter "box" 1 1
"#;

/// RISpec's default `PixelSamples 2 2`: shading points at most half a pixel apart.
const SAMPLES: u32 = 2;

/// `body` (world content, at z = 5 by a `Translate` of its own) in the orthographic frame,
/// with `PixelSamples samples samples`.
fn ortho_sampled(samples: u32, body: &str) -> String {
    format!("{ORTHO}PixelSamples {samples} {samples}\nWorldBegin\n{body}WorldEnd\n")
}

fn ortho(body: &str) -> String {
    ortho_sampled(SAMPLES, body)
}

/// `body` under `Surface "constant"`, in front of the orthographic camera, its colours
/// interpolated smoothly across each micro-polygon (`ShadingInterpolation "smooth"`, so
/// that a pixel's colour follows the primitive's variables rather than the micro-polygons'
/// flat colours; see [`assert_field`]).
fn constant_sampled(samples: u32, body: &str) -> FloatImage {
    render_image(&ortho_sampled(
        samples,
        &format!(
            "  Surface \"constant\"\n  ShadingInterpolation \"smooth\"\n  Translate 0 0 5\n{body}"
        ),
    ))
}

fn constant(body: &str) -> FloatImage {
    constant_sampled(SAMPLES, body)
}

/// Floats as RIB array content.
fn floats(values: &[f64]) -> String {
    let mut s = String::new();
    for (k, v) in values.iter().enumerate() {
        if k > 0 {
            s.push(' ');
        }
        write!(s, "{v}").unwrap();
    }
    s
}

/// Points in the plane z = 0, as a RIB `P` array's content.
fn plane_points(points: &[[f64; 2]]) -> String {
    let flat: Vec<f64> = points.iter().flat_map(|p| [p[0], p[1], 0.0]).collect();
    floats(&flat)
}

/// The camera (x, y) of pixel (i, j)'s centre.
fn camera_xy(i: u32, j: u32) -> (f64, f64) {
    (
        (f64::from(i) + 0.5) / PX_PER_UNIT - 2.0,
        2.0 - (f64::from(j) + 0.5) / PX_PER_UNIT,
    )
}

/// The pixel whose centre is nearest camera (x, y).
fn pixel_of(x: f64, y: f64) -> (u32, u32) {
    (
        ((x + 2.0) * PX_PER_UNIT - 0.5).round() as u32,
        ((2.0 - y) * PX_PER_UNIT - 0.5).round() as u32,
    )
}

/// Pixel (i, j)'s colour divided by its α, and its α.
fn colour_at(img: &FloatImage, i: u32, j: u32) -> ([f64; 3], f64) {
    let [r, g, b, a] = img.rgba((j * img.width() + i) as usize).map(f64::from);
    ([r / a, g / a, b / a], a)
}

fn assert_colour(img: &FloatImage, (i, j): (u32, u32), want: [f64; 3], tol: f64, what: &str) {
    let (c, a) = colour_at(img, i, j);
    assert!((a - 1.0).abs() < 1e-3, "{what}: pixel ({i}, {j}) α {a}");
    for k in 0..3 {
        assert!(
            (c[k] - want[k]).abs() < tol,
            "{what}: pixel ({i}, {j}) colour {c:?}, expected {want:?}"
        );
    }
}

/// Pixel (i, j) against a smooth colour field `want(x, y)` (camera units) at its centre.
///
/// Why a tolerance that follows the gradient: under the hidden hider and the box filter of
/// width 1, a pixel's colour is the mean of its `PixelSamples 2 2` samples, each the
/// colour interpolated (smooth shading) at its jittered position inside its quarter of the
/// pixel, so their mean lies within a quarter pixel of the pixel centre on each axis
/// (about 0.07 typically). The bound is that quarter pixel, times 1.5, times the colour's
/// gradient, plus float noise.
fn assert_field(
    img: &FloatImage,
    (i, j): (u32, u32),
    want: impl Fn(f64, f64) -> [f64; 3],
    what: &str,
) {
    let (x, y) = camera_xy(i, j);
    let shift = 1.5 * 0.5 / (f64::from(SAMPLES) * PX_PER_UNIT);
    let d = 1e-4;
    let centre = want(x, y);
    let (dx0, dx1) = (want(x - d, y), want(x + d, y));
    let (dy0, dy1) = (want(x, y - d), want(x, y + d));
    let (c, a) = colour_at(img, i, j);
    assert!((a - 1.0).abs() < 1e-3, "{what}: pixel ({i}, {j}) α {a}");
    for k in 0..3 {
        let gradient = ((dx1[k] - dx0[k]).abs() + (dy1[k] - dy0[k]).abs()) / (2.0 * d);
        let tol = shift * gradient + 1e-4;
        assert!(
            (c[k] - centre[k]).abs() < tol,
            "{what}: pixel ({i}, {j}) colour {c:?}, expected {centre:?} ± {tol} in channel {k}"
        );
    }
}

/// Summed α against `area` (camera units²) within 1%.
fn assert_area(img: &FloatImage, area: f64, what: &str) {
    let want = area * PX_PER_UNIT * PX_PER_UNIT;
    let sum = alpha_sum(img);
    assert!(
        (sum - want).abs() < 0.01 * want,
        "{what}: Σα {sum}, area {want} pixels"
    );
}

/// Every pixel whose square, grown by half a pixel, lies inside the camera rectangle
/// `[x0, x1] × [y0, y1]` has α 1 within 1e-3: no seam between the faces that tile it.
/// Returns how many pixels were checked.
fn assert_solid(img: &FloatImage, [x0, x1, y0, y1]: [f64; 4], what: &str) -> usize {
    let margin = 0.5 / PX_PER_UNIT;
    let half = 0.5 / PX_PER_UNIT;
    let mut checked = 0;
    for j in 0..SIZE {
        for i in 0..SIZE {
            let (x, y) = camera_xy(i, j);
            let inside = x - half - margin >= x0
                && x + half + margin <= x1
                && y - half - margin >= y0
                && y + half + margin <= y1;
            if inside {
                let a = alpha_at(img, i, j);
                assert!((a - 1.0).abs() < 1e-3, "{what}: pixel ({i}, {j}) α {a}");
                checked += 1;
            }
        }
    }
    checked
}

// ---------------------------------------------------------------------------------------
// Coverage
// ---------------------------------------------------------------------------------------

#[test]
fn a_concave_star_polygon_covers_its_area() {
    // A five-pointed star, outer radius R, inner r: 10 triangles (centre, outer, inner) of
    // area R r sin(π/5) / 2 each, so the star's area is 5 R r sin(π/5).
    let (outer, inner) = (1.8, 0.8);
    let star: Vec<[f64; 2]> = (0..10)
        .map(|k| {
            let angle = PI / 2.0 + f64::from(k) * PI / 5.0;
            let radius = if k % 2 == 0 { outer } else { inner };
            [radius * angle.cos(), radius * angle.sin()]
        })
        .collect();
    let img = constant(&format!("  Polygon \"P\" [{}]\n", plane_points(&star)));
    assert_area(&img, 5.0 * outer * inner * (PI / 5.0).sin(), "star");
    // Opaque at the centre; empty between two points (towards an inner vertex, beyond it).
    let (i, j) = pixel_of(0.0, 0.0);
    assert!((alpha_at(&img, i, j) - 1.0).abs() < 1e-3);
    let between = PI / 2.0 + PI / 5.0;
    let (i, j) = pixel_of(1.4 * between.cos(), 1.4 * between.sin());
    assert_eq!(alpha_at(&img, i, j), 0.0, "between two points of the star");
}

#[test]
fn a_general_polygon_with_a_triangular_hole_covers_its_area() {
    let outer = [[-1.5, -1.5], [1.5, -1.5], [1.5, 1.5], [-1.5, 1.5]];
    let hole = [[-0.5, -0.5], [0.8, -0.3], [0.0, 0.9]];
    let hole_area = 0.5 * ((0.8f64 + 0.5) * (0.9 + 0.5) - (-0.3f64 + 0.5) * (0.0 + 0.5)).abs();
    let img = constant(&format!(
        "  GeneralPolygon [4 3] \"P\" [{} {}]\n",
        plane_points(&outer),
        plane_points(&hole)
    ));
    assert_area(&img, 9.0 - hole_area, "square with a hole");
    // The hole's centroid is empty; the square's corner region is full.
    let (i, j) = pixel_of(0.1, 0.1 / 3.0);
    assert_eq!(alpha_at(&img, i, j), 0.0, "inside the hole");
    let (i, j) = pixel_of(-1.2, 1.2);
    assert!((alpha_at(&img, i, j) - 1.0).abs() < 1e-3);
}

/// The rectangle the tiling tests cover: edges off the pixel grid.
const RECT: [f64; 4] = [-1.71, 1.37, -1.13, 1.42];

#[test]
fn a_points_polygons_strip_of_triangles_has_no_seams() {
    // N columns of two triangles each, their diagonals crossing pixels at every angle.
    let [x0, x1, y0, y1] = RECT;
    let columns = 13;
    let mut points = Vec::new();
    for k in 0..=columns {
        let x = x0 + (x1 - x0) * f64::from(k) / f64::from(columns);
        points.push([x, y0]);
        points.push([x, y1]);
    }
    let (mut nvertices, mut vertices) = (String::new(), String::new());
    for k in 0..columns {
        let (b0, t0, b1, t1) = (2 * k, 2 * k + 1, 2 * k + 2, 2 * k + 3);
        // Alternate the diagonal so both directions are seen.
        let tris = if k % 2 == 0 {
            [[b0, b1, t1], [b0, t1, t0]]
        } else {
            [[b0, b1, t0], [b1, t1, t0]]
        };
        for t in tris {
            nvertices.push_str("3 ");
            write!(vertices, "{} {} {} ", t[0], t[1], t[2]).unwrap();
        }
    }
    let img = constant(&format!(
        "  PointsPolygons [{nvertices}] [{vertices}] \"P\" [{}]\n",
        plane_points(&points)
    ));
    assert_area(&img, (x1 - x0) * (y1 - y0), "strip");
    let checked = assert_solid(&img, RECT, "strip");
    assert!(checked > 1500, "{checked} pixels checked");
}

#[test]
fn a_bilinear_patch_mesh_10_by_10_has_no_seams() {
    // A 10 × 10 grid of control points over the rectangle; the interior ones moved within
    // the plane (by up to a quarter of a cell), the boundary ones only along their edge, so
    // the 81 bilinear faces are irregular but still tile the rectangle exactly.
    let [x0, x1, y0, y1] = RECT;
    let n = 10;
    let mut points = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (fi, fj) = (f64::from(i), f64::from(j));
            let interior = |k: u32| k > 0 && k < n - 1;
            let du = if interior(i) {
                0.25 * (1.3 * fi + 2.1 * fj).sin()
            } else {
                0.0
            };
            let dv = if interior(j) {
                0.25 * (0.7 * fi - 1.7 * fj).cos()
            } else {
                0.0
            };
            let last = f64::from(n - 1);
            points.push([
                x0 + (x1 - x0) * (fi + du) / last,
                y0 + (y1 - y0) * (fj + dv) / last,
            ]);
        }
    }
    let img = constant(&format!(
        "  PatchMesh \"bilinear\" 10 \"nonperiodic\" 10 \"nonperiodic\" \"P\" [{}]\n",
        plane_points(&points)
    ));
    assert_area(&img, (x1 - x0) * (y1 - y0), "patch mesh");
    let checked = assert_solid(&img, RECT, "patch mesh");
    assert!(checked > 1500, "{checked} pixels checked");
}

/// The 9-point rational quadratic circle of radius 1: (x, y, w), not multiplied by w.
fn unit_circle() -> [[f64; 3]; 9] {
    let h = 0.5f64.sqrt();
    [
        [1.0, 0.0, 1.0],
        [1.0, 1.0, h],
        [0.0, 1.0, 1.0],
        [-1.0, 1.0, h],
        [-1.0, 0.0, 1.0],
        [-1.0, -1.0, h],
        [0.0, -1.0, 1.0],
        [1.0, -1.0, h],
        [1.0, 0.0, 1.0],
    ]
}

const CIRCLE_KNOTS: &str = "0 0 0 0.25 0.25 0.5 0.5 0.75 0.75 1 1 1";

#[test]
fn a_nurbs_disk_covers_pi_r_squared() {
    // The circle (order 3 in u) swept linearly (order 2 in v) from the centre to the rim:
    // a rational NuPatch whose v = 0 edge collapses to the centre.
    let radius = 1.5;
    let mut pw = Vec::new();
    for rim in [0.0, radius] {
        for [x, y, w] in unit_circle() {
            pw.extend([rim * x * w, rim * y * w, 0.0, w]);
        }
    }
    let img = constant(&format!(
        "  Translate 0.1 -0.05 0\n  NuPatch 9 3 [{CIRCLE_KNOTS}] 0 1 2 2 [0 0 1 1] 0 1 \"Pw\" [{}]\n",
        floats(&pw)
    ));
    assert_area(&img, PI * radius * radius, "NURBS disk");
    let (i, j) = pixel_of(0.1, -0.05);
    assert!(
        (alpha_at(&img, i, j) - 1.0).abs() < 1e-3,
        "the disk's centre"
    );
}

/// A flat bilinear NuPatch over [−1.5, 1.5]², trimmed by a circle of radius 0.4 about
/// (u, v) = (½, ½), that is radius 1.2 about the origin; `sense` is the trim attribute.
fn trimmed_square(sense: &str, samples: u32) -> FloatImage {
    let (centre, radius) = (0.5, 0.4);
    let (mut u, mut v, mut w) = (Vec::new(), Vec::new(), Vec::new());
    for [x, y, wt] in unit_circle() {
        u.push((centre + radius * x) * wt);
        v.push((centre + radius * y) * wt);
        w.push(wt);
    }
    let square = [[-1.5, -1.5], [1.5, -1.5], [-1.5, 1.5], [1.5, 1.5]];
    constant_sampled(
        samples,
        &format!(
            "  Attribute \"trimcurve\" \"string sense\" [\"{sense}\"]\n  TrimCurve [1] [3] [{CIRCLE_KNOTS}] [0] [1] [9] [{}] [{}] [{}]\n  NuPatch 2 2 [0 0 1 1] 0 1 2 2 [0 0 1 1] 0 1 \"P\" [{}]\n",
            floats(&u),
            floats(&v),
            floats(&w),
            plane_points(&square)
        ),
    )
}

/// Both senses of the circular trim at `PixelSamples samples samples`: the disk πr² and
/// the square less the disk, within 1%, and their sum the whole square within 1%.
fn check_circular_trim(samples: u32) {
    let disk = PI * 1.2 * 1.2;
    let inside = trimmed_square("inside", samples);
    let outside = trimmed_square("outside", samples);
    eprintln!(
        "PixelSamples {samples}: Σα inside {:.1} (πr² {:.1}), outside {:.1} ({:.1})",
        alpha_sum(&inside),
        disk * 256.0,
        alpha_sum(&outside),
        (9.0 - disk) * 256.0
    );
    assert_area(&inside, disk, "trimmed square, sense inside");
    assert_area(&outside, 9.0 - disk, "trimmed square, sense outside");
    let both: f64 = (0..inside.len())
        .map(|p| f64::from(inside.rgba(p)[3] + outside.rgba(p)[3]))
        .sum();
    assert!(
        (both - 9.0 * 256.0).abs() < 0.01 * 9.0 * 256.0,
        "Σα {both} of both senses"
    );
    // Well inside the circle only "inside" covers; well outside only "outside".
    for ((x, y), kept, cut) in [
        ((0.3, -0.2), &inside, &outside),
        ((1.4, 1.4), &outside, &inside),
    ] {
        let (i, j) = pixel_of(x, y);
        assert!((alpha_at(kept, i, j) - 1.0).abs() < 1e-3, "({x}, {y}) kept");
        assert_eq!(alpha_at(cut, i, j), 0.0, "({x}, {y}) cut");
    }
}

#[test]
fn a_circular_trim_curve_keeps_a_disk_of_pi_r_squared() {
    check_circular_trim(8);
}

/// Measured at the default rate: inside 1150.5 of 1158.1 pixels, outside 1138.8 of
/// 1145.9 (the pieces too small to split along the curve keep roughly the part that maps;
/// dropping them whole lost 14.5 pixels, a band 0.12 pixel wide on each side).
#[test]
fn a_circular_trim_curve_keeps_a_disk_of_pi_r_squared_at_the_default_rate() {
    check_circular_trim(SAMPLES);
}

// ---------------------------------------------------------------------------------------
// Primitive variables
// ---------------------------------------------------------------------------------------

const RED: [f64; 3] = [1.0, 0.0, 0.0];
const GREEN: [f64; 3] = [0.0, 1.0, 0.0];
const BLUE: [f64; 3] = [0.0, 0.0, 1.0];
const YELLOW: [f64; 3] = [1.0, 1.0, 0.0];

fn colours(cs: &[[f64; 3]]) -> String {
    floats(&cs.iter().flatten().copied().collect::<Vec<_>>())
}

/// `a + (b − a) t`, per channel.
fn lerp(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [0, 1, 2].map(|k| a[k] + (b[k] - a[k]) * t)
}

/// The colour of a bilinear interpolation between corner colours `c00`, `c10`, `c01`,
/// `c11` at (s, t).
fn bilerp([c00, c10, c01, c11]: [[f64; 3]; 4], s: f64, t: f64) -> [f64; 3] {
    lerp(lerp(c00, c10, s), lerp(c01, c11, s), t)
}

#[test]
fn vertex_and_varying_colours_of_a_quad_are_bilinear() {
    // The square [−1.5, 1.5]² as one quad, corners red, green, blue, yellow going round:
    // one bilinear face, so the centre is the average of the four (a split along a
    // diagonal would give the average of two) and every pixel the bilinear blend.
    let quad = [[-1.5, -1.5], [1.5, -1.5], [1.5, 1.5], [-1.5, 1.5]];
    for class in ["vertex", "varying"] {
        let img = constant(&format!(
            "  PointsPolygons [4] [0 1 2 3] \"P\" [{}] \"{class} color Cs\" [{}]\n",
            plane_points(&quad),
            colours(&[RED, GREEN, BLUE, YELLOW])
        ));
        // (s, t) = ((x + 1.5) / 3, (y + 1.5) / 3); corners (0,0) red, (1,0) green,
        // (0,1) yellow, (1,1) blue.
        let field =
            |x: f64, y: f64| bilerp([RED, GREEN, YELLOW, BLUE], (x + 1.5) / 3.0, (y + 1.5) / 3.0);
        // The centre lies on a pixel corner; the four pixels around it average to about
        // (½, ½, ¼) (a split along a diagonal would give (½, 0, ½) or (½, 1, 0)).
        let mut centre = [0.0; 3];
        for (i, j) in [(31, 31), (32, 31), (31, 32), (32, 32)] {
            assert_field(&img, (i, j), field, class);
            let (c, _) = colour_at(&img, i, j);
            (0..3).for_each(|k| centre[k] += c[k] / 4.0);
        }
        for k in 0..3 {
            assert!(
                (centre[k] - [0.5, 0.5, 0.25][k]).abs() < 0.01,
                "{class}: centre {centre:?}"
            );
        }
        for j in (9..56).step_by(3) {
            for i in (9..56).step_by(3) {
                assert_field(&img, (i, j), field, class);
            }
        }
    }
}

/// Six points: the bottom row A B C at y = −1.5, the top row D E F at y = 1.5, at x = −1.5,
/// 0 and 1.5.
const SIX: [[f64; 2]; 6] = [
    [-1.5, -1.5],
    [0.0, -1.5],
    [1.5, -1.5],
    [-1.5, 1.5],
    [0.0, 1.5],
    [1.5, 1.5],
];

#[test]
fn uniform_colours_give_each_face_its_own() {
    // A quad A B E D, and triangles B C F and B F E.
    let img = constant(&format!(
        "  PointsPolygons [4 3 3] [0 1 4 3 1 2 5 1 5 4] \"P\" [{}] \"uniform color Cs\" [{}]\n",
        plane_points(&SIX),
        colours(&[RED, GREEN, BLUE])
    ));
    assert_colour(&img, pixel_of(-0.75, 0.1), RED, 1e-4, "quad");
    assert_colour(&img, pixel_of(1.2, -1.0), GREEN, 1e-4, "triangle B C F");
    assert_colour(&img, pixel_of(0.3, 1.0), BLUE, 1e-4, "triangle B F E");
    assert_area(&img, 9.0, "three faces");
}

/// Quads A B E D and B C F E, sharing the edge B E (x = 0, a pixel edge: columns 31 and
/// 32 meet there). Facevarying colours, one per face corner: the left quad is red at
/// x = −1.5 and blue at x = 0, the right one green everywhere, so the colour jumps from
/// blue to green across the shared edge (a vertex colour could not: B and E are one vertex
/// each).
fn facevarying_quads() -> FloatImage {
    constant(&format!(
        "  PointsPolygons [4 4] [0 1 4 3 1 2 5 4] \"P\" [{}] \"facevarying color Cs\" [{}]\n",
        plane_points(&SIX),
        colours(&[RED, BLUE, BLUE, RED, GREEN, GREEN, GREEN, GREEN])
    ))
}

#[test]
fn facevarying_colours_break_along_a_shared_edge() {
    let img = facevarying_quads();
    let field = |x: f64, _| lerp(RED, BLUE, (x + 1.5) / 1.5);
    for j in (9..56).step_by(4) {
        for i in (9..31).step_by(3) {
            assert_field(&img, (i, j), field, "left quad");
        }
        // Just left of the edge: blue with a touch of red, no green.
        let (c, _) = colour_at(&img, 31, j);
        assert!(c[2] > 0.95 && c[1] < 1e-4, "left of the edge {c:?}");
        // From one pixel beyond the edge on: green only.
        for i in (33..56).step_by(3) {
            assert_colour(&img, (i, j), GREEN, 1e-4, "right quad");
        }
    }
}

/// Column 32 (x ∈ [0, 1/16]) is covered by the right quad only. The thesis's object image
/// coloured it (0, ⅔, ⅓): the left quad's shading points on the shared edge x = 0 fell into
/// it, a pixel's colour being an average over points. The hidden hider gives each subpixel
/// sample to exactly one micro-quad (the edge rule), so nothing leaks.
#[test]
fn facevarying_colours_do_not_leak_past_a_shared_edge_on_a_pixel_edge() {
    let img = facevarying_quads();
    for j in 9..56 {
        assert_colour(&img, (32, j), GREEN, 1e-4, "right of the edge");
    }
}

/// The cubic Bernstein polynomials at `t`.
fn bernstein3(t: f64) -> [f64; 4] {
    let s = 1.0 - t;
    [s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t]
}

#[test]
fn a_bicubic_patch_interpolates_vertex_colour_by_its_basis() {
    // A Bézier patch (the default basis) with evenly spaced control points, so that
    // P(u, v) = (x0 + 3u, y0 + 3v): a pixel's (u, v) is known from its position, and its
    // vertex colour must be Σ Bᵢ(u) Bⱼ(v) Cᵢⱼ.
    let (x0, y0) = (-1.6, -1.4);
    let mut points = Vec::new();
    let mut cs = Vec::new();
    let control = |i: usize, j: usize| {
        [
            ((3 * i + 5 * j) % 7) as f64 / 6.0,
            ((2 * i + 3 * j + 1) % 5) as f64 / 4.0,
            if i == 1 && j == 2 { 1.0 } else { 0.0 },
        ]
    };
    for j in 0..4 {
        for i in 0..4 {
            points.push([x0 + i as f64, y0 + j as f64]);
            cs.push(control(i, j));
        }
    }
    let img = constant(&format!(
        "  Patch \"bicubic\" \"P\" [{}] \"vertex color Cs\" [{}]\n",
        plane_points(&points),
        colours(&cs)
    ));
    assert_area(&img, 9.0, "bicubic patch");
    let field = |x: f64, y: f64| {
        let (bu, bv) = (bernstein3((x - x0) / 3.0), bernstein3((y - y0) / 3.0));
        let mut want = [0.0; 3];
        for (cj, bj) in bv.iter().enumerate() {
            for (ci, bi) in bu.iter().enumerate() {
                let c = control(ci, cj);
                (0..3).for_each(|k| want[k] += bi * bj * c[k]);
            }
        }
        want
    };
    let mut checked = 0;
    for j in 0..SIZE {
        for i in 0..SIZE {
            let (x, y) = camera_xy(i, j);
            let (u, v) = ((x - x0) / 3.0, (y - y0) / 3.0);
            // Every pixel wholly inside, a few rows and columns apart.
            let inside = (0.02..0.98).contains(&u) && (0.02..0.98).contains(&v);
            if inside && (i + j) % 5 == 0 {
                assert_field(&img, (i, j), field, "bicubic");
                checked += 1;
            }
        }
    }
    assert!(checked > 300, "{checked} pixels checked");
}

/// A matte square [−1.5, 1.5]² at z = 5 lit by a distant light shining along +z (from
/// behind the camera), with no ambient light: Ci = Cs · max(0, N · L) and L = (0, 0, −1).
/// Its corners go clockwise as the camera sees them, so that its geometric normal faces
/// the camera (RenderMan's left-handed rule): `faceforward(N, I)` flips N by Ng, and a
/// user N must lie on Ng's side. `extra` adds parameters to the polygon, whose vertices
/// are the left edge bottom to top, then the right edge top to bottom.
fn matte_square(extra: &str) -> FloatImage {
    let quad = [[-1.5, -1.5], [-1.5, 1.5], [1.5, 1.5], [1.5, -1.5]];
    render_image(&ortho(&format!(
        "  LightSource \"distantlight\" 1 \"from\" [0 0 0] \"to\" [0 0 1]\n  Surface \"matte\"\n  Translate 0 0 5\n  Polygon \"P\" [{}] {extra}\n",
        plane_points(&quad)
    )))
}

/// The normal tilted by `angle` from −z towards +x (or −x for a negative angle).
fn tilted(angle: f64) -> [f64; 3] {
    [angle.sin(), 0.0, -angle.cos()]
}

#[test]
fn vertex_normals_change_matte_shading_by_the_cosine() {
    let white = [1.0; 3];
    // No N: the geometric normal faces the light.
    let flat = matte_square("");
    assert_colour(&flat, pixel_of(0.2, 0.3), white, 1e-3, "geometric normal");
    // The same N at every vertex, tilted 60° away from the light: cos 60° = ½ everywhere.
    let n = tilted(PI / 3.0);
    let tilted_img = matte_square(&format!("\"N\" [{}]", colours(&[n; 4])));
    for (x, y) in [(-1.2, -1.1), (0.2, 0.3), (1.1, 0.9)] {
        assert_colour(&tilted_img, pixel_of(x, y), [0.5; 3], 2e-3, "tilted 60°");
    }
    // Normals fanning out: tilted −θ on the left edge, +θ on the right. Interpolated
    // linearly and normalised, N(s) ∝ ((2s − 1) sin θ, 0, −cos θ), so
    // Ci = cos θ / √(((2s − 1) sin θ)² + cos² θ): 1 in the middle, cos θ at the edges.
    let theta = 1.2f64;
    let (l, r) = (tilted(-theta), tilted(theta));
    let fan = matte_square(&format!("\"N\" [{}]", colours(&[l, l, r, r])));
    let field = |x: f64, _| {
        let a = (2.0 * (x + 1.5) / 3.0 - 1.0) * theta.sin();
        [theta.cos() / (a * a + theta.cos().powi(2)).sqrt(); 3]
    };
    for x in [-1.4, -0.8, -0.3, 0.0, 0.5, 1.0, 1.4] {
        assert_field(&fan, pixel_of(x, 0.2), field, "fanned normals");
    }
}

/// A modeller's normals that point to the other side of the surface from `Ng` (the vertex
/// order makes `Ng` face the camera, the normals face away) shade as the same normals
/// turned to `Ng`'s side: lit, not black (Aqsis's `BugThreeLights`).
#[test]
fn vertex_normals_against_the_geometric_normal_are_turned_to_its_side() {
    let n = tilted(PI / 3.0);
    let towards = matte_square(&format!("\"N\" [{}]", colours(&[n; 4])));
    let against = matte_square(&format!("\"N\" [{}]", colours(&[n.map(|c| -c); 4])));
    for (x, y) in [(-1.2, -1.1), (0.2, 0.3), (1.1, 0.9)] {
        assert_colour(&against, pixel_of(x, y), [0.5; 3], 2e-3, "turned normals");
        assert_colour(&towards, pixel_of(x, y), [0.5; 3], 2e-3, "normals as given");
    }
}

// ---------------------------------------------------------------------------------------
// Instances
// ---------------------------------------------------------------------------------------

/// A PointsPolygons of two faces, a 1 × ½ rectangle and a trapezoid on it (widths 1 and
/// ½, height ½), area ½ + ⅜ = ⅞.
const ELL: &str = "PointsPolygons [4 4] [0 1 2 3 3 2 4 5] \"P\" [-0.5 -0.5 0  0.5 -0.5 0  0.5 0 0  -0.5 0 0  0 0.5 0  -0.5 0.5 0]";

#[test]
fn two_object_instances_cover_what_two_copies_do() {
    let placements = [
        "Translate -0.9 0.3 5\n  Rotate 20 0 0 1",
        "Translate 0.8 -0.6 5",
    ];
    let mut copies = String::from("  Surface \"constant\"\n");
    let mut instances =
        format!("  ObjectBegin 1\n    {ELL}\n  ObjectEnd\n  Surface \"constant\"\n");
    for p in placements {
        writeln!(copies, "  AttributeBegin\n  {p}\n  {ELL}\n  AttributeEnd").unwrap();
        writeln!(
            instances,
            "  AttributeBegin\n  {p}\n  ObjectInstance 1\n  AttributeEnd"
        )
        .unwrap();
    }
    // render_image asserts that neither the scene nor the renderer reported an error.
    let copies = render_image(&ortho(&copies));
    let instances = render_image(&ortho(&instances));
    assert_area(&copies, 2.0 * 0.875, "two copies");
    for p in 0..copies.len() {
        let (a, b) = (copies.rgba(p), instances.rgba(p));
        assert!(
            a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-6),
            "pixel {p}: copies {a:?}, instances {b:?}"
        );
    }
}

// ---------------------------------------------------------------------------------------
// A ground plane through the eye plane
// ---------------------------------------------------------------------------------------

/// The camera 1 above an infinite-looking floor, pitched down by α. In camera space the
/// floor's forward direction is e = (0, sin α, cos α), its normal n = (0, cos α, −sin α),
/// and the floor is one Polygon, the square ±`extent` along x and e through −n: it reaches
/// far behind the eye. The horizon is the image of e, screen y = tan α / tan(fov / 2); the
/// far edge lies 1 / (extent cos² α) below it in tan, under 0.06 pixel for extent ≥ 1000.
/// Every pixel a pixel or more below the horizon must be covered (α 1 within 1e-3: no piece
/// lost, no crack between pieces), every pixel a pixel or more above it empty, and no
/// channel anywhere NaN.
fn check_ground_plane(extent: f64) {
    let (alpha, half_fov) = (10f64.to_radians(), 30f64.to_radians());
    let e = [0.0, alpha.sin(), alpha.cos()];
    let n = [0.0, alpha.cos(), -alpha.sin()];
    let corner =
        |a: f64, b: f64| [0, 1, 2].map(|k| -n[k] + b * e[k] + if k == 0 { a } else { 0.0 });
    let quad: Vec<f64> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .flat_map(|&(a, b)| corner(a * extent, b * extent))
        .collect();
    let rib = format!(
        r#"Display "{{dir}}/out.exr" "exr" "rgbaz"
Format 64 64 1
Projection "perspective" "fov" [60]
PixelFilter "box" 1 1
Hider "zbuffer"
WorldBegin
  Surface "constant"
  Color [0.3 0.6 0.9]
  Polygon "P" [{}]
WorldEnd
"#,
        floats(&quad)
    );
    let img = render_image(&rib);
    for p in 0..img.len() {
        let c = img.rgba(p);
        assert!(c.iter().all(|v| v.is_finite()), "pixel {p}: {c:?}");
        if let Some(z) = img.z(p) {
            assert!(!z.is_nan(), "pixel {p}: z NaN");
        }
    }
    // Screen y runs from 1 (row 0's top) to −1 over 64 rows; the horizon's row:
    let horizon = (1.0 - alpha.tan() / half_fov.tan()) * 32.0;
    let (mut below, mut above) = (0, 0);
    for j in 0..SIZE {
        let (top, bottom) = (f64::from(j), f64::from(j + 1));
        for i in 0..SIZE {
            let a = alpha_at(&img, i, j);
            if top > horizon + 1.0 {
                assert!(
                    (a - 1.0).abs() < 1e-3,
                    "below the horizon: ({i}, {j}) α {a}"
                );
                below += 1;
            } else if bottom < horizon - 1.0 {
                assert_eq!(a, 0.0, "above the horizon: ({i}, {j})");
                above += 1;
            }
        }
    }
    assert!(below > 2000 && above > 1000, "below {below}, above {above}");
}

#[test]
fn a_huge_ground_plane_fills_everything_below_the_horizon() {
    check_ground_plane(1e3);
}

/// Measured (worst α a pixel or more below the horizon): extent 10² 0.99978, 10³ 0.99954,
/// 10⁴ 0.99481, in pixels scattered over the whole floor. The loss grows with the extent:
/// it looks like cracks between the pieces of the one face, from evaluating positions of
/// magnitude 10⁴ in f32 (the input `P` itself is only good to 1e-3 there).
#[test]
fn a_ground_plane_of_extent_1e4_fills_everything_below_the_horizon() {
    check_ground_plane(1e4);
}

// ---------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------

/// Renders `rib` (read as `test.rib`), returning every diagnostic and notice as text and
/// the image; unlike `common::render_in`, errors are expected.
fn render_with_errors(rib: &str) -> (Vec<String>, Vec<Notice>, FloatImage) {
    let dir = tempfile::tempdir().unwrap();
    let text = rib.replace("{dir}", &dir.path().display().to_string());
    let reader = rib::Reader::new(Cursor::new(text.into_bytes()), "test.rib");
    let mut ctx = ri::Context::new(Renderer::new(RenderConfig::default()));
    ctx.read_items(reader, None);
    ctx.finish();
    let errors = ctx.diagnostics().errors().map(|d| d.to_string()).collect();
    let mut r = ctx.into_sink();
    let notices = r.take_notices();
    (errors, notices, r.last_image().expect("an image").clone())
}

#[test]
fn points_polygons_indexing_past_p_is_an_error_with_its_place() {
    // Vertex 5 of a P that has 3 points; then a good sphere, which must still render.
    let bad = "  PointsPolygons [3] [0 1 5] \"P\" [0 0 0  1 0 0  0 1 0]";
    let rib = ortho(&format!(
        "  Surface \"constant\"\n  Translate 0 0 5\n{bad}\n  Sphere 1 -1 1 360\n"
    ));
    let line = rib.lines().position(|l| l == bad).unwrap() + 1;
    // The place is the offending parameter's.
    let column = bad.find("\"P\"").unwrap() + 1;
    let (errors, notices, img) = render_with_errors(&rib);
    let all: Vec<String> = errors
        .iter()
        .cloned()
        .chain(notices.iter().filter(|n| n.error).map(|n| n.to_string()))
        .collect();
    assert_eq!(all.len(), 1, "one error: {all:?}");
    let place = format!("test.rib:{line}:{column}: ");
    assert!(
        all[0].starts_with(&place),
        "{all:?} should start with {place}"
    );
    assert!(all[0].contains("PointsPolygons"), "{all:?}");
    assert_area(&img, PI, "the sphere after the bad mesh");
}

// ---------------------------------------------------------------------------------------
// Determinism
// ---------------------------------------------------------------------------------------

/// A wavy 50 × 50 grid as 5000 triangles, per-vertex colour, partly transparent, matte
/// under a distant light, written to an 8-bit TIFF (with its dither) and a float EXR.
fn five_thousand_triangles() -> String {
    let n = 50;
    let (mut points, mut cs) = (Vec::new(), Vec::new());
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (
                -1.8 + 3.6 * f64::from(i) / f64::from(n),
                -1.8 + 3.6 * f64::from(j) / f64::from(n),
            );
            points.extend([x, y, 0.3 * (3.0 * x).sin() * (2.0 * y).cos()]);
            cs.extend([0.5 + 0.5 * x / 1.8, 0.5 - 0.5 * y / 1.8, 0.7]);
        }
    }
    let (mut nvertices, mut vertices) = (String::new(), String::new());
    for j in 0..n {
        for i in 0..n {
            let v = |di: u32, dj: u32| (j + dj) * (n + 1) + i + di;
            for t in [[v(0, 0), v(1, 0), v(1, 1)], [v(0, 0), v(1, 1), v(0, 1)]] {
                nvertices.push_str("3 ");
                write!(vertices, "{} {} {} ", t[0], t[1], t[2]).unwrap();
            }
        }
    }
    format!(
        r#"Display "{{dir}}/d.tif" "tiff" "rgba"
Display "+{{dir}}/f.exr" "exr" "rgbaz"
Format 64 64 1
ScreenWindow -2 2 -2 2
Projection "orthographic"
Hider "zbuffer"
WorldBegin
  LightSource "ambientlight" 1 "intensity" [0.2]
  LightSource "distantlight" 2 "from" [0 0 0] "to" [-1 -1 1]
  Surface "matte"
  Opacity [0.7 0.7 0.7]
  Translate 0 0 5
  Rotate 25 1 0.3 0
  PointsPolygons [{nvertices}] [{vertices}] "P" [{}] "vertex color Cs" [{}]
WorldEnd
"#,
        floats(&points),
        floats(&cs)
    )
}

/// The TIFF and EXR bytes of `rib` rendered in a rayon pool of `threads`.
fn files_with(threads: usize, rib: &str) -> (Vec<u8>, Vec<u8>, f64) {
    let (r, dir) = common::render_in_pool(threads, rib);
    let coverage = alpha_sum(r.last_image().expect("an image"));
    (
        std::fs::read(dir.path().join("d.tif")).unwrap(),
        std::fs::read(dir.path().join("f.exr")).unwrap(),
        coverage,
    )
}

#[test]
fn five_thousand_triangles_render_the_same_bytes_on_1_and_2_threads() {
    let rib = five_thousand_triangles();
    let one = files_with(1, &rib);
    let two = files_with(2, &rib);
    assert!(one.2 > 1000.0, "Σα {}: the mesh is in view", one.2);
    assert!(one.0 == two.0, "TIFF bytes differ");
    assert!(one.1 == two.1, "EXR bytes differ");
}

/// A patch wholly in front of the camera is sampled as one face: only a face that reaches
/// nearer than the near plane, or far beyond the frame, is cut before sampling (cutting a
/// small one would make its pieces, and so its texture footprints, those of a far larger
/// primitive).
#[test]
fn only_faces_through_the_eye_plane_or_far_beyond_the_frame_are_cut() {
    let dir = tempfile::tempdir().unwrap();
    let scene = |z: f64| {
        format!(
            "Display \"{{dir}}/a.tif\" \"tiff\" \"rgba\"\nFormat 200 100 1\n\
             Projection \"perspective\" \"fov\" [45]\nWorldBegin\n\
             Translate 0 0 {z}\n\
             Patch \"bilinear\" \"P\" [-1 1 0  1 1 0  -1 -1 0  1 -1 0]\nWorldEnd\n"
        )
    };
    let first_loop = |z: f64| {
        let r = common::render_in(dir.path(), &scene(z));
        r.stats()[0].sampling.pieces_per_loop[0]
    };
    assert_eq!(first_loop(5.0), 1, "in front of the camera: one face");
    // Through the eye plane (the patch spans z = −0.5…0.5 after a quarter turn).
    let tilted = scene(0.0).replace("Translate 0 0 0\n", "Translate 0 0.2 0\nRotate 90 1 0 0\n");
    let r = common::render_in(dir.path(), &tilted);
    assert!(
        r.stats()[0].sampling.pieces_per_loop[0] > 1,
        "cut before sampling"
    );
}
