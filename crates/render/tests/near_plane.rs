//! Primitives behind the camera, nearer than the near clipping plane, or around the eye.
//!
//! A regression: a quadric entirely behind a perspective camera used to bound as "the
//! whole view volume" (its projection through the eye plane has no finite image), so the
//! sampler split it to the depth limit and a 320 × 320 frame took minutes (Aqsis's
//! `Texturing/real_env_test.rib` has such a cone and cylinder). Clipped geometry must cost
//! almost nothing and leave the image empty; geometry around the eye must still render
//! where it lies beyond the near plane.

mod common;

use std::time::{Duration, Instant};

const HEADER: &str = r#"Display "{dir}/out.exr" "exr" "rgba"
Format 96 96 1
Projection "perspective" "fov" [91]
Clipping 0.1 100000
PixelSamples 2 2
"#;

fn rib(body: &str) -> String {
    format!("{HEADER}WorldBegin\n{body}WorldEnd\n")
}

/// Render `body`, returning the image's summed alpha and the points shaded.
fn render(body: &str) -> (f64, u64) {
    let dir = tempfile::tempdir().unwrap();
    let r = common::render_in(dir.path(), &rib(body));
    let img = r.last_image().expect("an image");
    let alpha: f64 = (0..img.len()).map(|p| f64::from(img.rgba(p)[3])).sum();
    let shaded = r.stats().iter().map(|s| s.sampling.shaded).sum();
    (alpha, shaded)
}

#[test]
fn quadrics_behind_the_camera_cost_nothing_and_show_nothing() {
    let t0 = Instant::now();
    for prim in [
        "Sphere 22 -22 22 360",
        "Rotate -90 1 0 0\nCone 90 22 360",
        "Rotate -90 1 0 0\nDisk 0 22 360",
        "Cylinder 22 0 80 360",
        "Torus 20 8 0 360 360",
    ] {
        let (alpha, shaded) = render(&format!("Translate 0 -28 -100\n{prim}\n"));
        assert_eq!(alpha, 0.0, "{prim}: something visible behind the camera");
        assert_eq!(shaded, 0, "{prim}: shaded points behind the camera");
    }
    // Between the eye and the near plane (z from 0.02 to 0.06 < 0.1): clipped.
    let (alpha, shaded) = render("Translate 0 0 0.04\nSphere 0.02 -0.02 0.02 360\n");
    assert_eq!((alpha, shaded), (0.0, 0));
    // Generous: each of these took minutes before the fix, and milliseconds after.
    assert!(t0.elapsed() < Duration::from_secs(60));
}

#[test]
fn a_sphere_around_the_eye_covers_the_frame() {
    // The eye at the centre of a sphere of radius 5, seen from inside (Sides 2): every
    // pixel sees it, beyond the near plane.
    let (alpha, shaded) = render("Sides 2\nSphere 5 -5 5 360\n");
    let pixels = 96.0 * 96.0;
    assert!(
        (alpha - pixels).abs() < 0.01 * pixels,
        "summed alpha {alpha} of {pixels}"
    );
    assert!(shaded > 0);
}

#[test]
fn a_sphere_through_the_near_plane_shows_only_its_far_part() {
    // A unit sphere centred 0.5 in front of the eye: its part nearer than 0.1 is clipped,
    // the rest (seen from inside, Sides 2) still covers the whole frame.
    let (alpha, _) = render("Sides 2\nTranslate 0 0 0.5\nSphere 1 -1 1 360\n");
    let pixels = 96.0 * 96.0;
    assert!(
        (alpha - pixels).abs() < 0.01 * pixels,
        "summed alpha {alpha} of {pixels}"
    );
}

#[test]
fn a_big_sphere_around_an_off_centre_eye_renders_quickly() {
    // Aqsis's Bug1023260: a sphere of radius 20 whose centre is 5 in front of the eye, with
    // the default (tiny) near plane. The pieces reaching through the eye plane have no
    // finite projection; they must be culled in camera space, not split to the limit.
    let t0 = Instant::now();
    let dir = tempfile::tempdir().unwrap();
    let rib = "Display \"{dir}/out.exr\" \"exr\" \"rgba\"\nFormat 96 96 1\n\
               Projection \"perspective\" \"fov\" [40]\nTranslate 0 0 5\nWorldBegin\n\
               Sides 2\nSphere 20 -20 20 360\nWorldEnd\n";
    let r = common::render_in(dir.path(), rib);
    let img = r.last_image().expect("an image");
    let alpha: f64 = (0..img.len()).map(|p| f64::from(img.rgba(p)[3])).sum();
    assert!(
        (alpha - 96.0 * 96.0).abs() < 0.01 * 96.0 * 96.0,
        "alpha {alpha}"
    );
    assert!(t0.elapsed() < Duration::from_secs(60));
}
