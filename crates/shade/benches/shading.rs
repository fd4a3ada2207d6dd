//! Shading cost per point: `cargo bench -p shade --bench shading`.
//!
//! Batches of 4096 points on a unit sphere seen from the eye (varied normals, so lights
//! fall in and out of the hemisphere). Issue 4's figure is plastic with three lights —
//! ambient + distant + point — and after criterion's run the bench prints its median as
//! nanoseconds per point. For comparison: plastic, matte and texture_mapper (flower motif)
//! under three distant lights plus an ambient one. Criterion reports time per batch and,
//! through the throughput, points per second.

use std::sync::Arc;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::DMat4;
use rib::{Location, Param, Value};
use shade::{LightShader, OutputBuffer, ShaderLibrary, ShadingBatch, SurfaceShader, TextureSearch};

const N: usize = 4096;

/// The benchmark whose median is printed per point.
const FIGURE: &str = "plastic_ambient_distant_point";

fn typed(name: &str, params: &[(&str, Value)], to_camera: DMat4) -> ri::Shader {
    let raw: Vec<Param> = params
        .iter()
        .map(|(t, v)| Param {
            token: (*t).into(),
            value: v.clone(),
            location: Location::new("bench", 1, 1),
        })
        .collect();
    let (params, _) = ri::params::type_params(
        &raw,
        &ri::Declarations::new(),
        3,
        None,
        ri::params::Undeclared::Drop,
    );
    ri::Shader {
        name: name.into(),
        params,
        to_camera,
    }
}

fn batch() -> ShadingBatch {
    let mut b = ShadingBatch::new(N);
    for k in 0..N {
        // A spiral over the visible hemisphere of a unit sphere centred at (0, 0, 4).
        let f = (k as f32 + 0.5) / N as f32;
        let z = -f;
        let r = (1.0 - z * z).sqrt();
        let a = k as f32 * 2.399_963;
        let n = [r * a.cos(), r * a.sin(), z];
        b.set_position(k, [n[0], n[1], 4.0 + n[2]]);
        b.set_normal(k, n);
        b.s[k] = f;
        b.t[k] = (a / std::f32::consts::TAU).fract();
    }
    b
}

fn lights(lib: &ShaderLibrary) -> Vec<Arc<dyn LightShader>> {
    let from = |x: f32, y: f32, z: f32| {
        Arc::new(ri::Light {
            shader: typed(
                "distantlight",
                &[
                    ("from", Value::FloatArray(vec![x, y, z])),
                    ("to", Value::FloatArray(vec![0.0, 0.0, 0.0])),
                    ("intensity", Value::Float(0.6)),
                ],
                DMat4::IDENTITY,
            ),
            handle: ri::Handle::Int(1),
            area: false,
        })
    };
    let amb = Arc::new(ri::Light {
        shader: typed(
            "ambientlight",
            &[("intensity", Value::Float(0.1))],
            DMat4::IDENTITY,
        ),
        handle: ri::Handle::Int(4),
        area: false,
    });
    lib.lights(
        &[
            from(1.0, 1.0, -1.0),
            from(-1.0, 0.5, -1.0),
            from(0.0, -1.0, -0.2),
            amb,
        ],
        &mut |m| panic!("{m}"),
    )
}

/// Issue 4's three lights: ambient 0.1, a distant light from the upper left, and a point
/// light above and in front of the sphere.
fn three_lights(lib: &ShaderLibrary) -> Vec<Arc<dyn LightShader>> {
    let light = |name: &str, params: &[(&str, Value)]| {
        Arc::new(ri::Light {
            shader: typed(name, params, DMat4::IDENTITY),
            handle: ri::Handle::Int(1),
            area: false,
        })
    };
    lib.lights(
        &[
            light("ambientlight", &[("intensity", Value::Float(0.1))]),
            light(
                "distantlight",
                &[
                    ("from", Value::FloatArray(vec![-1.0, 1.0, -1.0])),
                    ("to", Value::FloatArray(vec![0.0, 0.0, 0.0])),
                    ("intensity", Value::Float(0.6)),
                ],
            ),
            light(
                "pointlight",
                &[
                    ("from", Value::FloatArray(vec![1.0, 2.0, 1.0])),
                    ("intensity", Value::Float(8.0)),
                ],
            ),
        ],
        &mut |m| panic!("{m}"),
    )
}

/// A benchmark: its label, the surface, and the lights.
type Case<'a> = (&'a str, ri::Shader, &'a [Arc<dyn LightShader>]);

fn output_dir() -> std::path::PathBuf {
    std::env::temp_dir().join("shade-bench").join("criterion")
}

fn bench(c: &mut Criterion) {
    let dir = std::env::temp_dir().join("shade-bench");
    std::fs::create_dir_all(&dir).unwrap();
    shade::motif::flowers()
        .write_tiff(&dir.join("flowers.tif"))
        .unwrap();
    let lib = ShaderLibrary::new(TextureSearch::new(Some(&dir), None));
    let lights = lights(&lib);
    let three = three_lights(&lib);
    let b = batch();
    let mut g = c.benchmark_group("shade");
    g.throughput(Throughput::Elements(N as u64));
    let plastic = typed("plastic", &[], DMat4::IDENTITY);
    let surfaces: [Case<'_>; 4] = [
        (FIGURE, plastic.clone(), &three),
        ("plastic_3_distant_1_ambient", plastic, &lights),
        (
            "matte_3_distant_1_ambient",
            typed("matte", &[], DMat4::IDENTITY),
            &lights,
        ),
        (
            "texture_mapper_3_distant_1_ambient",
            typed(
                "texture_mapper",
                &[("mapname", Value::String("flowers".into()))],
                DMat4::IDENTITY,
            ),
            &lights,
        ),
    ];
    for (label, shader, lights) in &surfaces {
        let s: Arc<dyn SurfaceShader> = lib.surface(Some(shader), &mut |m| panic!("{m}"));
        let mut out = OutputBuffer::new(N);
        g.bench_function(*label, |bench| {
            bench.iter(|| s.shade(&b.input(&[]), lights, &mut out.output()))
        });
    }
    g.finish();
    report_figure();
}

/// Prints [`FIGURE`]'s criterion median per point, read back from criterion's estimates
/// (its `"median"` object's `"point_estimate"`, in nanoseconds per batch).
fn report_figure() {
    let path = output_dir()
        .join("shade")
        .join(FIGURE)
        .join("new")
        .join("estimates.json");
    let Ok(json) = std::fs::read_to_string(&path) else {
        // Filtered out, or a listing run: nothing was measured.
        return;
    };
    let median = json.find("\"median\"").and_then(|at| {
        let rest = &json[at..];
        let key = "\"point_estimate\":";
        let from = rest.find(key)? + key.len();
        let end = rest[from..].find([',', '}'])? + from;
        rest[from..end].trim().parse::<f64>().ok()
    });
    match median {
        Some(ns) => println!(
            "shade/{FIGURE}: {:.1} ns per point (criterion median {:.1} µs per {N}-point batch)",
            ns / N as f64,
            ns / 1000.0
        ),
        None => println!("shade/{FIGURE}: no median in {}", path.display()),
    }
}

fn config() -> Criterion {
    Criterion::default()
        .output_directory(&output_dir())
        .warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_secs(3))
}

criterion_group! {
    name = benches;
    config = config();
    targets = bench
}
criterion_main!(benches);
