//! The thesis's four-way mode: hand-computed tables, exact sends, coverage, culling.
#![allow(clippy::needless_range_loop)] // SoA fields are indexed side by side

mod common;

use common::{Disk, NoCull, Recorder, Square, Torus, UvShader, sample_in_pool};
use paps::{BoxImage, Options, PapsError, SplitMode, sample};

fn opts(ps: f64, frame: (u32, u32)) -> Options {
    common::options(SplitMode::FourWay, ps, frame)
}

const SQUARE: Square = Square {
    x0: 8.0,
    y0: 8.0,
    size: 64.0,
};

/// Level-k pieces of the 64-pixel square are 64/2^k on a side; all eight sums are below a
/// spacing s exactly when the diagonal 64·√2/2^k is. With PixelSamples 1 (s = 1) the leaves
/// are at level 7 (side ½); the shading spacing is also 1, so every point is shaded.
#[test]
fn square_table_with_one_pixel_sample() {
    let mut img = BoxImage::new(80, 80);
    let st = sample(&SQUARE, &UvShader, &mut img, &opts(1.0, (80, 80))).unwrap();
    let table: Vec<usize> = (0..8).map(|k| 1 << (2 * k)).chain([0]).collect();
    assert_eq!(st.pieces_per_loop, table); // 1, 4, 16, …, 16384, 0 (cf. thesis ch. 3)
    // Step 5 shades all five midpoints of each of the 1 + 4 + … + 4096 = 5461 splitting
    // pieces (a point shared with a neighbour is shaded by both, sent by one), plus the
    // root's four corners.
    assert_eq!(st.shaded, 4 + 5 * 5461);
    assert_eq!(st.interpolated, 0);
    assert_eq!(st.sent, 129 * 129);
    assert_eq!(st.leaves, 16384);
    assert_eq!(st.culled, 0);
    assert!((st.projected_area() - 4096.0).abs() < 1e-6);
    let over = st.oversampling().unwrap();
    assert!((over - 27309.0 / 4096.0).abs() < 1e-9, "{over}");
}

/// PixelSamples 2 (s = ½): leaves at level 8; level 7 (side ½, diagonal 0.71 < 1) meets
/// the shading rate, so its midpoints — the level-8 lattice less the level-7 one — are
/// interpolated.
#[test]
fn square_table_and_image_with_two_pixel_samples() {
    let mut img = BoxImage::new(80, 80);
    let st = sample(&SQUARE, &UvShader, &mut img, &opts(2.0, (80, 80))).unwrap();
    let table: Vec<usize> = (0..9).map(|k| 1 << (2 * k)).chain([0]).collect();
    assert_eq!(st.pieces_per_loop, table);
    assert_eq!(st.shaded, 4 + 5 * 5461);
    assert_eq!(st.interpolated, 5 * 16384); // the level-7 splits
    assert_eq!(st.sent, 257 * 257);
    assert_eq!(st.leaves, 65536);
    // Every pixel of the square gets a 4 × 4 block of points (spacing ¼) and coverage 1.
    for py in 0..80 {
        for px in 0..80 {
            let k = py * 80 + px;
            let inside = (8..72).contains(&px) && (8..72).contains(&py);
            let cov = img.front_coverage[k];
            assert!(
                (cov - f64::from(u8::from(inside))).abs() < 1e-5,
                "({px},{py}) {cov}"
            );
            if inside {
                assert_eq!(img.count[k], 16);
                // Colour r = u is linear, so interpolated points are exact: the mean of
                // u at x = px + 0, ¼, ½, ¾ is (px − 8 + 3/8) / 64.
                let c = img.mean_colour(px, py).unwrap();
                let want = (px as f64 - 8.0 + 0.375) / 64.0;
                assert!((c[0] - want).abs() < 1e-6, "({px},{py}) {} vs {want}", c[0]);
                assert!((c[2] - 0.5).abs() < 1e-6);
            }
        }
    }
    assert_eq!(img.back_coverage.iter().sum::<f64>(), 0.0);
}

/// Counts every sent u-v point as exact dyadic integers: each exactly once.
fn assert_each_once(rec: &Recorder) -> usize {
    let scale = f64::from(1u32 << 31);
    let keys: Vec<(u64, u64)> = rec
        .uv()
        .into_iter()
        .map(|(u, v)| {
            let (a, b) = (u * scale, v * scale);
            assert!(a.fract() == 0.0 && b.fract() == 0.0, "not dyadic: {u} {v}");
            (a as u64, b as u64)
        })
        .collect();
    common::assert_distinct(keys)
}

#[test]
fn every_point_sent_exactly_once_where_density_varies_wildly() {
    // v^3 radial disk: the required density varies by orders of magnitude, so pieces of
    // one loop are leaves next to splitting cousins everywhere.
    let disk = Disk {
        cx: 35.0,
        cy: 35.0,
        r: 30.0,
        power: 3,
    };
    let mut rec = Recorder::default();
    let st = sample(&disk, &UvShader, &mut rec, &opts(2.0, (70, 70))).unwrap();
    let n = assert_each_once(&rec);
    assert_eq!(n as u64, st.sent);
    assert!(st.leaves > 1000 && st.interpolated > 0);
    // The torus too, with culling and both facings.
    let torus = Torus {
        cx: 25.0,
        cy: 30.0,
        big_r: 20.0,
        small_r: 8.0,
        sweep: 4.0,
    };
    let mut rec = Recorder::default();
    let st = sample(&torus, &UvShader, &mut rec, &opts(2.0, (50, 60))).unwrap();
    assert_each_once(&rec);
    assert!(st.culled > 0 && st.back_area > 0.0);
}

#[test]
fn disk_coverage_is_its_area() {
    for power in [1, 2] {
        let r = 25.0;
        let disk = Disk {
            cx: 50.0,
            cy: 50.0,
            r,
            power,
        };
        let mut img = BoxImage::new(100, 100);
        let st = sample(&disk, &UvShader, &mut img, &opts(2.0, (100, 100))).unwrap();
        let want = std::f64::consts::PI * r * r;
        let got = img.total_coverage();
        assert!(
            (got / want - 1.0).abs() < 0.01,
            "power {power}: {got} vs {want}"
        );
        assert!((st.projected_area() - got).abs() < 1e-3 * want);
        // Coverage binned at leaf centres is exact only in sum: a 10 × 10 block well
        // inside holds 100 square pixels to within its boundary's share of leaves; a pixel
        // well outside holds none.
        let block: f64 = (55..65)
            .flat_map(|y| (45..55).map(move |x| y * 100 + x))
            .map(|k| img.front_coverage[k])
            .sum();
        assert!((block - 100.0).abs() < 2.0, "power {power}: block {block}");
        assert_eq!(img.front_coverage[5 * 100 + 5], 0.0);
    }
}

/// Step 3 never prunes a visible piece: with and without culling, the points and coverage
/// that land inside the frame are identical (only pieces wholly outside were dropped).
/// Checked in both split modes.
#[test]
fn culling_never_prunes_a_visible_piece() {
    // Mostly off the frame: only its lower right part is seen.
    let torus = Torus {
        cx: -5.0,
        cy: 0.0,
        big_r: 24.0,
        small_r: 9.0,
        sweep: 5.0,
    };
    let inside = |rec: &Recorder| {
        let mut pts: Vec<[u32; 4]> = Vec::new();
        let mut cov: Vec<[u32; 3]> = Vec::new();
        let seen = |x: f32, y: f32| (0.0..30.0).contains(&x) && (0.0..20.0).contains(&y);
        for b in &rec.batches {
            let p = &b.points;
            for k in 0..p.len() {
                if seen(p.x[k], p.y[k]) {
                    pts.push([p.u[k] as f32, p.v[k] as f32, p.x[k], p.y[k]].map(f32::to_bits));
                }
            }
            let c = &b.coverage;
            for k in 0..c.len() {
                if seen(c.x[k], c.y[k]) {
                    cov.push([c.x[k], c.y[k], c.area[k]].map(f32::to_bits));
                }
            }
        }
        pts.sort_unstable();
        cov.sort_unstable();
        (pts, cov)
    };
    for mode in [SplitMode::FourWay, SplitMode::Optimised] {
        let o = Options {
            mode,
            filter_margin: 0.0,
            ..opts(2.0, (30, 20))
        };
        let (mut a, mut b) = (Recorder::default(), Recorder::default());
        let culled = sample(&torus, &UvShader, &mut a, &o).unwrap();
        let all = sample(&NoCull(torus), &UvShader, &mut b, &o).unwrap();
        assert!(
            culled.culled > 2,
            "{mode:?}: culling should have pruned: {culled:?}"
        );
        assert_eq!(all.culled, 0);
        assert!(culled.shaded < all.shaded);
        let (ia, ib) = (inside(&a), inside(&b));
        assert!(ia.0.len() > 1000);
        assert_eq!(ia, ib, "{mode:?}");
    }
}

#[test]
fn the_torus_bound_really_is_conservative() {
    // The culling test relies on the test surface's bound; check it on sampled points.
    use paps::{PixelOut, PixelSpaceSurface, UvRect};
    let t = Torus {
        cx: 0.0,
        cy: 0.0,
        big_r: 30.0,
        small_r: 12.0,
        sweep: 5.0,
    };
    for (u0, v0, w) in [(0.0, 0.0, 1.0), (0.3, 0.55, 0.125), (0.9, 0.1, 1.0 / 64.0)] {
        let r = UvRect {
            u0,
            u1: u0 + w,
            v0,
            v1: v0 + w,
        };
        let b = t.bound(r);
        let (mut u, mut v) = (vec![], vec![]);
        for a in 0..=20 {
            for c in 0..=20 {
                u.push(u0 + w * f64::from(a) / 20.0);
                v.push(v0 + w * f64::from(c) / 20.0);
            }
        }
        let n = u.len();
        let (mut x, mut y, mut z, mut f) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![false; n]);
        t.map(
            &u,
            &v,
            PixelOut {
                x: &mut x,
                y: &mut y,
                z: &mut z,
                front: &mut f,
            },
        );
        for k in 0..n {
            for (c, val) in [x[k], y[k], z[k]].into_iter().enumerate() {
                assert!(b.min[c] <= val && val <= b.max[c], "{r:?} {c} {val}");
            }
        }
    }
}

#[test]
fn identical_sends_with_one_or_four_threads() {
    let torus = Torus {
        cx: 20.0,
        cy: 25.0,
        big_r: 15.0,
        small_r: 6.0,
        sweep: 4.0,
    };
    let run = |threads: usize, (mode, one_sided): (SplitMode, bool)| {
        let o = Options {
            mode,
            one_sided,
            ..opts(2.0, (40, 50))
        };
        sample_in_pool(threads, &torus, &o)
    };
    let modes = [
        (SplitMode::FourWay, false),
        (SplitMode::Optimised, false),
        (SplitMode::Optimised, true),
    ];
    for mode in modes {
        let (a, sa) = run(1, mode);
        let (b, sb) = run(4, mode);
        assert!(
            a.batches.len() >= 4,
            "{mode:?}: {} batches",
            a.batches.len()
        );
        assert_eq!(a, b, "{mode:?}");
        assert_eq!(sa, sb, "{mode:?}");
    }
}

#[test]
fn off_screen_primitive_is_dismissed_unshaded() {
    let far = Square {
        x0: 500.0,
        y0: 500.0,
        size: 64.0,
    };
    let mut rec = Recorder::default();
    let st = sample(&far, &UvShader, &mut rec, &opts(2.0, (100, 100))).unwrap();
    assert_eq!(st.pieces_per_loop, vec![1, 0]);
    assert_eq!((st.shaded, st.sent, st.culled), (0, 0, 1));
    assert!(rec.batches.is_empty());
}

#[test]
fn bad_options_and_limits_are_errors() {
    let mut rec = Recorder::default();
    let bad = Options {
        shading_rate: 0.0,
        ..opts(2.0, (80, 80))
    };
    assert_eq!(
        sample(&SQUARE, &UvShader, &mut rec, &bad),
        Err(PapsError::ShadingRate(0.0))
    );
    let bad = Options {
        pixel_samples: (f64::NAN, 1.0),
        ..opts(2.0, (80, 80))
    };
    assert!(matches!(
        sample(&SQUARE, &UvShader, &mut rec, &bad),
        Err(PapsError::PixelSamples(..))
    ));
    assert!(rec.batches.is_empty());
    // The piece limit bounds memory, not the result: loops larger than it are processed in
    // blocks, with the same table, counts, sent points and coverage.
    for mode in [SplitMode::FourWay, SplitMode::Optimised] {
        let disk = Disk {
            cx: 40.0,
            cy: 40.0,
            r: 30.0,
            power: 2,
        };
        let whole = Options {
            mode,
            ..opts(2.0, (80, 80))
        };
        let small = Options {
            max_pieces: 16,
            ..whole.clone()
        };
        let (mut a, mut b) = (Recorder::default(), Recorder::default());
        let sa = sample(&disk, &UvShader, &mut a, &whole).unwrap();
        let sb = sample(&disk, &UvShader, &mut b, &small).unwrap();
        assert!(
            b.batches.len() > a.batches.len(),
            "{mode:?}: blocks were used"
        );
        let points = |r: &Recorder| {
            let mut v: Vec<[u64; 5]> = r
                .batches
                .iter()
                .flat_map(|b| {
                    let p = &b.points;
                    (0..p.len()).map(move |k| {
                        [
                            p.u[k].to_bits(),
                            p.v[k].to_bits(),
                            u64::from(p.x[k].to_bits()),
                            u64::from(p.colour[0][k].to_bits()),
                            u64::from(p.opacity[2][k].to_bits()),
                        ]
                    })
                })
                .collect();
            v.sort_unstable();
            v
        };
        assert_eq!(points(&a), points(&b), "{mode:?}");
        let (ca, cb) = (a.coverage(), b.coverage());
        assert!((ca - cb).abs() < 1e-9 * ca, "{mode:?}: {ca} vs {cb}");
        assert_eq!(sa.pieces_per_loop, sb.pieces_per_loop, "{mode:?}");
        assert!(*sa.pieces_per_loop.iter().max().unwrap() > 16, "{mode:?}");
        let counts = |s: &paps::Stats| {
            (
                s.shaded,
                s.interpolated,
                s.sent,
                s.leaves,
                s.diced,
                s.coverage_samples,
            )
        };
        assert_eq!(counts(&sa), counts(&sb), "{mode:?}");
    }
    // The depth limit ends the loop with forced leaves instead.
    let shallow = Options {
        max_depth: 3,
        ..opts(2.0, (80, 80))
    };
    let st = sample(&SQUARE, &UvShader, &mut Recorder::default(), &shallow).unwrap();
    assert_eq!(st.pieces_per_loop, vec![1, 4, 16, 64, 0]);
    assert_eq!(st.forced_leaves, 64);
}

/// A surface that maps everything to NaN: no panic, no endless loop, nothing sent.
#[test]
fn non_finite_points_are_dropped_and_only_they() {
    use paps::{Bound3, PixelOut, PixelSpaceSurface, UvRect};
    struct Nan;
    impl PixelSpaceSurface for Nan {
        fn map(&self, u: &[f64], v: &[f64], out: PixelOut<'_>) {
            for k in 0..u.len() {
                out.x[k] = if u[k] > 0.3 {
                    f32::NAN
                } else {
                    (1.0 + 60.0 * u[k]) as f32
                };
                out.y[k] = (1.0 + 40.0 * v[k]) as f32;
                out.z[k] = 0.5;
            }
        }
        fn bound(&self, _: UvRect) -> Bound3 {
            Bound3 {
                min: [f32::NAN; 3],
                max: [f32::NAN; 3],
            }
        }
    }
    for mode in [SplitMode::FourWay, SplitMode::Optimised] {
        let mut rec = Recorder::default();
        let o = Options {
            mode,
            ..opts(2.0, (80, 80))
        };
        let st = sample(&Nan, &UvShader, &mut rec, &o).unwrap();
        match mode {
            // The thesis's mode drops a piece with a point that maps to nothing: here the
            // root.
            SplitMode::FourWay => {
                assert_eq!(st.non_finite, 1);
                assert_eq!(st.sent, 0);
            }
            // The default mode splits on and keeps the part that maps (u ≤ 0.3).
            SplitMode::Optimised => {
                assert!(st.non_finite > 0 && st.sent > 0);
                assert!(rec.uv().iter().all(|&(u, _)| u <= 0.3));
            }
        }
    }
}
