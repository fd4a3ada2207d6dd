//! The standard shaders added for issue 4 — metal, shinymetal, paintedplastic and
//! spotlight — against hand-computed values of RISpec 3.2 Appendix A's formulas, and
//! matte's Kd·cos θ over a spread of sampled normals.

mod common;

use std::sync::Arc;

use common::{Warnings, close, distant, floats, light, run, shader};
use glam::{DMat4, DVec3, Mat3, Vec3};
use rib::Value;
use shade::metal::{Metal, ShinyMetal};
use shade::paintedplastic::PaintedPlastic;
use shade::spotlight::smoothstep;
use shade::standard::Plastic;
use shade::{LightShader, ShaderLibrary, ShadingBatch, SurfaceShader, Texture};

const SQRT3_2: f32 = 0.866_025_4;

fn one_point(cs: [f32; 3]) -> ShadingBatch {
    let mut b = ShadingBatch::new(1);
    b.set_position(0, [0.0, 0.0, 5.0]);
    b.set_normal(0, [0.0, 0.0, -1.0]);
    for (c, v) in b.cs.iter_mut().zip(cs) {
        c[0] = v;
    }
    b
}

fn built(
    lib: &ShaderLibrary,
    s: &ri::Shader,
    l: &[Arc<ri::Light>],
) -> (Arc<dyn SurfaceShader>, Vec<Arc<dyn LightShader>>) {
    let mut w = Warnings::default();
    let s = lib.surface(Some(s), &mut w.sink());
    let l = lib.lights(l, &mut w.sink());
    assert!(w.0.is_empty(), "{:?}", w.0);
    (s, l)
}

#[test]
fn matte_under_one_distant_light_is_kd_cos_theta_at_every_sampled_normal() {
    let lib = ShaderLibrary::default();
    let matte = shader("matte", &[("Kd", Value::Float(0.7))], DMat4::IDENTITY);
    // Light travelling along +z: L = (0, 0, −1) towards the eye side.
    let (s, l) = built(&lib, &matte, &[distant([0.0, 0.0, -1.0], 1.0)]);
    let n = 64;
    let mut b = ShadingBatch::new(n);
    let mut cos = Vec::new();
    for k in 0..n {
        // Normals spread over the hemisphere facing the eye, with various lengths.
        let theta = (k as f32 + 0.5) / n as f32 * std::f32::consts::FRAC_PI_2;
        let phi = k as f32 * 2.399_963;
        let dir = Vec3::new(
            theta.sin() * phi.cos(),
            theta.sin() * phi.sin(),
            -theta.cos(),
        );
        b.set_position(k, [0.0, 0.0, 4.0]);
        b.set_normal(k, (dir * (1.0 + k as f32 * 0.1)).to_array());
        cos.push(theta.cos());
    }
    let out = run(s.as_ref(), &b, &l);
    for (k, c) in cos.iter().enumerate() {
        let ci = out.ci_at(k);
        assert!(
            (ci[0] - 0.7 * c).abs() < 1e-5,
            "point {k}: {ci:?} vs {}",
            0.7 * c
        );
    }
}

#[test]
fn metal_peaks_where_specular_puts_it_and_follows_the_power_off_it() {
    let lib = ShaderLibrary::default();
    let metal = shader(
        "metal",
        &[("Ks", Value::Float(0.8)), ("Ka", Value::Float(0.5))],
        DMat4::IDENTITY,
    );
    let amb = light(
        "ambientlight",
        &[("intensity", Value::Float(0.2))],
        DMat4::IDENTITY,
    );
    // Light from the eye: H = N, specular = 1. Ci = Cs · (0.5 · 0.2 + 0.8 · 1).
    let (s, l) = built(&lib, &metal, &[distant([0.0, 0.0, -1.0], 1.0), amb.clone()]);
    let out = run(s.as_ref(), &one_point([1.0, 0.5, 0.0]), &l);
    assert!(close(out.ci_at(0), [0.9, 0.45, 0.0]), "{:?}", out.ci_at(0));
    // At 60°: N · H = cos 30°, (√3/2)^10 = 243/1024; no diffuse term at all.
    let (s, l) = built(&lib, &metal, &[distant([SQRT3_2, 0.0, -0.5], 1.0), amb]);
    let out = run(s.as_ref(), &one_point([1.0; 3]), &l);
    let want = 0.5 * 0.2 + 0.8 * 243.0 / 1024.0;
    assert!(
        close(out.ci_at(0), [want; 3]),
        "{:?} vs {want}",
        out.ci_at(0)
    );
}

/// A latitude-longitude map whose upper half (directions with z > 0) is `up` and lower
/// half `down`.
fn two_tone(up: [f32; 3], down: [f32; 3]) -> Arc<Texture> {
    let rgb = [up, up, down, down].iter().flatten().copied().collect();
    Arc::new(Texture::from_rgb(1, 4, rgb).unwrap())
}

#[test]
fn shinymetal_adds_kr_times_the_environment_of_the_reflection() {
    let metal = Metal {
        ka: 0.0,
        ks: 0.0,
        roughness: 0.1,
    };
    let shiny = |camera_to_world| ShinyMetal {
        metal,
        kr: 0.5,
        texturename: "env".into(),
        environment: Some(two_tone([1.0, 0.0, 0.0], [0.0, 0.0, 1.0])),
        camera_to_world,
    };
    // Seen along I = (0, 0, 1), the normal (0, 0, −1) mirrors the view back, D = −z, and
    // (0, 1, −1)/√2 mirrors it straight up the screen, D = I − 2(I·N)N = (0, 1, 0).
    let mut b = ShadingBatch::new(2);
    b.set_normal(0, [0.0, 0.0, -1.0]);
    b.set_normal(1, [0.0, 1.0, -1.0]);
    for k in 0..2 {
        b.set_position(k, [0.0, 0.0, 5.0]);
    }
    let d1 = shade::metal::reflect(Vec3::Z, Vec3::new(0.0, 1.0, -1.0).normalize());
    assert!((d1 - Vec3::new(0.0, 1.0, 0.0)).length() < 1e-6, "{d1}");
    // World is camera space turned 45° about x: −z goes to (0, ½√2, −½√2), below the
    // horizon (blue), and +y to (0, ½√2, ½√2), above it (red). Ci = Os · Cs · Kr · env.
    let quarter = std::f32::consts::FRAC_PI_4;
    let out = run(&shiny(Mat3::from_rotation_x(quarter)), &b, &[]);
    assert!(close(out.ci_at(0), [0.0, 0.0, 0.5]), "{:?}", out.ci_at(0));
    assert!(close(out.ci_at(1), [0.5, 0.0, 0.0]), "{:?}", out.ci_at(1));
    // Turned 135° instead, −z points above the horizon: red.
    let out = run(&shiny(Mat3::from_rotation_x(3.0 * quarter)), &b, &[]);
    assert!(close(out.ci_at(0), [0.5, 0.0, 0.0]), "{:?}", out.ci_at(0));
}

#[test]
fn shinymetal_without_an_environment_is_metal() {
    let lib = ShaderLibrary::default();
    let params = [("Ks", Value::Float(0.6)), ("roughness", Value::Float(0.2))];
    let shiny = shader("shinymetal", &params, DMat4::IDENTITY);
    let metal = shader("metal", &params, DMat4::IDENTITY);
    let lights = [distant([SQRT3_2, 0.0, -0.5], 1.0)];
    let (s, l) = built(&lib, &shiny, &lights);
    let (m, _) = built(&lib, &metal, &lights);
    let b = one_point([1.0, 0.5, 0.25]);
    let a = run(s.as_ref(), &b, &l);
    assert_eq!(a, run(m.as_ref(), &b, &l));
    assert!(a.ci_at(0)[0] > 0.0);
}

#[test]
fn the_library_gives_shinymetal_the_render_camera() {
    let dir = tempfile::tempdir().unwrap();
    // A grey 1 × 2 TIFF: the upper half (+z) white, the lower black.
    let path = dir.path().join("sky.tif");
    let file = std::fs::File::create(&path).unwrap();
    tiff::encoder::TiffEncoder::new(file)
        .unwrap()
        .write_image::<tiff::encoder::colortype::Gray8>(1, 2, &[255, 0])
        .unwrap();
    let shiny = shader(
        "shinymetal",
        &[
            ("texturename", Value::String("sky".into())),
            ("Ka", Value::Float(0.0)),
            ("Ks", Value::Float(0.0)),
        ],
        DMat4::IDENTITY,
    );
    // A point facing the eye mirrors the view back at it: D = camera −z. World → camera
    // turns by −θ about x, so camera → world turns D by θ, to latitude θ − 90°: at θ = 45°
    // the middle of the black row, at θ = 135° the middle of the white one.
    let b = one_point([1.0; 3]);
    for (degrees, want) in [(45.0f64, 0.0), (135.0, 1.0)] {
        let lib = ShaderLibrary::new(shade::TextureSearch::new(Some(dir.path()), None))
            .with_world_to_camera(DMat4::from_rotation_x(-degrees.to_radians()));
        let (s, _) = built(&lib, &shiny, &[]);
        let out = run(s.as_ref(), &b, &[]);
        assert!(
            close(out.ci_at(0), [want; 3]),
            "{degrees}°: {:?}",
            out.ci_at(0)
        );
    }
}

#[test]
fn paintedplastic_multiplies_cs_by_the_texture_at_s_t() {
    let plastic = Plastic::default();
    // 2 × 1 map: left half (s < ½) (1, 0.5, 0), right half (0, 0, 1).
    let map = Texture::from_rgb(2, 1, vec![1.0, 0.5, 0.0, 0.0, 0.0, 1.0]).unwrap();
    let painted = PaintedPlastic {
        plastic,
        texturename: "m".into(),
        texture: Some(Arc::new(map)),
    };
    let lib = ShaderLibrary::default();
    let l = lib.lights(&[distant([0.0, 0.0, -1.0], 1.0)], &mut |m| panic!("{m}"));
    let mut b = ShadingBatch::new(2);
    for k in 0..2 {
        b.set_position(k, [0.0, 0.0, 5.0]);
        b.s[k] = 0.25 + 0.5 * k as f32; // the two pixel centres
        for c in 0..3 {
            b.cs[c][k] = 0.8;
        }
    }
    let out = run(&painted, &b, &l);
    // Ci = Cs · T · (Kd · 1) + Ks · 1 = 0.8 · T · 0.5 + 0.5.
    assert!(close(out.ci_at(0), [0.9, 0.7, 0.5]), "{:?}", out.ci_at(0));
    assert!(close(out.ci_at(1), [0.5, 0.5, 0.9]), "{:?}", out.ci_at(1));
    // A footprint as wide as the map averages it: (0.5, 0.25, 0.5) → 0.8 · T · 0.5 + 0.5.
    let mut wide = b.clone();
    wide.du = vec![1.0; 2];
    wide.dv = vec![1.0; 2];
    let out = run(&painted, &wide, &l);
    for k in 0..2 {
        assert!(close(out.ci_at(k), [0.7, 0.6, 0.7]), "{:?}", out.ci_at(k));
    }
    // Without a texture it is plastic exactly.
    let bare = PaintedPlastic {
        texture: None,
        ..painted
    };
    assert_eq!(run(&bare, &b, &l), run(&plastic, &b, &l));
}

#[test]
fn paintedplastic_with_a_missing_texture_is_black_but_for_the_highlight() {
    let dir = tempfile::tempdir().unwrap();
    let lib = ShaderLibrary::new(shade::TextureSearch::new(Some(dir.path()), None));
    let mut w = Warnings::default();
    let painted = shader(
        "paintedplastic",
        &[("texturename", Value::String("gone".into()))],
        DMat4::IDENTITY,
    );
    let s = lib.surface(Some(&painted), &mut w.sink());
    let l = lib.lights(&[distant([0.0, 0.0, -1.0], 1.0)], &mut w.sink());
    assert_eq!(w.0.len(), 1, "{:?}", w.0);
    assert!(w.0[0].contains("gone") && w.0[0].contains("black"));
    // Ci = Cs · 0 · (…) + Ks · specular = 0.5.
    let out = run(s.as_ref(), &one_point([1.0; 3]), &l);
    assert!(close(out.ci_at(0), [0.5; 3]), "{:?}", out.ci_at(0));
}

/// A spotlight at the origin pointing along +z with the spec's default angles (30°, 5°)
/// and the given beam distribution.
fn spot(lib: &ShaderLibrary, params: &[(&str, Value)], to_camera: DMat4) -> Arc<dyn LightShader> {
    let l = lib.lights(&[light("spotlight", params, to_camera)], &mut |m| {
        panic!("{m}")
    });
    l[0].clone()
}

/// `Cl` (red channel) and `L` at points `2 · (sin θ, 0, cos θ)` for each θ in degrees.
fn spot_at(light: &Arc<dyn LightShader>, degrees: &[f32], dist: f32) -> Vec<(f32, Vec3)> {
    let p: Vec<Vec3> = degrees
        .iter()
        .map(|d| dist * Vec3::new(d.to_radians().sin(), 0.0, d.to_radians().cos()))
        .collect();
    let (x, y, z): (Vec<f32>, Vec<f32>, Vec<f32>) = (
        p.iter().map(|v| v.x).collect(),
        p.iter().map(|v| v.y).collect(),
        p.iter().map(|v| v.z).collect(),
    );
    let n = p.len();
    let mut l = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    let mut cl = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    {
        let [lx, ly, lz] = &mut l;
        let [r, g, b] = &mut cl;
        light.illuminate(
            shade::LightInput { ps: [&x, &y, &z] },
            shade::LightOut {
                l: [lx, ly, lz],
                cl: [r, g, b],
            },
        );
    }
    (0..n)
        .map(|k| (cl[0][k], Vec3::new(l[0][k], l[1][k], l[2][k])))
        .collect()
}

#[test]
fn the_spotlight_cone_edge_falls_where_the_angles_say() {
    let lib = ShaderLibrary::default();
    let s = spot(&lib, &[], DMat4::IDENTITY);
    assert_eq!(s.emission(), shade::Emission::Positional);
    let degrees = [
        0.0, 10.0, 24.9, 25.0, 26.0, 27.5, 29.0, 29.99, 30.01, 45.0, 120.0,
    ];
    let got = spot_at(&s, &degrees, 2.0);
    let (cos_out, cos_in) = (30f32.to_radians().cos(), 25f32.to_radians().cos());
    for (deg, (cl, l)) in degrees.iter().zip(&got) {
        let c = deg.to_radians().cos();
        // L points back at the light.
        let p = 2.0 * Vec3::new(deg.to_radians().sin(), 0.0, c);
        assert!((*l + p).length() < 1e-5, "{deg}: L {l}");
        let full = c * c / 4.0; // cos^2 θ / d², d = 2
        if *deg <= 25.0 {
            assert!((cl - full).abs() < 1e-6, "{deg}°: {cl} vs full {full}");
        } else if *deg > 30.0 {
            assert_eq!(*cl, 0.0, "{deg}°");
        } else {
            let t = (c - cos_out) / (cos_in - cos_out);
            let want = full * t * t * (3.0 - 2.0 * t);
            assert!((cl - want).abs() < 1e-6, "{deg}°: {cl} vs {want}");
            assert!(*cl > 0.0 && *cl < full, "{deg}°");
        }
    }
    // Halfway in cosine between the edges, smoothstep is exactly ½.
    let mid = ((cos_out + cos_in) / 2.0).acos().to_degrees();
    let (cl, _) = spot_at(&s, &[mid], 1.0)[0];
    assert!(
        (cl - 0.5 * (cos_out + cos_in).powi(2) / 4.0).abs() < 1e-5,
        "{cl}"
    );
    assert_eq!(smoothstep(cos_out, cos_in, (cos_out + cos_in) / 2.0), 0.5);
    // Inside the falloff the light weakens monotonically towards the edge.
    let falloff = spot_at(&s, &[25.0, 26.0, 27.0, 28.0, 29.0, 30.0], 2.0);
    assert!(falloff.windows(2).all(|w| w[1].0 < w[0].0), "{falloff:?}");
}

#[test]
fn the_spotlight_beam_falls_as_cos_to_the_beamdistribution() {
    let lib = ShaderLibrary::default();
    let params = [
        ("coneangle", Value::Float(80f32.to_radians())),
        ("conedeltaangle", Value::Float(0.0)),
        ("beamdistribution", Value::Float(3.0)),
        ("intensity", Value::Float(4.0)),
        ("lightcolor", floats(&[1.0, 0.5, 0.25])),
    ];
    let s = spot(&lib, &params, DMat4::IDENTITY);
    // 4 · cos³ 60° / 1² = 0.5; and 4 · cos³ 0 / 3² = 4/9.
    let got = spot_at(&s, &[60.0, 0.0], 1.0);
    assert!((got[0].0 - 0.5).abs() < 1e-6, "{}", got[0].0);
    let far = spot_at(&s, &[0.0], 3.0);
    assert!((far[0].0 - 4.0 / 9.0).abs() < 1e-6, "{}", far[0].0);
}

#[test]
fn the_spotlight_moves_with_its_shader_space_and_lights_matte() {
    let lib = ShaderLibrary::default();
    // Shader space moved to (1, 2, 3) and turned 180° about y: the beam points along −z,
    // back at the eye, from (1, 2, 3). A point at (1, 2, 1) facing it is on the axis, d = 2.
    let m = DMat4::from_translation(DVec3::new(1.0, 2.0, 3.0))
        * DMat4::from_rotation_y(std::f64::consts::PI);
    let spot = light(
        "spotlight",
        &[
            ("from", floats(&[0.0, 0.0, 0.0])),
            ("to", floats(&[0.0, 0.0, 1.0])),
        ],
        m,
    );
    let matte = shader("matte", &[], DMat4::IDENTITY);
    let (s, l) = built(&lib, &matte, &[spot]);
    let mut b = ShadingBatch::new(2);
    b.set_position(0, [1.0, 2.0, 1.0]);
    b.set_normal(0, [0.0, 0.0, 1.0]); // faces the light (and, via faceforward, the eye)
    b.ng[2][0] = -1.0;
    b.set_position(1, [1.0, 2.0, 5.0]); // behind the light: outside its cone
    let out = run(s.as_ref(), &b, &l);
    assert!(close(out.ci_at(0), [0.25; 3]), "{:?}", out.ci_at(0));
    assert_eq!(out.ci_at(1), [0.0; 3]);
}
