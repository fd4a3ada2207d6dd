//! The built-in surfaces against hand-computed values of RISpec 3.2 Appendix A's formulas.

mod common;

use std::sync::Arc;

use common::{Warnings, close, distant, floats, light, one_point, run, shader};
use glam::DMat4;
use rib::Value;
use shade::{LightShader, OutputBuffer, ShaderLibrary, ShadingBatch, SurfaceShader};

const SQRT3_2: f32 = 0.866_025_4;

/// A surface and lights built from the graphics state, and the warnings given.
type Built = (
    Arc<dyn SurfaceShader>,
    Vec<Arc<dyn LightShader>>,
    Vec<String>,
);

fn build(lib: &ShaderLibrary, surface: &ri::Shader, lights: &[Arc<ri::Light>]) -> Built {
    let mut w = Warnings::default();
    let s = lib.surface(Some(surface), &mut w.sink());
    let l = lib.lights(lights, &mut w.sink());
    (s, l, w.0)
}

#[test]
fn matte_under_a_distant_light_at_sixty_degrees_is_kd_cos_theta() {
    let lib = ShaderLibrary::default();
    let matte = shader("matte", &[("Kd", Value::Float(0.8))], DMat4::IDENTITY);
    // L at 60° from N = (0, 0, −1): (sin 60°, 0, −cos 60°).
    let (s, l, w) = build(&lib, &matte, &[distant([SQRT3_2, 0.0, -0.5], 1.0)]);
    assert!(w.is_empty(), "{w:?}");
    let batch = one_point([1.0, 0.5, 0.25], [1.0; 3]);
    let out = run(s.as_ref(), &batch, &l);
    // Ci = Os · Cs · (Ka · 0 + 0.8 · cos 60°) = Cs · 0.4.
    assert!(close(out.ci_at(0), [0.4, 0.2, 0.1]), "{:?}", out.ci_at(0));
    assert_eq!(out.oi_at(0), [1.0; 3]);
}

#[test]
fn matte_adds_ambient_and_skips_lights_behind_the_surface() {
    let lib = ShaderLibrary::default();
    let matte = shader("matte", &[], DMat4::IDENTITY);
    let lights = [
        light(
            "ambientlight",
            &[("intensity", Value::Float(0.25))],
            DMat4::IDENTITY,
        ),
        distant([0.0, 0.0, -1.0], 0.5),
        // From behind: L · N < 0, outside the illuminance hemisphere.
        distant([0.0, 0.6, 0.8], 1.0),
    ];
    let (s, l, w) = build(&lib, &matte, &lights);
    assert!(w.is_empty(), "{w:?}");
    let out = run(s.as_ref(), &one_point([1.0; 3], [0.5; 3]), &l);
    // Ci = Os · Cs · (1 · 0.25 + 1 · 0.5 · 1) = 0.5 · 0.75.
    assert!(close(out.ci_at(0), [0.375; 3]), "{:?}", out.ci_at(0));
}

#[test]
fn faceforward_turns_a_normal_that_faces_away() {
    let lib = ShaderLibrary::default();
    let matte = shader("matte", &[], DMat4::IDENTITY);
    let (s, l, _) = build(&lib, &matte, &[distant([0.0, 0.0, -1.0], 1.0)]);
    // N and Ng both face away from the eye: faceforward flips N, the light counts fully.
    let mut away = one_point([1.0; 3], [1.0; 3]);
    away.set_normal(0, [0.0, 0.0, 2.0]);
    assert!(close(run(s.as_ref(), &away, &l).ci_at(0), [1.0; 3]));
    // N faces away but Ng faces the eye: no flip, N points away from the light: dark.
    let mut split = one_point([1.0; 3], [1.0; 3]);
    split.n[2][0] = 1.0;
    assert!(close(run(s.as_ref(), &split, &l).ci_at(0), [0.0; 3]));
    assert_eq!(
        shade::faceforward(glam::Vec3::Z, glam::Vec3::Z, glam::Vec3::Z),
        -glam::Vec3::Z
    );
}

#[test]
fn plastic_peaks_at_the_mirror_direction() {
    let lib = ShaderLibrary::default();
    let plastic = shader("plastic", &[], DMat4::IDENTITY);
    // Light from the eye: L = V = N, H = N, N · H = 1, specular = 1 for any roughness.
    let (s, l, w) = build(&lib, &plastic, &[distant([0.0, 0.0, -1.0], 1.0)]);
    assert!(w.is_empty(), "{w:?}");
    let out = run(s.as_ref(), &one_point([1.0, 0.0, 0.0], [1.0; 3]), &l);
    // Ci = Cs · (Ka · 0 + 0.5 · 1) + 1 · 0.5 · 1.
    assert!(close(out.ci_at(0), [1.0, 0.5, 0.5]), "{:?}", out.ci_at(0));
}

#[test]
fn plastic_off_the_peak_follows_cos_to_the_one_over_roughness() {
    let lib = ShaderLibrary::default();
    let plastic = shader(
        "plastic",
        &[("specularcolor", floats(&[1.0, 1.0, 0.0]))],
        DMat4::IDENTITY,
    );
    // L at 60° from N = V: H at 30°, N · H = √3/2, (√3/2)^(1/0.1) = (3/4)^5 = 243/1024.
    let (s, l, _) = build(&lib, &plastic, &[distant([SQRT3_2, 0.0, -0.5], 1.0)]);
    let out = run(s.as_ref(), &one_point([1.0, 0.0, 0.0], [1.0; 3]), &l);
    let spec = 0.5 * 243.0 / 1024.0;
    // Ci = Cs · 0.5 · cos 60° + specularcolor · 0.5 · 243/1024.
    let want = [0.25 + spec, spec, 0.0];
    assert!(close(out.ci_at(0), want), "{:?} vs {want:?}", out.ci_at(0));
}

#[test]
fn plastic_rough_and_shiny_differ_only_off_the_peak() {
    let lib = ShaderLibrary::default();
    let rough = shader(
        "plastic",
        &[("roughness", Value::Float(0.5))],
        DMat4::IDENTITY,
    );
    let (s, l, _) = build(&lib, &rough, &[distant([SQRT3_2, 0.0, -0.5], 1.0)]);
    let out = run(s.as_ref(), &one_point([0.0; 3], [1.0; 3]), &l);
    // Black Cs: only the highlight, 0.5 · (√3/2)^2 = 0.375.
    assert!(close(out.ci_at(0), [0.375; 3]), "{:?}", out.ci_at(0));
}

#[test]
fn constant_ignores_lights() {
    let lib = ShaderLibrary::default();
    let constant = shader("constant", &[], DMat4::IDENTITY);
    let batch = one_point([0.2, 0.4, 0.6], [0.5, 0.5, 0.25]);
    let (s, l, _) = build(&lib, &constant, &[distant([0.0, 0.0, -1.0], 7.0)]);
    let lit = run(s.as_ref(), &batch, &l);
    let dark = run(s.as_ref(), &batch, &[]);
    assert!(close(lit.ci_at(0), [0.1, 0.2, 0.15]));
    assert_eq!(lit, dark);
    assert_eq!(lit.oi_at(0), [0.5, 0.5, 0.25]);
}

#[test]
fn default_surface_is_ka_plus_kd_cos_squared() {
    let lib = ShaderLibrary::default();
    let mut w = Warnings::default();
    let s = lib.surface(None, &mut w.sink());
    assert_eq!(s.name(), "defaultsurface");
    let mut batch = ShadingBatch::new(3);
    for k in 0..3 {
        batch.set_position(k, [0.0, 0.0, 4.0]);
    }
    batch.set_normal(0, [0.0, 0.0, -1.0]); // head on: 0.2 + 0.8 = 1
    batch.set_normal(1, [SQRT3_2, 0.0, -0.5]); // 60°: 0.2 + 0.8 · 0.25 = 0.4
    batch.set_normal(2, [0.0, 0.0, 3.0]); // facing away, squared: 1
    let out = run(s.as_ref(), &batch, &[]);
    assert!(close(out.ci_at(0), [1.0; 3]));
    assert!(close(out.ci_at(1), [0.4; 3]), "{:?}", out.ci_at(1));
    assert!(close(out.ci_at(2), [1.0; 3]));
    assert!(w.0.is_empty());
}

#[test]
fn lights_move_to_camera_space_with_their_shader_transform() {
    let lib = ShaderLibrary::default();
    // distantlight's default direction is shader-space +z; rotated 90° about y and
    // translated, it travels along camera-space +x, so L = −x.
    let m = DMat4::from_translation(glam::DVec3::new(5.0, 6.0, 7.0))
        * DMat4::from_rotation_y(std::f64::consts::FRAC_PI_2);
    let matte = shader("matte", &[], DMat4::IDENTITY);
    let (s, l, _) = build(&lib, &matte, &[light("distantlight", &[], m)]);
    let mut batch = one_point([1.0; 3], [1.0; 3]);
    batch.set_normal(0, [-1.0, 0.0, -1.0]); // 45° from L
    let out = run(s.as_ref(), &batch, &l);
    let c = std::f32::consts::FRAC_1_SQRT_2;
    assert!(close(out.ci_at(0), [c; 3]), "{:?}", out.ci_at(0));
    // pointlight at the shader origin, moved to (0, 0, 3): distance 2 from the point,
    // Cl = intensity / 4.
    let t = DMat4::from_translation(glam::DVec3::new(0.0, 0.0, 3.0));
    let (s, l, _) = build(
        &lib,
        &matte,
        &[light("pointlight", &[("intensity", Value::Float(2.0))], t)],
    );
    let out = run(s.as_ref(), &one_point([1.0, 0.5, 0.0], [1.0; 3]), &l);
    assert!(close(out.ci_at(0), [0.5, 0.25, 0.0]), "{:?}", out.ci_at(0));
}

#[test]
fn lightcolor_scales_each_channel() {
    let lib = ShaderLibrary::default();
    let matte = shader("matte", &[], DMat4::IDENTITY);
    let amb = light(
        "ambientlight",
        &[
            ("intensity", Value::Float(2.0)),
            ("lightcolor", floats(&[0.5, 0.25, 0.0])),
        ],
        DMat4::IDENTITY,
    );
    let (s, l, _) = build(&lib, &matte, &[amb]);
    let out = run(s.as_ref(), &one_point([1.0; 3], [1.0; 3]), &l);
    assert!(close(out.ci_at(0), [1.0, 0.5, 0.0]));
}

#[test]
fn a_broken_batch_is_an_error_not_a_panic() {
    let lib = ShaderLibrary::default();
    let plastic = lib.surface(Some(&shader("plastic", &[], DMat4::IDENTITY)), &mut |_| {});
    let mut batch = ShadingBatch::new(4);
    batch.t.truncate(2);
    let mut out = OutputBuffer::new(4);
    let err = shade::shade(plastic.as_ref(), &batch.input(&[]), &[], &mut out.output());
    assert_eq!(err.unwrap_err().field, "t");
    // Called directly, the shader leaves the batch alone.
    plastic.shade(&batch.input(&[]), &[], &mut out.output());
    assert_eq!(out, OutputBuffer::new(4));
    let good = ShadingBatch::new(4);
    let mut short = OutputBuffer::new(3);
    assert!(shade::shade(plastic.as_ref(), &good.input(&[]), &[], &mut short.output()).is_err());
}
