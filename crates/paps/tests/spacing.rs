//! The u-v spacing (`ShadeIn::du`, `dv`) given with every shaded point, in all three
//! samplers, against the sizes each one's construction gives by hand.

mod common;

use common::{Disk, PoleSphere, Recorder, SpacingShader, Square};
use paps::{Options, SplitMode, UniformGrid, sample, sample_uniform};

fn opts(mode: SplitMode, frame: (u32, u32)) -> Options {
    Options {
        shading_rate: 1.0,
        pixel_samples: (2.0, 2.0),
        frame,
        mode,
        ..Options::default()
    }
}

/// The 64-pixel square (see tests/optimised.rs): the root's corners have spacing 1, the
/// five points of its four-way split ½ (the children's size), and each quarter dices into
/// 32 × 32 shading intervals over ½ × ½ of u-v: du = dv = 1/64 everywhere else.
#[test]
fn optimised_dice_spacing_is_its_shading_cell() {
    let sq = Square {
        x0: 8.0,
        y0: 8.0,
        size: 64.0,
    };
    let sh = SpacingShader::default();
    let st = sample(
        &sq,
        &sh,
        &mut Recorder::default(),
        &opts(SplitMode::Optimised, (80, 80)),
    )
    .unwrap();
    let seen = sh.take();
    assert_eq!(seen.len() as u64, st.shaded);
    let count = |d: f64| seen.iter().filter(|s| s[2] == d && s[3] == d).count();
    assert_eq!(count(1.0), 4);
    assert_eq!(count(0.5), 5);
    assert_eq!(count(1.0 / 64.0), seen.len() - 9);
    // Every dice point lies on its 1/64 lattice.
    for s in seen.iter().filter(|s| s[2] < 0.5) {
        assert_eq!((s[0] * 64.0).fract(), 0.0, "{s:?}");
        assert_eq!((s[1] * 64.0).fract(), 0.0, "{s:?}");
    }
}

#[test]
fn uniform_spacing_is_the_grid_step() {
    let sq = Square {
        x0: 0.0,
        y0: 0.0,
        size: 10.0,
    };
    let sh = SpacingShader::default();
    let grid = UniformGrid { nu: 10, nv: 5 };
    let o = opts(SplitMode::Optimised, (10, 10));
    sample_uniform(&sq, &sh, &mut Recorder::default(), grid, &o).unwrap();
    let seen = sh.take();
    assert_eq!(seen.len(), 50);
    assert!(seen.iter().all(|s| s[2] == 1.0 / 9.0 && s[3] == 0.25));
}

/// Four-way: a midpoint of a level-l piece has spacing 2^-(l+1) both ways, and lies on
/// that dyadic lattice.
#[test]
fn four_way_spacing_is_the_childrens_size() {
    let disk = Disk {
        cx: 20.0,
        cy: 20.0,
        r: 12.0,
        power: 1,
    };
    let sh = SpacingShader::default();
    let st = sample(
        &disk,
        &sh,
        &mut Recorder::default(),
        &opts(SplitMode::FourWay, (40, 40)),
    )
    .unwrap();
    let seen = sh.take();
    assert_eq!(seen.len() as u64, st.shaded);
    assert!(seen.len() > 100);
    let mut levels = std::collections::BTreeSet::new();
    for s in &seen {
        let [u, v, du, dv] = *s;
        assert_eq!(du, dv, "{s:?}");
        let level = -du.log2();
        assert_eq!(level.fract(), 0.0, "{s:?}: not a power of two");
        assert_eq!((u / du).fract(), 0.0, "{s:?}");
        assert_eq!((v / dv).fract(), 0.0, "{s:?}");
        levels.insert(level as i32);
    }
    assert!(levels.len() > 3, "{levels:?}");
}

/// On a sphere seen from its pole, the pole rows are shaded at their ends only and the
/// shorter rows sparsely: a shaded point's du is then its row's cell times the columns to
/// the next pick, so du · (the dice's shading columns) is a whole number ≥ 1, and it is
/// larger than one cell somewhere. Every shaded point's (u + du) stays inside the square.
#[test]
fn sparse_rows_widen_du() {
    let s = PoleSphere {
        cx: 20.0,
        cy: 20.0,
        r: 15.0,
    };
    let sh = SpacingShader::default();
    let mut rec = Recorder::default();
    sample(&s, &sh, &mut rec, &opts(SplitMode::Optimised, (40, 40))).unwrap();
    let seen = sh.take();
    let mut wide = 0;
    for x in &seen {
        let [u, v, du, dv] = *x;
        assert!(du > 0.0 && dv > 0.0 && du <= 1.0 && dv <= 1.0, "{x:?}");
        assert!(u + du <= 1.0 + 1e-12 || u == 1.0, "{x:?}");
        assert!(v + dv <= 1.0 + 1e-12 || v == 1.0, "{x:?}");
        wide += usize::from(du > 2.0 * dv && v < 0.1);
    }
    assert!(wide > 0, "no sparse row near the pole");
    // The colours of the points a sparse row did not shade are still exact (linear shader).
    assert!(rec.colour_error() < 1e-6, "{}", rec.colour_error());
}
