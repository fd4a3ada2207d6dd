//! Seam probe (issue 3): a unit sphere assembled from 8 latitude bands × 16 longitude
//! wedges of abutting `Sphere` primitives, constant white on black, with the thesis's two
//! compositing hiders. One whole sphere would be opaque everywhere inside its silhouette;
//! the assembled one shows where object images that share an edge fail to add up to full
//! coverage.
//!
//! Why it cannot be perfect here: each primitive is its own object image, and the thesis
//! composites object images with `over` (paint) or by z (zbuffer). Where two pieces split
//! a pixel with coverage α₁ + α₂ = 1, `over` gives α₁ + α₂ − α₁α₂ < 1 (0.75 at worst), and
//! the z-buffer keeps roughly the nearer one. A hider that resolves coverage at sub-pixel
//! samples across primitives (the next issue's "hidden") must make every seam pixel 1.
//!
//! The test classifies pixels analytically: a pixel whose square (grown by a quarter pixel
//! for the coverage splats) sees one band and wedge only, and lies well inside the
//! silhouette, is *interior*; one that sees two or more is on a *seam*. It prints the
//! minimum and mean α of each class and the count under 0.99, and asserts them loosely
//! around the figures measured when it was written, so a regression shows.

mod common;

use common::render_image;

const SIZE: u32 = 128;
/// ScreenWindow ±HALF: 128 / 2.2 ≈ 58.2 pixels per unit.
const HALF: f64 = 1.1;
const BANDS: usize = 8;
const WEDGES: usize = 16;
/// The tilt (degrees about x) that turns the lower pole (z = −1) 30° towards the eye, so
/// that all 16 wedges meet in view.
const TILT: f64 = -60.0;

/// The assembled sphere.
fn scene(hider: &str) -> String {
    let mut prims = String::new();
    let step = 360.0 / WEDGES as f64;
    for b in 0..BANDS {
        let z0 = -1.0 + 2.0 * b as f64 / BANDS as f64;
        let z1 = -1.0 + 2.0 * (b + 1) as f64 / BANDS as f64;
        for w in 0..WEDGES {
            prims.push_str(&format!(
                "  TransformBegin\n    Rotate {} 0 0 1\n    Sphere 1 {z0} {z1} {step}\n  TransformEnd\n",
                step * w as f64
            ));
        }
    }
    scene_of(hider, &prims)
}

/// The frame around `prims`, in the sphere's object space.
fn scene_of(hider: &str, prims: &str) -> String {
    format!(
        r#"Display "{{dir}}/seams.exr" "exr" "rgba"
Format {SIZE} {SIZE} 1
ScreenWindow -{HALF} {HALF} -{HALF} {HALF}
Projection "orthographic"
PixelFilter "box" 1 1
Hider "{hider}"
WorldBegin
  Sides 1
  Surface "constant"
  Color [1 1 1]
  Translate 0 0 5
  Rotate {TILT} 1 0 0
{prims}WorldEnd
"#
    )
}

/// The (band, wedge) seen at raster point (x, y), or `None` off the sphere or near its
/// silhouette (within `margin` pixels).
fn patch_at(x: f64, y: f64, margin: f64) -> Option<(usize, usize)> {
    let px_per_unit = f64::from(SIZE) / (2.0 * HALF);
    let sx = -HALF + x / px_per_unit;
    let sy = HALF - y / px_per_unit;
    let r2 = sx * sx + sy * sy;
    let limit = 1.0 - margin / px_per_unit;
    if r2 > limit * limit {
        return None;
    }
    // The visible point relative to the centre, in camera space (z towards the eye is −).
    let (cx, cy, cz) = (sx, sy, -(1.0 - r2).sqrt());
    // Undo the tilt about x (the registration test checks the sense of the rotation).
    let t = TILT.to_radians();
    let (qx, qy, qz) = (
        cx,
        cy * t.cos() + cz * t.sin(),
        -cy * t.sin() + cz * t.cos(),
    );
    let band = (((qz + 1.0) / 2.0 * BANDS as f64).floor() as usize).min(BANDS - 1);
    let phi = qy.atan2(qx).rem_euclid(std::f64::consts::TAU);
    let wedge = ((phi / std::f64::consts::TAU * WEDGES as f64).floor() as usize) % WEDGES;
    Some((band, wedge))
}

#[derive(Debug, Default)]
struct Figures {
    n: usize,
    min: f64,
    sum: f64,
    below: usize,
}

impl Figures {
    fn add(&mut self, a: f64) {
        if self.n == 0 || a < self.min {
            self.min = a;
        }
        self.n += 1;
        self.sum += a;
        if a < 0.99 {
            self.below += 1;
        }
    }
    fn mean(&self) -> f64 {
        self.sum / self.n as f64
    }
}

/// The pixels whose square (grown by a quarter pixel) lies inside the silhouette, each
/// with whether it sees two or more patches (a seam pixel).
fn classified() -> Vec<(u32, u32, bool)> {
    const K: usize = 7;
    let mut out = Vec::new();
    for y in 0..SIZE {
        for x in 0..SIZE {
            let mut seen = Vec::new();
            let mut off = false;
            for i in 0..K {
                for j in 0..K {
                    let fx = f64::from(x) - 0.25 + 1.5 * i as f64 / (K - 1) as f64;
                    let fy = f64::from(y) - 0.25 + 1.5 * j as f64 / (K - 1) as f64;
                    match patch_at(fx, fy, 2.0) {
                        Some(p) => {
                            if !seen.contains(&p) {
                                seen.push(p);
                            }
                        }
                        None => off = true,
                    }
                }
            }
            if !off {
                out.push((x, y, seen.len() > 1));
            }
        }
    }
    out
}

/// (interior, seam) figures of the α channel.
fn measure(label: &str, rib: &str) -> (Figures, Figures) {
    let img = render_image(rib);
    let (mut interior, mut seam) = (Figures::default(), Figures::default());
    for (x, y, on_seam) in classified() {
        let a = f64::from(common::alpha_at(&img, x, y));
        if on_seam {
            seam.add(a);
        } else {
            interior.add(a);
        }
    }
    println!(
        "seam probe, {label}: interior {} px: min α {:.4} mean {:.4}, {} below 0.99; \
         seam {} px: min α {:.4} mean {:.4}, {} below 0.99",
        interior.n,
        interior.min,
        interior.mean(),
        interior.below,
        seam.n,
        seam.min,
        seam.mean(),
        seam.below
    );
    (interior, seam)
}

/// Mean α over the pixels whose centre the classification puts in a patch for which
/// `inside` holds, and over those it puts elsewhere.
fn registration(prims: &str, inside: impl Fn((usize, usize)) -> bool) -> (f64, f64) {
    let img = render_image(&scene_of("zbuffer", prims));
    let (mut a_in, mut n_in, mut a_out, mut n_out) = (0.0, 0, 0.0, 0);
    for y in 0..SIZE {
        for x in 0..SIZE {
            let Some(p) = patch_at(f64::from(x) + 0.5, f64::from(y) + 0.5, 2.0) else {
                continue;
            };
            let a = f64::from(common::alpha_at(&img, x, y));
            if inside(p) {
                a_in += a;
                n_in += 1;
            } else {
                a_out += a;
                n_out += 1;
            }
        }
    }
    assert!(n_in > 100 && n_out > 100, "{n_in} {n_out}");
    (a_in / f64::from(n_in), a_out / f64::from(n_out))
}

#[test]
fn the_classification_registers_with_the_render() {
    // The analytic side must put bands and wedges where the renderer draws them: render
    // one band alone, then one wedge alone, and compare with the classes. (A sign error
    // in the tilt or the raster y axis would show the pole on the wrong side.)
    let (i, o) = registration("  Sphere 1 -1 -0.75 360\n", |(b, _)| b == 0);
    assert!(
        i > 0.95 && o < 0.05,
        "bottom band: α {i} inside, {o} outside"
    );
    let (i, o) = registration("  Sphere 1 -1 1 90\n", |(_, w)| w < 4);
    assert!(
        i > 0.95 && o < 0.05,
        "first quarter: α {i} inside, {o} outside"
    );
}

#[test]
fn one_whole_sphere_has_no_seam() {
    // The control: the same sphere as one primitive, measured on the same pixel classes,
    // has no seam deficit; what the assembled sphere loses there is the seams' doing.
    let (interior, seam) = measure(
        "one whole sphere",
        &scene_of("zbuffer", "  Sphere 1 -1 1 360\n"),
    );
    assert!(
        interior.mean() > 0.999 && interior.below == 0,
        "{interior:?}"
    );
    assert!(seam.mean() > 0.999 && seam.min > 0.98, "{seam:?}");
}

#[test]
fn seam_probe_zbuffer() {
    let (interior, seam) = measure("Hider zbuffer", &scene("zbuffer"));
    check(&interior, &seam, SEAM_ZBUFFER);
}

#[test]
fn seam_probe_hidden_is_exactly_white() {
    // Issue 6: with the hidden hider every pixel inside the silhouette, seam or not, is
    // exactly white with α 1: samples are resolved across primitives, and each piece's
    // boundary edges are grown by their chord sag so that abutting pieces never gap.
    let (interior, seam) = measure("Hider hidden", &scene("hidden"));
    let img = render_image(&scene("hidden"));
    let mut wrong = Vec::new();
    for (x, y, _) in classified() {
        let p = img.rgba((y * SIZE + x) as usize);
        if p != [1.0; 4] {
            wrong.push((x, y, p));
        }
    }
    assert!(
        wrong.is_empty() && interior.n > 5000 && seam.n > 1000,
        "{} of {} pixels not exactly white: {:?}",
        wrong.len(),
        interior.n + seam.n,
        &wrong[..wrong.len().min(8)]
    );
}

#[test]
fn seam_probe_paint() {
    let (interior, seam) = measure("Hider paint", &scene("paint"));
    check(&interior, &seam, SEAM_PAINT);
}

/// Loose bounds around the measured seam figures: (min α at least, mean α at least,
/// pixels below 0.99 at most).
struct Bounds {
    min: f64,
    mean: f64,
    below: usize,
}

/// Measured (both hiders, with film's exact polygon coverage): seam min α 0.660, mean
/// 0.913, 1496 of 2636 seam pixels below 0.99; interior min 0.997, mean 1.000, none below
/// 0.99; the one-sphere control on the seam pixels: min 0.994, mean 1.000. (Before exact
/// coverage: seam 0.640 / 0.911 / 1687, interior mean 0.997.) Alpha is the same for both
/// hiders because `over` is commutative in α, and the z-buffer's weighting composites
/// these equal-depth neighbours with it too.
const SEAM_ZBUFFER: Bounds = Bounds {
    min: 0.55,
    mean: 0.88,
    below: 1750,
};
const SEAM_PAINT: Bounds = Bounds {
    min: 0.55,
    mean: 0.88,
    below: 1750,
};

fn check(interior: &Figures, seam: &Figures, b: Bounds) {
    assert!(interior.n > 5000 && seam.n > 1000, "{interior:?} {seam:?}");
    // Inside one primitive the coverage is whole.
    assert!(
        interior.mean() > 0.999 && interior.min > 0.99,
        "{interior:?}"
    );
    assert!(seam.min >= b.min, "seam min α {} < {}", seam.min, b.min);
    assert!(
        seam.mean() >= b.mean,
        "seam mean α {} < {}",
        seam.mean(),
        b.mean
    );
    assert!(
        seam.below <= b.below,
        "{} seam pixels below 0.99 (> {})",
        seam.below,
        b.below
    );
}
