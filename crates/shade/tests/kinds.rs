//! The displacement, volume and imager shaders against the spec's formulas: bumpy's
//! displaced points and normals, fog's exponential and depthcue's linear blends, and the
//! background imager's compositing.

mod common;

use std::sync::Arc;

use common::{Warnings, close, floats, shader};
use glam::{DMat4, Vec3};
use rib::Value;
use shade::bumpy::Bumpy;
use shade::imager::Background;
use shade::volume::{DepthCue, Fog};
use shade::{
    DisplacementBuffer, DisplacementInput, DisplacementShader, ImagerShader, OutputBuffer,
    ShaderLibrary, ShadingBatch, StDerivatives, Texture, VolumeInput, VolumeShader,
};

fn constant_map(v: f32) -> Arc<Texture> {
    Arc::new(Texture::from_rgb(1, 1, vec![v; 3]).unwrap())
}

fn bumpy(amplitude: f32, texture: Option<Arc<Texture>>) -> Bumpy {
    Bumpy {
        amplitude,
        texturename: "m".into(),
        texture,
    }
}

fn displace(
    shader: &dyn DisplacementShader,
    b: &ShadingBatch,
    st: Option<StDerivatives<'_>>,
) -> DisplacementBuffer {
    let mut out = DisplacementBuffer::new(b.len());
    let input = DisplacementInput {
        shading: b.input(&[]),
        st,
    };
    shade::displace(shader, &input, &mut out.output()).unwrap();
    out
}

/// Points on a sphere of radius 2 about the origin, with their parametric derivatives
/// (u = longitude, v = latitude) and outward normals of various lengths.
fn sphere_points() -> ShadingBatch {
    let n = 12;
    let mut b = ShadingBatch::new(n);
    for k in 0..n {
        let phi = 0.3 + k as f32 * 0.5;
        let theta = -1.2 + k as f32 * 0.2;
        let dir = Vec3::new(
            theta.cos() * phi.cos(),
            theta.cos() * phi.sin(),
            theta.sin(),
        );
        b.set_position(k, (2.0 * dir + Vec3::new(0.0, 0.0, 6.0)).to_array());
        b.set_normal(k, (dir * (0.5 + k as f32)).to_array());
        let dpdu = 2.0 * Vec3::new(-theta.cos() * phi.sin(), theta.cos() * phi.cos(), 0.0);
        let dpdv = 2.0
            * Vec3::new(
                -theta.sin() * phi.cos(),
                -theta.sin() * phi.sin(),
                theta.cos(),
            );
        for c in 0..3 {
            b.dpdu[c][k] = dpdu[c];
            b.dpdv[c][k] = dpdv[c];
        }
        b.s[k] = k as f32 / n as f32;
        b.t[k] = 0.5;
    }
    b
}

#[test]
fn bumpy_with_a_constant_texture_moves_p_by_amplitude_along_n_exactly() {
    let b = sphere_points();
    let out = displace(&bumpy(0.3, Some(constant_map(1.0))), &b, None);
    for k in 0..b.len() {
        let p = Vec3::from(out.p_at(k));
        let n0 = Vec3::new(b.n[0][k], b.n[1][k], b.n[2][k]).normalize();
        let p0 = Vec3::new(b.p[0][k], b.p[1][k], b.p[2][k]);
        assert!((p - (p0 + 0.3 * n0)).length() < 1e-6, "point {k}: {p}");
        // The offset sphere (radius 2.3) has the same normals, unit length, outward.
        let n = Vec3::from(out.n_at(k));
        assert!((n - n0).length() < 1e-5, "point {k}: {n} vs {n0}");
        assert!(((p - Vec3::new(0.0, 0.0, 6.0)).length() - 2.3).abs() < 1e-5);
    }
    // A constant 0.5 moves by half the amplitude.
    let half = displace(&bumpy(0.3, Some(constant_map(0.5))), &b, None);
    let p0 = Vec3::new(b.p[0][0], b.p[1][0], b.p[2][0]);
    let n0 = Vec3::new(b.n[0][0], b.n[1][0], b.n[2][0]).normalize();
    assert!((Vec3::from(half.p_at(0)) - (p0 + 0.15 * n0)).length() < 1e-6);
}

/// A 16-texel ramp in s: texel i holds (i + ½)/16, so the map reads `s` itself between the
/// first and last texel centres.
fn ramp() -> Arc<Texture> {
    let rgb = (0..16).flat_map(|i| [(i as f32 + 0.5) / 16.0; 3]).collect();
    Arc::new(Texture::from_rgb(16, 1, rgb).unwrap())
}

#[test]
fn bumpy_tilts_the_normal_by_the_texture_slope() {
    // The plane z = 1 seen head on (N = (0, 0, −1), towards the eye), dPdu = x, dPdv = y,
    // displaced by a·s with s = u: the surface z = 1 − a·u, normal ∝ (−a, 0, −1).
    let a = 0.5;
    let mut b = ShadingBatch::new(3);
    for (k, u) in [0.3f32, 0.5, 0.7].into_iter().enumerate() {
        b.set_position(k, [u, 0.2, 1.0]);
        b.u[k] = u;
        b.s[k] = u;
        b.t[k] = 0.5;
    }
    let out = displace(&bumpy(a, Some(ramp())), &b, None);
    let want = Vec3::new(-a, 0.0, -1.0).normalize();
    for k in 0..3 {
        let n = Vec3::from(out.n_at(k));
        assert!((n - want).length() < 1e-5, "point {k}: {n} vs {want}");
        let p = Vec3::from(out.p_at(k));
        assert!((p.z - (1.0 - a * b.u[k])).abs() < 1e-5, "point {k}: {p}");
    }
    // With TextureCoordinates making s = 2u, the slope in u doubles.
    let two = vec![2.0; 3];
    let zero = vec![0.0; 3];
    let one = vec![1.0; 3];
    let st = StDerivatives {
        dsdu: &two,
        dtdu: &zero,
        dsdv: &zero,
        dtdv: &one,
    };
    let out = displace(&bumpy(a, Some(ramp())), &b, Some(st));
    let want = Vec3::new(-2.0 * a, 0.0, -1.0).normalize();
    assert!((Vec3::from(out.n_at(1)) - want).length() < 1e-5);
    // The other orientation (N along +z, the side dPdu × dPdv is on): P moves to
    // z = 1 + a·u, whose normal on that side is ∝ (−a, 0, 1).
    let mut flipped = b.clone();
    for k in 0..3 {
        flipped.set_normal(k, [0.0, 0.0, 1.0]);
    }
    let out = displace(&bumpy(a, Some(ramp())), &flipped, None);
    let want = Vec3::new(-a, 0.0, 1.0).normalize();
    assert!((Vec3::from(out.n_at(1)) - want).length() < 1e-5);
}

#[test]
fn bumpy_without_a_texture_passes_p_and_n_through() {
    let b = sphere_points();
    let out = displace(&bumpy(0.3, None), &b, None);
    assert_eq!(out.p, b.p);
    assert_eq!(out.n, b.n);
    assert_eq!(bumpy(0.3, None).max_displacement(), Some(0.0));
    // With a map the bound is displacementbound's to give.
    assert_eq!(bumpy(-0.3, Some(ramp())).max_displacement(), None);
}

#[test]
fn a_broken_displacement_batch_is_an_error_not_a_panic() {
    let mut b = sphere_points();
    b.t.pop();
    let mut out = DisplacementBuffer::new(b.len());
    let input = DisplacementInput {
        shading: b.input(&[]),
        st: None,
    };
    let shader = bumpy(1.0, Some(constant_map(1.0)));
    assert!(shade::displace(&shader, &input, &mut out.output()).is_err());
    shader.displace(&input, &mut out.output());
    assert_eq!(out, DisplacementBuffer::new(b.len()));
    let good = sphere_points();
    let short = [0.0; 2];
    let input = DisplacementInput {
        shading: good.input(&[]),
        st: Some(StDerivatives {
            dsdu: &short,
            dtdu: &short,
            dsdv: &short,
            dtdv: &short,
        }),
    };
    assert!(shade::displace(&shader, &input, &mut out.output()).is_err());
}

#[test]
fn bumpy_through_the_library_reads_its_texture() {
    let dir = tempfile::tempdir().unwrap();
    let file = std::fs::File::create(dir.path().join("bumps.tif")).unwrap();
    tiff::encoder::TiffEncoder::new(file)
        .unwrap()
        .write_image::<tiff::encoder::colortype::Gray8>(1, 1, &[255])
        .unwrap();
    let lib = ShaderLibrary::new(shade::TextureSearch::new(Some(dir.path()), None));
    let mut w = Warnings::default();
    let s = shader(
        "bumpy",
        &[
            ("amplitude", Value::Float(0.25)),
            ("texturename", Value::String("bumps".into())),
        ],
        DMat4::IDENTITY,
    );
    let d = lib.displacement(Some(&s), &mut w.sink()).unwrap();
    assert!(w.0.is_empty(), "{:?}", w.0);
    let b = ShadingBatch::new(1); // P (0, 0, 1), N (0, 0, −1)
    let out = displace(d.as_ref(), &b, None);
    assert!(close(out.p_at(0), [0.0, 0.0, 0.75]));
}

/// Points on the view axis at the given distances, Ci = (1, 0.5, 0), Oi = 0.5.
fn along_view(z: &[f32]) -> (ShadingBatch, OutputBuffer) {
    let mut b = ShadingBatch::new(z.len());
    let mut io = OutputBuffer::new(z.len());
    for (k, z) in z.iter().enumerate() {
        b.set_position(k, [0.0, 0.0, *z]);
        for (c, v) in [1.0, 0.5, 0.0].into_iter().enumerate() {
            io.ci[c][k] = v;
            io.oi[c][k] = 0.5;
        }
    }
    (b, io)
}

fn run_volume(v: &dyn VolumeShader, b: &ShadingBatch, io: &mut OutputBuffer, clipping: [f32; 2]) {
    let input = VolumeInput {
        p: b.input(&[]).p,
        i: b.input(&[]).i,
        clipping,
    };
    shade::attenuate(v, &input, &mut io.output()).unwrap();
}

#[test]
fn fog_at_distance_d_blends_by_one_minus_exp_of_minus_d_over_distance() {
    let fog = Fog {
        distance: 2.0,
        background: Vec3::new(0.0, 0.0, 1.0),
    };
    let z = [0.0, 1.0, 2.0, 6.0, 1e6];
    let (b, mut io) = along_view(&z);
    run_volume(&fog, &b, &mut io, [0.1, 100.0]);
    for (k, z) in z.iter().enumerate() {
        let d = 1.0 - (-z / 2.0f32).exp();
        let want = [1.0 - d, 0.5 * (1.0 - d), d];
        assert!(
            close(io.ci_at(k), want),
            "{z}: {:?} vs {want:?}",
            io.ci_at(k)
        );
        let oi = 0.5 * (1.0 - d) + d;
        assert!(close(io.oi_at(k), [oi; 3]), "{z}: {:?}", io.oi_at(k));
    }
    // At the fog distance itself, 1 − 1/e of the colour is the background's.
    assert!((io.ci_at(2)[2] - (1.0 - (-1.0f32).exp())).abs() < 1e-6);
}

#[test]
fn depthcue_is_clear_before_mindistance_and_background_after_maxdistance() {
    let cue = DepthCue {
        mindistance: 0.2,
        maxdistance: 0.6,
        background: Vec3::new(0.0, 0.0, 1.0),
    };
    // Clipping 1 .. 11: depth(P) = (z − 1)/10 → 0, 0.2, 0.4, 0.6, 1 at these z.
    let z = [1.0, 3.0, 5.0, 7.0, 11.0];
    let (b, mut io) = along_view(&z);
    run_volume(&cue, &b, &mut io, [1.0, 11.0]);
    for (k, d) in [0.0, 0.0, 0.5, 1.0, 1.0].into_iter().enumerate() {
        let want = [1.0 - d, 0.5 * (1.0 - d), d];
        assert!(
            close(io.ci_at(k), want),
            "z {}: {:?} vs {want:?}",
            z[k],
            io.ci_at(k)
        );
        assert!(close(io.oi_at(k), [0.5 + 0.5 * d; 3]));
    }
    // The default clipping (ε to ∞) puts every point at depth 0: unchanged.
    let (b, mut io) = along_view(&[5.0]);
    let before = io.clone();
    run_volume(&DepthCue::default(), &b, &mut io, [1e-10, f32::INFINITY]);
    assert_eq!(io, before);
}

#[test]
fn the_library_builds_volumes_with_the_spec_defaults() {
    let lib = ShaderLibrary::default();
    let mut w = Warnings::default();
    let fog = lib
        .volume(Some(&shader("fog", &[], DMat4::IDENTITY)), &mut w.sink())
        .unwrap();
    // Defaults: distance 1, background black. At z = 1, d = 1 − 1/e.
    let (b, mut io) = along_view(&[1.0]);
    run_volume(fog.as_ref(), &b, &mut io, [0.1, 10.0]);
    let keep = (-1.0f32).exp();
    assert!(
        close(io.ci_at(0), [keep, 0.5 * keep, 0.0]),
        "{:?}",
        io.ci_at(0)
    );
    let cue = shader(
        "depthcue",
        &[
            ("maxdistance", Value::Float(0.5)),
            ("background", floats(&[1.0, 1.0, 1.0])),
        ],
        DMat4::IDENTITY,
    );
    let cue = lib.volume(Some(&cue), &mut w.sink()).unwrap();
    // mindistance 0: depth 0.25 of 0.5 is halfway.
    let (b, mut io) = along_view(&[3.0]);
    run_volume(cue.as_ref(), &b, &mut io, [1.0, 9.0]);
    assert!(close(io.ci_at(0), [1.0, 0.75, 0.5]), "{:?}", io.ci_at(0));
    assert!(w.0.is_empty(), "{:?}", w.0);
}

#[test]
fn background_composites_under_an_alpha_of_a_quarter() {
    let bg = Background {
        background: Vec3::new(0.2, 0.4, 1.0),
    };
    // 2 × 2 image plus a partial row of one pixel; premultiplied colours.
    let mut image = vec![
        [0.2, 0.1, 0.0, 0.25],
        [0.0, 0.0, 0.0, 0.0],
        [0.5, 0.5, 0.5, 1.0],
        [0.1, 0.1, 0.1, 0.25],
        [0.0, 0.25, 0.0, 0.25],
    ];
    shade::apply_rgba(&bg, &mut image, 2);
    // Ci += (1 − 0.25) · background; alpha = 1.
    let want = [
        [0.2 + 0.15, 0.1 + 0.3, 0.75, 1.0],
        [0.2, 0.4, 1.0, 1.0],
        [0.5, 0.5, 0.5, 1.0],
        [0.1 + 0.15, 0.1 + 0.3, 0.1 + 0.75, 1.0],
        [0.15, 0.25 + 0.3, 0.75, 1.0],
    ];
    for (got, want) in image.iter().zip(&want) {
        assert!(
            got.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-6),
            "{got:?} vs {want:?}"
        );
    }
    // Width 0 changes nothing.
    let mut one = vec![[0.0; 4]];
    shade::apply_rgba(&bg, &mut one, 0);
    assert_eq!(one, vec![[0.0; 4]]);
}

/// Records the raster positions it is shown.
#[derive(Debug, Default)]
struct Where(std::sync::Mutex<Vec<(f32, f32)>>);

impl ImagerShader for Where {
    fn name(&self) -> &str {
        "where"
    }

    fn image(&self, px: &mut shade::ImagerPixels<'_>) {
        let mut seen = self.0.lock().unwrap();
        for k in 0..px.len() {
            seen.push((px.x[k], px.y[k]));
        }
    }
}

#[test]
fn imagers_see_rows_with_pixel_centre_positions() {
    let w = Where::default();
    let mut image = vec![[0.0; 4]; 5];
    shade::apply_rgba(&w, &mut image, 2);
    let seen = w.0.into_inner().unwrap();
    assert_eq!(
        seen,
        [(0.5, 0.5), (1.5, 0.5), (0.5, 1.5), (1.5, 1.5), (0.5, 2.5)]
    );
}

#[test]
fn the_library_builds_the_background_imager_with_its_default_white() {
    let lib = ShaderLibrary::default();
    let mut w = Warnings::default();
    let bg = lib
        .imager(
            Some(&shader("background", &[], DMat4::IDENTITY)),
            &mut w.sink(),
        )
        .unwrap();
    let mut image = vec![[0.0, 0.0, 0.0, 0.0]];
    shade::apply_rgba(bg.as_ref(), &mut image, 1);
    assert_eq!(image, vec![[1.0; 4]]);
    assert!(w.0.is_empty());
}

#[test]
fn the_background_imager_takes_bmrts_bgcolor_too() {
    let lib = ShaderLibrary::default();
    let mut w = Warnings::default();
    let bg = lib
        .imager(
            Some(&shader(
                "background",
                &[("color bgcolor", floats(&[0.0, 0.0, 1.0]))],
                DMat4::IDENTITY,
            )),
            &mut w.sink(),
        )
        .unwrap();
    let mut image = vec![[0.0, 0.0, 0.0, 0.0], [0.5, 0.0, 0.0, 0.5]];
    shade::apply_rgba(bg.as_ref(), &mut image, 2);
    assert_eq!(image, vec![[0.0, 0.0, 1.0, 1.0], [0.5, 0.0, 0.5, 1.0]]);
    assert!(w.0.is_empty(), "{:?}", w.0);
}
