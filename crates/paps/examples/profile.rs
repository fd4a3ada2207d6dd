//! One run of a sampler on the benchmark's disk, for profiling with callgrind (whose
//! instruction counts are stable where wall-clock time on a shared machine is not) and for
//! CPU-time against wall-time figures.
//!
//! `cargo run --release -p paps --example profile -- MODE [THREADS] [REPEATS]` with MODE one
//! of `optimised`, `fourway`, `uniform` (grid of the optimised run's shaded count) or
//! `uniform-sent` (grid of its sent count), or `fullframe PS THREADS [MODE]` (a square
//! filling a 1920 × 1080 frame at PixelSamples PS, in MODE `fourway` (the default) or
//! `optimised`, into a counting sink, printing CPU against wall time and the peak resident
//! memory).

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;

use common::{Disk, UvShader};
use paps::{BoxImage, Options, SplitMode, Stats, UniformGrid, sample, sample_uniform};

const DISK: Disk = common::BENCH_DISK;

fn opts(mode: SplitMode) -> Options {
    common::options(mode, 2.0, (500, 500))
}

/// User + system CPU seconds of this process, from /proc/self/stat (Linux; 0 elsewhere).
fn cpu_seconds() -> f64 {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    // Fields after the parenthesised command name; utime and stime are the 14th and 15th.
    let rest = s.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (ticks(11) + ticks(12)) / 100.0
}

/// User + system CPU seconds of each thread of this process (Linux; empty elsewhere).
fn thread_cpu_seconds() -> Vec<f64> {
    let Ok(dir) = std::fs::read_dir("/proc/self/task") else {
        return Vec::new();
    };
    let mut out: Vec<f64> = dir
        .filter_map(|e| e.ok())
        .filter_map(|e| std::fs::read_to_string(e.path().join("stat")).ok())
        .map(|s| {
            let rest = s.rsplit_once(')').map_or("", |(_, r)| r).to_owned();
            let f: Vec<&str> = rest.split_whitespace().collect();
            let ticks = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
            (ticks(11) + ticks(12)) / 100.0
        })
        .filter(|&t| t > 0.0)
        .collect();
    out.sort_by(|a, b| b.total_cmp(a));
    out
}

/// Counts what it receives and keeps nothing.
#[derive(Debug, Default)]
struct Count(u64, u64);

impl paps::PointSink for Count {
    fn receive(&mut self, b: &paps::SentBatch) {
        self.0 += b.points.len() as u64;
        self.1 += b.coverage.len() as u64;
    }
}

/// Peak resident set size in MiB (VmHWM), Linux only.
fn peak_mib() -> f64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    s.lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        .map_or(0.0, |kb| kb / 1024.0)
}

fn fullframe(ps: f64, threads: usize, mode: SplitMode) {
    let sq = common::Square {
        x0: 0.0,
        y0: 0.0,
        size: 1920.0,
    };
    let o = Options {
        pixel_samples: (ps, ps),
        frame: (1920, 1080),
        mode,
        ..Options::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    let (c0, t0) = (cpu_seconds(), Instant::now());
    let mut sink = Count::default();
    let st = pool
        .install(|| sample(&sq, &UvShader, &mut sink, &o))
        .expect("sample");
    let (cpu, wall) = (cpu_seconds() - c0, t0.elapsed().as_secs_f64());
    // The busiest thread's CPU time bounds the run from below whatever else shares the
    // machine: total ÷ busiest is the speed-up the work's division allows.
    let per_thread = thread_cpu_seconds();
    let busiest = per_thread.first().copied().unwrap_or(0.0);
    println!(
        "per-thread cpu {per_thread:?} s: total / busiest {:.2}",
        per_thread.iter().sum::<f64>() / busiest.max(1e-9)
    );
    println!(
        "fullframe PS {ps} {mode:?} threads {threads}: wall {wall:.2} s, cpu {cpu:.2} s, \
         cpu/wall {:.2}, shaded {}, sent {} coverage {}, loops {:?}, peak RSS {:.0} MiB",
        cpu / wall.max(1e-9),
        st.shaded,
        sink.0,
        sink.1,
        st.pieces_per_loop,
        peak_mib()
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map_or("optimised", String::as_str);
    if mode == "fullframe" {
        let ps = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1.0);
        let threads = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(2);
        let mode = match args.get(4).map(String::as_str) {
            Some("optimised") => SplitMode::Optimised,
            _ => SplitMode::FourWay,
        };
        return fullframe(ps, threads, mode);
    }
    let threads: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let repeats: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    let o = opts(SplitMode::Optimised);
    let grid_for = |sent: bool| {
        let st = sample(&DISK, &UvShader, &mut BoxImage::new(500, 500), &o).expect("sample");
        UniformGrid::with_count(if sent { st.sent } else { st.shaded } as usize)
    };
    let grid = match mode {
        "uniform" => Some(grid_for(false)),
        "uniform-sent" => Some(grid_for(true)),
        _ => None,
    };
    let run = || -> Stats {
        let mut img = BoxImage::new(500, 500);
        match (mode, grid) {
            (_, Some(g)) => sample_uniform(&DISK, &UvShader, &mut img, g, &o).expect("grid"),
            ("fourway", _) => sample(
                &Disk { r: 60.0, ..DISK },
                &UvShader,
                &mut img,
                &opts(SplitMode::FourWay),
            )
            .expect("sample"),
            _ => sample(&DISK, &UvShader, &mut img, &o).expect("sample"),
        }
    };
    let (c0, t0) = (cpu_seconds(), Instant::now());
    let mut st = Stats::default();
    for _ in 0..repeats {
        st = pool.install(run);
    }
    let (cpu, wall) = (cpu_seconds() - c0, t0.elapsed().as_secs_f64());
    println!(
        "{mode} threads {threads} x{repeats}: shaded {} interpolated {} sent {} coverage {} \
         loops {:?}",
        st.shaded, st.interpolated, st.sent, st.coverage_samples, st.pieces_per_loop
    );
    println!(
        "wall {wall:.3} s, cpu {cpu:.3} s, cpu/wall {:.2}",
        cpu / wall.max(1e-9)
    );
}
