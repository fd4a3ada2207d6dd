//! Throughput of Step 6 (`ObjectImage::send`), the hot path of the film: points per second
//! through a 1x1 box and the default 2x2 gaussian, one and both sides, and of finalization
//! plus compositing of the object image into a 1920 x 1080 scene; and of
//! `ObjectImage::send_coverage` (leaf polygons cut along the pixel grid), polygons per second.
//!
//! And of a whole 1920 x 1080 frame of points and of coverage in sampler-sized sends, in
//! rayon pools of 1 and 2 threads (`frame/...`, with medians printed at the end): the
//! figure for issue 3's parallel speed-up of Step 6.
//!
//! Run: `cargo bench -p film --bench send` (only the frame: `... -- frame`).

use std::hint::black_box;
use std::sync::Arc;
use std::time::{Duration, Instant};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use film::{
    Banding, COVERAGE_VERTICES, CoverageBatch, FilterKind, Hider, ObjectImage, PixelFilter,
    PixelRect, PointBatch, SceneImage, Sides,
};

/// Points on a 4 x 4 per pixel grid over a 256 x 256 pixel square, slightly jittered.
struct Points {
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
    c: Vec<f32>,
    o: Vec<f32>,
    front: Vec<bool>,
}

fn points() -> Points {
    let n = 256 * 4;
    let mut p = Points {
        x: vec![],
        y: vec![],
        z: vec![],
        c: vec![],
        o: vec![],
        front: vec![],
    };
    for j in 0..n {
        for i in 0..n {
            let jitter = ((i * 7 + j * 13) % 17) as f32 / 17.0 * 0.2;
            p.x.push(100.0 + (i as f32 + 0.4 + jitter) / 4.0);
            p.y.push(100.0 + (j as f32 + 0.4 + jitter) / 4.0);
            p.z.push(0.5);
            p.c.push(0.7);
            p.o.push(1.0);
            p.front.push((i + j) % 2 == 0);
        }
    }
    p
}

fn bench(c: &mut Criterion) {
    let p = points();
    let batch = PointBatch {
        x: &p.x,
        y: &p.y,
        z: &p.z,
        color: [&p.c, &p.c, &p.c],
        opacity: [&p.o, &p.o, &p.o],
        front: &p.front,
    };
    let frame = PixelRect::frame(1920, 1080);
    let bounds = [100.0, 100.0, 356.0, 356.0];
    let mut g = c.benchmark_group("send");
    g.throughput(Throughput::Elements(p.x.len() as u64));
    for (kind, w) in [
        (FilterKind::Box, 1.0),
        (FilterKind::Gaussian, 2.0),
        (FilterKind::CatmullRom, 4.0),
    ] {
        let f = Arc::new(PixelFilter::new(kind, w, w).unwrap());
        for sides in [Sides::One, Sides::Two] {
            g.bench_function(format!("{}-{w}-{sides:?}", kind.name()), |b| {
                b.iter(|| {
                    let mut img = ObjectImage::new(bounds, frame, f.clone(), sides, 16.0).unwrap();
                    black_box(img.send(&batch).unwrap());
                })
            });
        }
    }
    g.finish();

    let f = Arc::new(PixelFilter::renderman_default());
    let mut img = ObjectImage::new(bounds, frame, f, Sides::One, 16.0).unwrap();
    img.send(&batch).unwrap();
    let mut g = c.benchmark_group("finalize+composite");
    g.throughput(Throughput::Elements(img.rect().area() as u64));
    g.bench_function("gaussian-2-zbuffer", |b| {
        let mut scene = SceneImage::new(frame);
        b.iter(|| {
            let layer = img.finalize().unwrap();
            scene.composite(&layer, Hider::ZBuffer);
        })
    });
    g.finish();
}

/// Leaf octagons over a 256 x 256 pixel square: a 2 x 2 per pixel lattice (leaves of half
/// a pixel on a side, a typical ShadingRate 1 leaf), sheared so that most straddle pixel
/// edges, as the sampler sends them (a h b g d i c e).
struct Polygons {
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
    front: Vec<bool>,
}

fn polygons() -> Polygons {
    let n = 256 * 2;
    let mut p = Polygons {
        x: vec![],
        y: vec![],
        z: vec![],
        front: vec![],
    };
    let map = |s: f32, t: f32| (100.0 + 0.5 * s + 0.13 * t, 100.0 + 0.5 * t);
    for j in 0..n {
        for i in 0..n {
            let (s, t) = (i as f32, j as f32);
            let uv = [
                (s, t),
                (s + 0.5, t),
                (s + 1.0, t),
                (s + 1.0, t + 0.5),
                (s + 1.0, t + 1.0),
                (s + 0.5, t + 1.0),
                (s, t + 1.0),
                (s, t + 0.5),
            ];
            for (u, v) in uv {
                let (x, y) = map(u, v);
                p.x.push(x);
                p.y.push(y);
            }
            p.z.push(0.5);
            p.front.push(true);
        }
    }
    p
}

fn bench_coverage(c: &mut Criterion) {
    let p = polygons();
    let batch = CoverageBatch {
        poly_x: &p.x,
        poly_y: &p.y,
        z: &p.z,
        front: &p.front,
    };
    let frame = PixelRect::frame(1920, 1080);
    let bounds = [100.0, 100.0, 420.0, 356.0];
    let mut g = c.benchmark_group("send_coverage");
    g.throughput(Throughput::Elements((p.x.len() / COVERAGE_VERTICES) as u64));
    for (kind, w) in [(FilterKind::Box, 1.0), (FilterKind::Gaussian, 2.0)] {
        let f = Arc::new(PixelFilter::new(kind, w, w).unwrap());
        g.bench_function(format!("{}-{w}", kind.name()), |b| {
            b.iter(|| {
                let mut img = ObjectImage::new(bounds, frame, f.clone(), Sides::One, 16.0).unwrap();
                black_box(img.send_coverage(&batch).unwrap());
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench, bench_coverage);

/// A full 1920 × 1080 frame as a sampler sends it: a jittered lattice of 2 × 2 points per
/// pixel and, over the same area, leaf octagons of about a pixel across (one per pixel,
/// so a quarter as many as points, sheared and jittered so that most straddle cells), both
/// in row-major order and in sends of the size one sampler step makes (256 Ki points,
/// 64 Ki octagons).
struct Frame {
    x: Vec<f32>,
    y: Vec<f32>,
    px: Vec<f32>,
    py: Vec<f32>,
    /// Shared per-item values, one send long: z, colour, opacity, facing.
    z: Vec<f32>,
    c: Vec<f32>,
    front: Vec<bool>,
}

const FRAME: (u32, u32) = (1920, 1080);
const SEND_POINTS: usize = 256 * 1024;
const SEND_POLYGONS: usize = 64 * 1024;

/// A hash of an index to `[0, 1)`, for jitter that is the same on every run.
fn jitter(k: usize, salt: u64) -> f32 {
    let mut h = (k as u64 ^ salt).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    h ^= h >> 29;
    h = h.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    h ^= h >> 32;
    (h >> 40) as f32 / (1u64 << 24) as f32
}

fn frame() -> Frame {
    let (w, h) = (FRAME.0 as usize, FRAME.1 as usize);
    let mut f = Frame {
        x: Vec::with_capacity(4 * w * h),
        y: Vec::with_capacity(4 * w * h),
        px: Vec::with_capacity(COVERAGE_VERTICES * w * h),
        py: Vec::with_capacity(COVERAGE_VERTICES * w * h),
        z: (0..SEND_POINTS).map(|k| 0.3 + 0.4 * jitter(k, 5)).collect(),
        c: (0..SEND_POINTS).map(|k| jitter(k, 6)).collect(),
        front: vec![true; SEND_POINTS],
    };
    for j in 0..2 * h {
        for i in 0..2 * w {
            let k = j * 2 * w + i;
            f.x.push((i as f32 + jitter(k, 1)) * 0.5);
            f.y.push((j as f32 + jitter(k, 2)) * 0.5);
        }
    }
    for j in 0..h {
        for i in 0..w {
            let k = j * w + i;
            let (cx, cy) = (i as f32 + jitter(k, 3), j as f32 + jitter(k, 4));
            // An octagon of radius 0.5 to 1 px, sheared a little.
            let r = 0.5 + 0.5 * jitter(k, 7);
            for v in 0..COVERAGE_VERTICES {
                let a = v as f32 * std::f32::consts::TAU / COVERAGE_VERTICES as f32;
                let (dx, dy) = (r * a.cos(), r * a.sin());
                f.px.push(cx + dx + 0.2 * dy);
                f.py.push(cy + dy);
            }
        }
    }
    f
}

impl Frame {
    fn point_sends(&self) -> Vec<PointBatch<'_>> {
        (0..self.x.len())
            .step_by(SEND_POINTS)
            .map(|s| {
                let e = (s + SEND_POINTS).min(self.x.len());
                let n = e - s;
                PointBatch {
                    x: &self.x[s..e],
                    y: &self.y[s..e],
                    z: &self.z[..n],
                    color: [&self.c[..n], &self.c[..n], &self.c[..n]],
                    opacity: [&self.c[..n], &self.c[..n], &self.c[..n]],
                    front: &self.front[..n],
                }
            })
            .collect()
    }

    fn coverage_sends(&self) -> Vec<CoverageBatch<'_>> {
        let polygons = self.px.len() / COVERAGE_VERTICES;
        (0..polygons)
            .step_by(SEND_POLYGONS)
            .map(|s| {
                let e = (s + SEND_POLYGONS).min(polygons);
                let (vs, ve) = (s * COVERAGE_VERTICES, e * COVERAGE_VERTICES);
                CoverageBatch {
                    poly_x: &self.px[vs..ve],
                    poly_y: &self.py[vs..ve],
                    z: &self.z[..e - s],
                    front: &self.front[..e - s],
                }
            })
            .collect()
    }
}

/// The full frame's points, then its coverage, through the default gaussian 2×2, in rayon
/// pools of 1 and 2 threads; prints each case's median wall and CPU time per frame.
fn bench_frame(c: &mut Criterion) {
    let f = frame();
    let (points, coverage) = (f.point_sends(), f.coverage_sends());
    let filter = Arc::new(PixelFilter::renderman_default());
    let full = PixelRect::frame(FRAME.0, FRAME.1);
    let bounds = [0.0, 0.0, FRAME.0 as f32, FRAME.1 as f32];
    let mut medians = Vec::new();
    let mut g = c.benchmark_group("frame");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(8));
    g.warm_up_time(Duration::from_secs(1));
    // `binned`: the parallel path's work on one thread, to tell its overhead from the
    // pool's.
    for (threads, banding, label) in [
        (1, Banding::Auto, "1t"),
        (1, Banding::Bands(216), "1t-binned"),
        (2, Banding::Auto, "2t"),
    ] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        for what in ["points", "coverage"] {
            let (mut times, mut cpu) = (Vec::new(), Vec::new());
            g.bench_function(format!("{what}-gaussian-2-{label}"), |b| {
                b.iter_custom(|iters| {
                    let mut total = Duration::ZERO;
                    for _ in 0..iters {
                        let mut img =
                            ObjectImage::new(bounds, full, filter.clone(), Sides::One, 4.0)
                                .unwrap();
                        img.set_banding(banding);
                        let (start, cpu0) = (Instant::now(), cpu_time());
                        pool.install(|| {
                            for send in &points {
                                if what == "points" {
                                    black_box(img.send_all(std::slice::from_ref(send)).unwrap());
                                }
                            }
                            for send in &coverage {
                                if what == "coverage" {
                                    black_box(
                                        img.send_coverage_all(std::slice::from_ref(send)).unwrap(),
                                    );
                                }
                            }
                        });
                        let t = start.elapsed();
                        if let (Some(a), Some(b)) = (cpu0, cpu_time()) {
                            cpu.push(b.saturating_sub(a));
                        }
                        times.push(t);
                        total += t;
                    }
                    total
                })
            });
            medians.push((what, label, median(&mut times), median(&mut cpu)));
        }
    }
    g.finish();
    for (what, label, t, cpu) in medians {
        eprintln!(
            "frame {what}, gaussian 2x2, {label}: median {t:.3?} per frame, \
             {cpu:.3?} of CPU"
        );
    }
}

fn median(v: &mut [Duration]) -> Duration {
    v.sort();
    v.get(v.len() / 2).copied().unwrap_or_default()
}

/// This process's CPU time (user + system) from `/proc/self/stat`, where there is one: on
/// a shared machine the wall time of a parallel run says more about the other processes
/// than about this one, and the CPU time shows the parallel overhead.
fn cpu_time() -> Option<Duration> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which is in parentheses): utime and stime are the
    // 12th and 13th, in clock ticks (100 per second on Linux).
    let rest = stat.rsplit_once(')')?.1;
    let mut f = rest.split_whitespace().skip(11);
    let (u, s): (u64, u64) = (f.next()?.parse().ok()?, f.next()?.parse().ok()?);
    Some(Duration::from_millis((u + s) * 10))
}

criterion_group!(frames, bench_frame);
criterion_main!(benches, frames);
