//! Shading through the whole renderer, against values worked out by hand: Lambert's cosine
//! across a matte sphere lit by a distant light, a constant surface that ignores its
//! lights, texture_mapper's four colours on a disk (the texture found beside the RIB), and
//! an unknown surface that warns once and falls back to the default surface.
//!
//! Every scene is orthographic with `ScreenWindow -1.25 1.25 -1.25 1.25` over 64 pixels,
//! so pixel centre (i + ½, j + ½) is camera (x, y) = ((i + ½ − 32), (32 − j − ½)) / 25.6,
//! and the unit sphere or disk at z = 5 covers r = √(x² + y²) < 1. Colours are compared
//! un-premultiplied (colour / α), so the comparisons do not depend on coverage.

mod common;

use std::path::Path;

use film::FloatImage;
use render::Notice;

const PX_PER_UNIT: f64 = 25.6;

const HEADER: &str = r#"Display "{dir}/out.exr" "exr" "rgba"
Format 64 64 1
ScreenWindow -1.25 1.25 -1.25 1.25
Projection "orthographic"
PixelFilter "box" 1 1
PixelSamples 2 2
Hider "zbuffer"
"#;

/// The unit disk at z = 5 under texture_mapper with the map "quads", unlit.
const QUADS_DISK: &str = r#"WorldBegin
  Surface "texture_mapper" "mapname" "quads"
  Translate 0 0 5
  Disk 0 1 360
WorldEnd
"#;

/// Renders `body` (after [`HEADER`]) from `dir/scene.rib`: the image and every notice.
fn render_file(dir: &Path, body: &str) -> (FloatImage, Vec<Notice>) {
    common::render_file(dir, &format!("{HEADER}{body}"))
}

fn render(body: &str) -> (FloatImage, Vec<Notice>) {
    let dir = tempfile::tempdir().unwrap();
    render_file(dir.path(), body)
}

/// The camera-space (x, y) of pixel (i, j)'s centre.
fn camera_xy(i: u32, j: u32) -> (f64, f64) {
    (
        (f64::from(i) + 0.5 - 32.0) / PX_PER_UNIT,
        (32.0 - f64::from(j) - 0.5) / PX_PER_UNIT,
    )
}

/// Pixel (i, j)'s colour divided by its α, and its α.
fn colour_at(img: &FloatImage, i: u32, j: u32) -> ([f64; 3], f64) {
    let [r, g, b, a] = img.rgba((j * img.width() + i) as usize);
    let a = f64::from(a);
    ([r, g, b].map(|c| f64::from(c) / a), a)
}

/// The pixel whose centre is nearest camera (x, y).
fn pixel_of(x: f64, y: f64) -> (u32, u32) {
    let i = (x * PX_PER_UNIT + 32.0 - 0.5).round() as u32;
    let j = (32.0 - y * PX_PER_UNIT - 0.5).round() as u32;
    (i, j)
}

/// Every pixel whose centre lies within radius `rmax` of the sphere's centre, with the
/// unit sphere's outward normal there (z towards the eye is negative).
fn disc_pixels(rmax: f64) -> impl Iterator<Item = (u32, u32, [f64; 3])> {
    (0..64u32).flat_map(move |j| {
        (0..64u32).filter_map(move |i| {
            let (x, y) = camera_xy(i, j);
            let r2 = x * x + y * y;
            (r2 < rmax * rmax).then(|| (i, j, [x, y, -(1.0 - r2).sqrt()]))
        })
    })
}

#[test]
fn matte_sphere_under_a_distant_light_follows_lambert() {
    // The light travels along (−1, 0, 1)/√2, so the direction towards it is
    // L = (1, 0, −1)/√2 and Ci = Kd · Cs · max(0, N · L) = max(0, (x − z)/√2) for
    // Cs = Kd = intensity = 1 and no ambient light: the right half of the front is lit.
    let (img, notices) = render(
        r#"WorldBegin
  LightSource "distantlight" 1 "from" [0 0 0] "to" [-1 0 1]
  Surface "matte"
  Sides 1
  Translate 0 0 5
  Sphere 1 -1 1 360
WorldEnd
"#,
    );
    assert!(notices.is_empty(), "{notices:?}");
    let (mut lit, mut dark, mut worst) = (0, 0, 0.0f64);
    // Lit pixels are compared where the cosine changes slowly across a pixel (r < 0.8);
    // unlit ones must be black right up to the rim.
    for (i, j, n) in disc_pixels(0.97) {
        let cos = (n[0] - n[2]) / 2f64.sqrt();
        let r = (n[0] * n[0] + n[1] * n[1]).sqrt();
        let (c, a) = colour_at(&img, i, j);
        assert!(a > 0.5, "({i}, {j}): α {a}");
        if cos > 0.1 && r < 0.8 {
            lit += 1;
            for ch in c {
                let err = (ch - cos).abs();
                worst = worst.max(err);
                assert!(err < 0.03, "({i}, {j}): {ch} vs cos θ = {cos}");
            }
        } else if cos < -0.1 {
            dark += 1;
            assert!(
                c.iter().all(|&ch| ch.abs() < 1e-6),
                "({i}, {j}): {c:?} unlit"
            );
        }
    }
    assert!(lit > 1000 && dark > 100, "lit {lit}, dark {dark}");
    // The spot directly facing the light, N = L: x = 1/√2, y = 0, full intensity.
    let (i, j) = pixel_of(0.5f64.sqrt(), 0.0);
    let (c, _) = colour_at(&img, i, j);
    assert!((c[0] - 1.0).abs() < 0.02, "facing the light: {c:?}");
    eprintln!("largest |Ci − cos θ| over {lit} lit pixels: {worst:.4}");
}

#[test]
fn a_constant_surface_ignores_its_lights() {
    let (img, notices) = render(
        r#"WorldBegin
  LightSource "ambientlight" 1 "intensity" [0.5]
  LightSource "distantlight" 2 "from" [0 0 0] "to" [-1 0 1]
  Surface "constant"
  Color [0.2 0.4 0.6]
  Sides 1
  Translate 0 0 5
  Sphere 1 -1 1 360
WorldEnd
"#,
    );
    assert!(notices.is_empty(), "{notices:?}");
    let mut count = 0;
    for (i, j, _) in disc_pixels(0.9) {
        let (c, _) = colour_at(&img, i, j);
        for (got, want) in c.iter().zip([0.2, 0.4, 0.6]) {
            assert!((got - want).abs() < 1e-4, "({i}, {j}): {c:?}");
        }
        count += 1;
    }
    assert!(count > 1500, "{count}");
}

/// A 16 × 16 RGB TIFF of four 8 × 8 blocks: red top left, green top right, blue bottom
/// left, yellow bottom right.
fn write_quadrants(path: &Path) {
    let mut rgb = Vec::with_capacity(16 * 16 * 3);
    for row in 0..16 {
        for col in 0..16 {
            rgb.extend_from_slice(match (col < 8, row < 8) {
                (true, true) => &[255u8, 0, 0],
                (false, true) => &[0, 255, 0],
                (true, false) => &[0, 0, 255],
                (false, false) => &[255, 255, 0],
            });
        }
    }
    let file = std::fs::File::create(path).unwrap();
    let mut enc = tiff::encoder::TiffEncoder::new(file).unwrap();
    enc.write_image::<tiff::encoder::colortype::RGB8>(16, 16, &rgb)
        .unwrap();
}

#[test]
fn texture_mapper_puts_each_quadrant_of_the_map_on_the_disk() {
    // The disk's s = u runs counter-clockwise from +x (φ = 360° · s) and t = v from the rim
    // (r = 1 − t) to the centre. Texture t runs down the rows, so the map's top half
    // (t < ½) is the outer ring and its left half (s < ½) the upper half of the image.
    // Block centres (s, t) = (¼ or ¾, ¼ or ¾): φ = 90° or 270°, r = ¾ or ¼. The map is
    // found beside the RIB as "quads" + ".tif"; no light: texture_mapper shows it unlit.
    let dir = tempfile::tempdir().unwrap();
    write_quadrants(&dir.path().join("quads.tif"));
    let (img, notices) = render_file(dir.path(), QUADS_DISK);
    assert!(notices.is_empty(), "{notices:?}");
    check_quadrants(&img);
}

#[test]
fn textures_are_also_found_on_the_texture_searchpath() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("maps")).unwrap();
    write_quadrants(&dir.path().join("maps/quads.tif"));
    let (img, notices) = render_file(
        dir.path(),
        &format!("Option \"searchpath\" \"texture\" [\"{{dir}}/maps\"]\n{QUADS_DISK}"),
    );
    assert!(notices.is_empty(), "{notices:?}");
    check_quadrants(&img);
}

/// The disk of the two tests above shows each block of [`write_quadrants`]'s map.
fn check_quadrants(img: &FloatImage) {
    let cases = [
        ((0.0, 0.75), [1.0, 0.0, 0.0], "red: s ¼, t ¼"),
        ((0.0, -0.75), [0.0, 1.0, 0.0], "green: s ¾, t ¼"),
        ((0.0, 0.25), [0.0, 0.0, 1.0], "blue: s ¼, t ¾"),
        ((0.0, -0.25), [1.0, 1.0, 0.0], "yellow: s ¾, t ¾"),
        // Off the axis, still inside each block: φ = 60° / 240°, r = 0.6 / 0.3.
        ((0.3, 0.52), [1.0, 0.0, 0.0], "red"),
        ((-0.3, -0.52), [0.0, 1.0, 0.0], "green"),
        ((0.15, 0.26), [0.0, 0.0, 1.0], "blue"),
        ((-0.15, -0.26), [1.0, 1.0, 0.0], "yellow"),
    ];
    for ((x, y), want, what) in cases {
        let (i, j) = pixel_of(x, y);
        let (c, a) = colour_at(img, i, j);
        // α only has to show the disk is there: coverage is film's business (the sphere
        // tests bound its known scatter); the colour is compared un-premultiplied.
        assert!(a > 0.8, "{what} at ({i}, {j}): α {a}");
        for (got, want) in c.iter().zip(want) {
            assert!((got - want).abs() < 0.02, "{what} at ({i}, {j}): {c:?}");
        }
    }
}

#[test]
fn a_missing_texture_warns_once_and_shades_black() {
    let (img, notices) = render(
        r#"WorldBegin
  Surface "texture_mapper" "mapname" "no-such-map"
  Translate 0 0 5
  Disk 0 1 360
  Disk 0 0.5 360
WorldEnd
"#,
    );
    let about: Vec<_> = notices
        .iter()
        .filter(|n| n.message.contains("no-such-map"))
        .collect();
    assert_eq!(about.len(), 1, "{notices:?}");
    let (c, _) = colour_at(&img, 32, 20);
    assert!(c.iter().all(|&ch| ch.abs() < 1e-4), "{c:?}");
}

#[test]
fn an_unknown_surface_warns_once_and_renders_with_the_default_surface() {
    // Two primitives, two Surface requests naming the same unknown shader: one warning.
    // defaultsurface: Ci = Cs · (Ka + Kd · d²) with d = normalize(I) · normalize(N); in an
    // orthographic view I runs along +z, so d² = 1 − r² on the unit sphere.
    let (img, notices) = render(
        r#"WorldBegin
  Color [0.5 1 0.25]
  Sides 1
  AttributeBegin
    Surface "nosuch" "Kd" [2]
    Translate 0 0 5
    Sphere 1 -1 1 360
  AttributeEnd
  AttributeBegin
    Surface "nosuch"
    Translate 0 0 20
    Sphere 0.1 -0.1 0.1 360
  AttributeEnd
WorldEnd
"#,
    );
    let about: Vec<_> = notices
        .iter()
        .filter(|n| n.message.contains("nosuch"))
        .collect();
    assert_eq!(about.len(), 1, "{notices:?}");
    assert!(about[0].location.is_some(), "{:?}", about[0]);
    for (i, j, n) in disc_pixels(0.8) {
        let shade = 0.2 + 0.8 * n[2] * n[2];
        let (c, _) = colour_at(&img, i, j);
        for (got, cs) in c.iter().zip([0.5, 1.0, 0.25]) {
            assert!(
                (got - cs * shade).abs() < 0.02,
                "({i}, {j}): {c:?} vs {shade} · Cs"
            );
        }
    }
}
