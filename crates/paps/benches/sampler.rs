//! Adaptive against the uniform baseline at the same number of shaded points, and 1 against
//! 2 threads. Run: `cargo bench -p paps --bench sampler`.
//!
//! The scene is the radial disk of the tests (radius 200 pixels in a 500 × 500 frame,
//! ShadingRate 1, PixelSamples 2 2) with a cheap u-v shader, so the figures measure the
//! sampler's own overhead, which is what the thesis's 25× penalty was about.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;

use common::{Disk, UvShader};
use criterion::{Criterion, criterion_group, criterion_main};
use paps::{BoxImage, Options, SplitMode, UniformGrid, sample, sample_uniform};

const DISK: Disk = common::BENCH_DISK;

fn opts(mode: SplitMode) -> Options {
    common::options(mode, 2.0, (500, 500))
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
}

fn adaptive_vs_uniform(c: &mut Criterion) {
    let o = opts(SplitMode::Optimised);
    let st = sample(&DISK, &UvShader, &mut BoxImage::new(500, 500), &o).expect("sample");
    let grid = UniformGrid::with_count(st.shaded as usize);
    eprintln!(
        "optimised: {} shaded, {} sent, oversampling {:.3}; uniform grid {}x{} = {} shaded",
        st.shaded,
        st.sent,
        st.oversampling().unwrap_or(f64::NAN),
        grid.nu,
        grid.nv,
        grid.nu * grid.nv
    );
    let one = pool(1);
    let mut g = c.benchmark_group("same_shaded_points_1_thread");
    g.bench_function("optimised", |b| {
        b.iter(|| {
            one.install(|| {
                let mut img = BoxImage::new(500, 500);
                black_box(sample(&DISK, &UvShader, &mut img, &o).expect("sample"))
            })
        })
    });
    g.bench_function("uniform", |b| {
        b.iter(|| {
            one.install(|| {
                let mut img = BoxImage::new(500, 500);
                black_box(sample_uniform(&DISK, &UvShader, &mut img, grid, &o).expect("grid"))
            })
        })
    });
    // The fairer yardstick too: a grid sending as many points as the adaptive run sends
    // (the grid at equal shaded points sends only about 1 point per pixel, a quarter of
    // what PixelSamples 2 2 asks for).
    let sent_grid = UniformGrid::with_count(st.sent as usize);
    g.bench_function("uniform_same_sent", |b| {
        b.iter(|| {
            one.install(|| {
                let mut img = BoxImage::new(500, 500);
                black_box(sample_uniform(&DISK, &UvShader, &mut img, sent_grid, &o).expect("grid"))
            })
        })
    });
    g.finish();
}

/// The four-way mode's isotropic splits make the disk's 6:1 anisotropy (circumference
/// against radius) cost dearly, so it is timed on a disk of radius 60 only.
const SMALL_DISK: Disk = Disk {
    cx: 250.0,
    cy: 250.0,
    r: 60.0,
    power: 1,
};

fn threads(c: &mut Criterion) {
    for (mode, disk) in [
        (SplitMode::Optimised, DISK),
        (SplitMode::FourWay, SMALL_DISK),
    ] {
        let o = opts(mode);
        let mut g = c.benchmark_group(format!("{mode:?}_threads"));
        for n in [1, 2] {
            let p = pool(n);
            g.bench_function(format!("{n}"), |b| {
                b.iter(|| {
                    p.install(|| {
                        let mut img = BoxImage::new(500, 500);
                        black_box(sample(&disk, &UvShader, &mut img, &o).expect("sample"))
                    })
                })
            });
        }
        g.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = adaptive_vs_uniform, threads
}
criterion_main!(benches);
