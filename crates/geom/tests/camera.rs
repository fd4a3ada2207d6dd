//! The camera against RISpec 3.2 §4.1.1: screen-window corners land on raster corners,
//! fov and orthographic framing, pixel and frame aspect defaults, crop windows, depth.

use geom::{Camera, CameraError, CameraOptions, CropWindow, Projection, ScreenWindow};
use glam::{Vec3, Vec4};

fn cam(f: impl FnOnce(&mut CameraOptions)) -> Camera {
    let mut o = CameraOptions::default();
    f(&mut o);
    Camera::new(&o).expect("valid camera")
}

fn near(a: Vec3, b: Vec3, tol: f32) -> bool {
    (a - b).abs().max_element() <= tol
}

#[test]
fn defaults_are_risspec_defaults() {
    let c = cam(|_| {});
    assert_eq!(c.resolution(), (640, 480));
    assert_eq!(c.projection(), Projection::Orthographic);
    assert!((c.frame_aspect() - 4.0 / 3.0).abs() < 1e-6);
    let w = c.screen_window();
    assert!((w.left + 4.0 / 3.0).abs() < 1e-6 && (w.right - 4.0 / 3.0).abs() < 1e-6);
    assert_eq!((w.bottom, w.top), (-1.0, 1.0));
    assert_eq!(c.clipping(), (1e-10, 1e38));
    assert_eq!(
        Projection::perspective(),
        Projection::Perspective { fov_deg: 90.0 }
    );
}

#[test]
fn orthographic_screen_window_corners_map_to_raster_corners() {
    let c = cam(|_| {});
    let a = 4.0 / 3.0;
    assert!(near(
        c.to_pixel(Vec3::new(-a, 1.0, 5.0)).with_z(0.0),
        Vec3::ZERO,
        1e-3
    ));
    assert!(near(
        c.to_pixel(Vec3::new(a, -1.0, 5.0)).with_z(0.0),
        Vec3::new(640.0, 480.0, 0.0),
        1e-3
    ));
    assert!(near(
        c.to_pixel(Vec3::new(0.0, 0.0, 1.0)).with_z(0.0),
        Vec3::new(320.0, 240.0, 0.0),
        1e-3
    ));
    // An explicit screen window.
    let c = cam(|o| {
        o.screen_window = Some(ScreenWindow {
            left: 0.0,
            right: 10.0,
            bottom: -2.0,
            top: 3.0,
        });
    });
    assert!(near(
        c.to_pixel(Vec3::new(0.0, 3.0, 1.0)).with_z(0.0),
        Vec3::ZERO,
        1e-3
    ));
    assert!(near(
        c.to_pixel(Vec3::new(10.0, -2.0, 1.0)).with_z(0.0),
        Vec3::new(640.0, 480.0, 0.0),
        1e-3
    ));
}

#[test]
fn perspective_fov_frames_the_shorter_axis() {
    // Landscape: fov spans y; a point at angle fov/2 above the axis is at the top edge.
    let c = cam(|o| o.projection = Projection::Perspective { fov_deg: 40.0 });
    let t = 20f32.to_radians().tan();
    for z in [1.0, 7.5, 300.0] {
        let top = c.to_pixel(Vec3::new(0.0, t * z, z));
        assert!(
            (top.y - 0.0).abs() < 1e-2 && (top.x - 320.0).abs() < 1e-2,
            "{top}"
        );
        let right = c.to_pixel(Vec3::new(4.0 / 3.0 * t * z, -t * z, z));
        assert!(
            near(right.with_z(0.0), Vec3::new(640.0, 480.0, 0.0), 1e-2),
            "{right}"
        );
    }
    // Portrait: fov spans x.
    let c = cam(|o| {
        o.xres = 300;
        o.yres = 600;
        o.projection = Projection::perspective();
    });
    let edge = c.to_pixel(Vec3::new(2.0, 0.0, 2.0));
    assert!(
        (edge.x - 300.0).abs() < 1e-3 && (edge.y - 300.0).abs() < 1e-3,
        "{edge}"
    );
    let w = c.screen_window();
    assert_eq!((w.left, w.right, w.bottom, w.top), (-1.0, 1.0, -2.0, 2.0));
}

#[test]
fn matrices_agree_with_the_pixel_mapping() {
    let c = cam(|o| {
        o.projection = Projection::Perspective { fov_deg: 55.0 };
        o.near = 0.5;
        o.far = 100.0;
    });
    let m = c.raster_from_camera();
    for p in [
        Vec3::new(0.3, -0.2, 2.0),
        Vec3::new(-5.0, 4.0, 50.0),
        Vec3::new(0.0, 0.0, 0.5),
    ] {
        let h = m * p.extend(1.0);
        let r = h.truncate() / h.w;
        let q = c.to_pixel(p);
        assert!(
            (r.x - q.x).abs() < 1e-2 && (r.y - q.y).abs() < 1e-2,
            "{r} vs {q}"
        );
        // The matrix's z is projective depth: near → 0, far → 1.
    }
    let s = c.screen_from_camera();
    let zn = s * Vec4::new(0.0, 0.0, 0.5, 1.0);
    let zf = s * Vec4::new(0.0, 0.0, 100.0, 1.0);
    assert!((zn.z / zn.w).abs() < 1e-6 && (zf.z / zf.w - 1.0).abs() < 1e-6);
    // NDC: the screen window onto the unit square, y downwards.
    let ndc = c.ndc_from_camera() * Vec4::new(0.0, 0.0, 1.0, 1.0);
    assert!(((ndc.x / ndc.w) - 0.5).abs() < 1e-6 && ((ndc.y / ndc.w) - 0.5).abs() < 1e-6);
}

#[test]
fn pixel_depth_is_linear_between_near_and_far() {
    let c = cam(|o| {
        o.near = 1.0;
        o.far = 11.0;
    });
    assert_eq!(c.pixel_depth(1.0), 0.0);
    assert_eq!(c.pixel_depth(11.0), 1.0);
    assert!((c.pixel_depth(6.0) - 0.5).abs() < 1e-7);
    assert!(c.pixel_depth(0.5) < 0.0);
    assert!((c.camera_depth(0.25) - 3.5).abs() < 1e-6);
    // With the default clipping, distinct depths stay distinct in f32.
    let d = cam(|_| {});
    assert!(d.pixel_depth(5.0) < d.pixel_depth(5.001));
    assert!(d.pixel_depth(5.0) > 0.0);
}

#[test]
fn pixel_aspect_stretches_the_default_frame() {
    // Pixels twice as wide as tall: the frame aspect is 640·2/480.
    let c = cam(|o| o.pixel_aspect = 2.0);
    assert!((c.frame_aspect() - 8.0 / 3.0).abs() < 1e-6);
    let o = c.to_pixel(Vec3::new(0.0, 0.0, 1.0));
    let dx = c.to_pixel(Vec3::new(1.0, 0.0, 1.0)).x - o.x;
    let dy = o.y - c.to_pixel(Vec3::new(0.0, 1.0, 1.0)).y;
    // One unit covers half as many (twice as wide) pixels across as down: round stays round.
    assert!((dx * 2.0 - dy).abs() < 1e-3, "{dx} {dy}");
}

#[test]
fn mismatched_frame_aspect_fits_the_frame_top_left() {
    let c = cam(|o| {
        o.xres = 400;
        o.yres = 200;
        o.frame_aspect = Some(1.0);
    });
    assert_eq!(c.frame_size(), (200.0, 200.0));
    let w = c.screen_window();
    assert_eq!((w.left, w.right, w.bottom, w.top), (-1.0, 1.0, -1.0, 1.0));
    let corner = c.to_pixel(Vec3::new(1.0, -1.0, 1.0));
    assert!(near(corner.with_z(0.0), Vec3::new(200.0, 200.0, 0.0), 1e-3));
    let vv = c.view_volume(0.0, 0.0);
    assert_eq!((vv.x, vv.y), ((0.0, 200.0), (0.0, 200.0)));
    // A frame wider than the raster is limited by the width instead.
    let c = cam(|o| {
        o.xres = 200;
        o.yres = 200;
        o.frame_aspect = Some(2.0);
    });
    assert_eq!(c.frame_size(), (200.0, 100.0));
}

#[test]
fn crop_window_selects_pixels_and_abutting_crops_tile() {
    let c = cam(|o| {
        o.crop_window = CropWindow {
            xmin: 0.25,
            xmax: 0.5,
            ymin: 0.1,
            ymax: 0.9,
        }
    });
    let w = c.pixel_window();
    assert_eq!((w.x0, w.x1, w.y0, w.y1), (160, 320, 48, 432));
    // The mapping itself does not move.
    let full = cam(|_| {});
    let p = Vec3::new(0.3, 0.2, 1.0);
    assert_eq!(c.to_pixel(p), full.to_pixel(p));
    for res in [1u32, 7, 100, 101, 640, 1919] {
        let cuts = [0.0, 1.0 / 3.0, 0.5, 0.77, 1.0];
        let mut next = 0;
        for pair in cuts.windows(2) {
            let c = cam(|o| {
                o.xres = res;
                o.crop_window = CropWindow {
                    xmin: pair[0],
                    xmax: pair[1],
                    ymin: 0.0,
                    ymax: 1.0,
                };
            });
            let w = c.pixel_window();
            assert_eq!(w.x0, next, "res {res} crop {pair:?}");
            next = w.x1;
        }
        assert_eq!(next, res);
    }
}

#[test]
fn bad_options_are_refused_with_reasons() {
    let bad = |f: fn(&mut CameraOptions)| {
        let mut o = CameraOptions::default();
        f(&mut o);
        Camera::new(&o).unwrap_err()
    };
    assert_eq!(
        bad(|o| o.xres = 0),
        CameraError::ZeroResolution { xres: 0, yres: 480 }
    );
    assert!(matches!(
        bad(|o| o.pixel_aspect = -1.0),
        CameraError::NotPositive { .. }
    ));
    assert!(matches!(
        bad(|o| o.frame_aspect = Some(f32::NAN)),
        CameraError::NotPositive { .. }
    ));
    assert!(matches!(
        bad(|o| o.projection = Projection::Perspective { fov_deg: 180.0 }),
        CameraError::BadFov(_)
    ));
    assert!(matches!(
        bad(|o| o.far = o.near),
        CameraError::BadClipping { .. }
    ));
    assert!(matches!(
        bad(|o| o.near = 0.0),
        CameraError::BadClipping { .. }
    ));
    assert!(matches!(
        bad(|o| o.crop_window = CropWindow {
            xmin: 0.5,
            xmax: 0.4,
            ymin: 0.0,
            ymax: 1.0
        }),
        CameraError::BadCropWindow(_)
    ));
    assert!(matches!(
        bad(|o| o.screen_window = Some(ScreenWindow {
            left: 1.0,
            right: 1.0,
            bottom: -1.0,
            top: 1.0
        })),
        CameraError::BadScreenWindow(_)
    ));
    let msg = bad(|o| o.projection = Projection::Perspective { fov_deg: 0.0 }).to_string();
    assert!(msg.contains("fov 0"), "{msg}");
}

#[test]
fn points_behind_the_eye_are_finite_and_outside() {
    let c = cam(|o| o.projection = Projection::perspective());
    let vv = c.view_volume(0.0, 0.0);
    for p in [
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(1.0, -1.0, -5.0),
        Vec3::new(3.0, 2.0, 0.0),
    ] {
        let q = c.to_pixel(p);
        assert!(q.is_finite(), "{q}");
        assert!(!vv.contains(q));
    }
}

#[test]
fn pixel_bound_contains_the_image_of_every_point_of_the_box() {
    let persp = cam(|o| {
        o.projection = Projection::Perspective { fov_deg: 70.0 };
        o.near = 0.1;
        o.far = 1000.0;
    });
    let ortho = cam(|o| {
        o.near = 0.1;
        o.far = 1000.0;
    });
    let boxes = [
        (Vec3::new(-1.0, -2.0, 1.0), Vec3::new(3.0, 0.5, 2.0)),
        (Vec3::new(-50.0, 10.0, 5.0), Vec3::new(-40.0, 30.0, 900.0)),
        (Vec3::new(0.2, 0.2, 0.05), Vec3::new(0.3, 0.3, 0.5)),
    ];
    for c in [&persp, &ortho] {
        for (lo, hi) in boxes {
            let b = geom::Aabb::new(lo, hi);
            let pb = c.pixel_bound(&b);
            assert!(pb.is_finite());
            let n = 12;
            for i in 0..=n {
                for j in 0..=n {
                    for k in 0..=n {
                        let t = Vec3::new(i as f32, j as f32, k as f32) / n as f32;
                        let p = lo + (hi - lo) * t;
                        let q = c.to_pixel(p);
                        // Points nearer than the near plane are clipped: only their
                        // depth (below 0) must be inside.
                        if p.z < 0.1 {
                            assert!(q.z < 0.0 && q.z >= pb.min.z, "{p} -> {q}, {pb:?}");
                            continue;
                        }
                        assert!(pb.contains(q), "{p} -> {} not in {pb:?}", c.to_pixel(p));
                    }
                }
            }
        }
    }
    // Through the eye plane: projected from the part beyond the near plane, so finite.
    let b = geom::Aabb::new(Vec3::new(-1.0, -1.0, -1.0), Vec3::new(1.0, 1.0, 1.0));
    let pb = persp.pixel_bound(&b);
    assert!(pb.is_finite() && pb.min.z < 0.0 && pb.max.z > 0.0, "{pb:?}");
    assert!(ortho.pixel_bound(&b).is_finite());
    // Entirely behind the camera, or between the eye and the near plane: nothing visible.
    for (lo, hi) in [
        (
            Vec3::new(-20.0, -20.0, -120.0),
            Vec3::new(20.0, 20.0, -80.0),
        ),
        (Vec3::new(-1.0, -1.0, 0.01), Vec3::new(1.0, 1.0, 0.09)),
    ] {
        let pb = persp.pixel_bound(&geom::Aabb::new(lo, hi));
        assert!(pb.max.z < 0.0, "{lo} {hi}: {pb:?}");
    }
}
