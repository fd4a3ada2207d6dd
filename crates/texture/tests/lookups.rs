//! Filtered lookups with answers worked out by hand: constants, means, wrap modes, blur,
//! channel selection, and anisotropic footprints.

use texture::{
    Depth, Filter, Footprint, FootprintBuf, Image, LookupOptions, MipSpec, Texture, Wrap,
};

fn checker(n: usize, cell: usize) -> Image {
    let data = (0..n * n)
        .map(|k| {
            if ((k % n) / cell + (k / n) / cell).is_multiple_of(2) {
                1.0
            } else {
                0.0
            }
        })
        .collect();
    Image::new(n, n, 1, Depth::F32, data).unwrap()
}

/// One lookup of channel 0 with axes `a`, `b`.
fn look(tex: &Texture, s: f32, t: f32, a: (f32, f32), b: (f32, f32), opts: &LookupOptions) -> f32 {
    let fp = Footprint {
        s: &[s],
        t: &[t],
        dsdx: &[a.0],
        dtdx: &[a.1],
        dsdy: &[b.0],
        dtdy: &[b.1],
    };
    let mut out = [0.0];
    tex.lookup_footprint(&fp, opts, &mut [&mut out[..]]);
    out[0]
}

#[test]
fn a_constant_texture_is_its_constant_at_every_level_and_anywhere() {
    let img = Image::filled(37, 21, &[0.3, 0.6, 0.9]).unwrap();
    for filter in [
        Filter::Box,
        Filter::Gaussian,
        Filter::CatmullRom,
        Filter::Sinc,
    ] {
        let tex = Texture::from_image(
            &img,
            &MipSpec {
                filter,
                swidth: 2.0,
                twidth: 2.0,
                ..MipSpec::default()
            },
        );
        for size in [0.0, 0.01, 0.1, 0.4, 1.0, 5.0] {
            for &(s, t) in &[(0.0, 0.0), (0.33, 0.71), (-3.2, 8.9)] {
                let fp = FootprintBuf::from_corners(
                    [&[s], &[s + size], &[s], &[s + size]],
                    [&[t], &[t], &[t + size * 0.3], &[t + size * 0.3]],
                );
                let mut out = [[0.0f32; 1]; 3];
                let [r, g, b] = &mut out;
                tex.lookup_footprint(&fp.view(), &LookupOptions::default(), &mut [r, g, b]);
                let got = [out[0][0], out[1][0], out[2][0]];
                for (x, want) in got.iter().zip([0.3, 0.6, 0.9]) {
                    assert!(
                        (x - want).abs() < 1e-4,
                        "{filter:?} size {size} at ({s},{t}): {got:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn a_footprint_over_the_whole_texture_is_its_mean() {
    // 64×64 checkerboard of 4-texel cells (mean ½) and a 64×32 gradient (mean of 0..63/63).
    let tex = Texture::from_image(&checker(64, 4), &MipSpec::default());
    let o = LookupOptions::default();
    assert!((look(&tex, 0.5, 0.5, (1.0, 0.0), (0.0, 1.0), &o) - 0.5).abs() < 1e-5);
    // Magnified, the same texture shows its cells.
    assert_eq!(
        look(&tex, 0.5 / 64.0, 0.5 / 64.0, (0.0, 0.0), (0.0, 0.0), &o),
        1.0
    );
    assert_eq!(
        look(&tex, 4.5 / 64.0, 0.5 / 64.0, (0.0, 0.0), (0.0, 0.0), &o),
        0.0
    );
    let grad = Image::new(
        64,
        32,
        1,
        Depth::F32,
        (0..64 * 32).map(|k| (k % 64) as f32 / 63.0).collect(),
    )
    .unwrap();
    let tex = Texture::from_image(&grad, &MipSpec::default());
    let got = look(&tex, 0.5, 0.5, (1.0, 0.0), (0.0, 1.0), &o);
    assert!((got - 0.5).abs() < 1e-5, "{got}");
}

#[test]
fn blur_and_width_widen_the_filter() {
    let tex = Texture::from_image(&checker(64, 1), &MipSpec::default());
    let centre = 0.5 / 64.0;
    // A point lookup at a texel centre is the texel; a blur of the whole texture is the mean.
    assert_eq!(
        look(
            &tex,
            centre,
            centre,
            (0.0, 0.0),
            (0.0, 0.0),
            &LookupOptions::default()
        ),
        1.0
    );
    let blur = LookupOptions {
        blur: 1.0,
        ..LookupOptions::default()
    };
    assert!((look(&tex, centre, centre, (0.0, 0.0), (0.0, 0.0), &blur) - 0.5).abs() < 1e-5);
    // A footprint of ⅛ texel, scaled 512 times by "width", covers the whole map.
    let wide = LookupOptions {
        swidth: 512.0,
        twidth: 512.0,
        ..LookupOptions::default()
    };
    let tiny = 1.0 / 512.0;
    assert!((look(&tex, 0.5, 0.5, (tiny, 0.0), (0.0, tiny), &wide) - 0.5).abs() < 1e-5);
}

#[test]
fn periodic_clamp_and_black_at_the_edges() {
    // A 4×1 ramp 0, 1/3, 2/3, 1 (as a 4×4 image, rows equal).
    let ramp: Vec<f32> = (0..16).map(|k| (k % 4) as f32 / 3.0).collect();
    let img = Image::new(4, 4, 1, Depth::F32, ramp).unwrap();
    let o = LookupOptions::default();
    let at = |wrap: Wrap, s: f32| {
        let tex = Texture::from_image(
            &img,
            &MipSpec {
                swrap: wrap,
                twrap: wrap,
                ..MipSpec::default()
            },
        );
        look(&tex, s, 0.5, (0.0, 0.0), (0.0, 0.0), &o)
    };
    // s = 0 is halfway between texel 0's centre and its left neighbour.
    assert!(
        (at(Wrap::Periodic, 0.0) - 0.5).abs() < 1e-6,
        "between 0 and 1 (wrapped)"
    );
    assert_eq!(at(Wrap::Clamp, 0.0), 0.0);
    assert_eq!(at(Wrap::Black, 0.0), 0.0);
    assert!((at(Wrap::Periodic, 1.0) - 0.5).abs() < 1e-6);
    assert_eq!(at(Wrap::Clamp, 1.0), 1.0);
    assert!(
        (at(Wrap::Black, 1.0) - 0.5).abs() < 1e-6,
        "half the last texel, half black"
    );
    // Far outside: periodic repeats, clamp holds the edge, black is black.
    assert!((at(Wrap::Periodic, 2.375) - 1.0 / 3.0).abs() < 1e-6);
    assert_eq!(at(Wrap::Clamp, 7.0), 1.0);
    assert_eq!(at(Wrap::Black, 7.0), 0.0);
    assert_eq!(at(Wrap::Black, -0.5), 0.0);
}

#[test]
fn channels_first_channel_and_fill() {
    let tex = Texture::constant(&[0.1, 0.2]).unwrap();
    let opts = LookupOptions {
        first_channel: 1,
        fill: 0.75,
        ..LookupOptions::default()
    };
    let (mut a, mut b, mut c) = ([0.0; 2], [0.0; 2], [0.0; 2]);
    tex.lookup_points(
        &[0.5, 0.1],
        &[0.5, 0.9],
        &opts,
        &mut [&mut a[..], &mut b[..], &mut c[..]],
    );
    assert!(a.iter().all(|v| (v - 0.2).abs() < 1e-6), "{a:?}");
    assert_eq!(b, [0.75, 0.75]);
    assert_eq!(c, [0.75, 0.75]);
}

#[test]
fn an_anisotropic_footprint_blurs_along_its_stretch_only() {
    // Vertical stripes one texel wide, 64×64. A footprint long in t and thin in s keeps the
    // stripe; the same footprint long in s averages it to ½.
    let data: Vec<f32> = (0..64 * 64).map(|k| ((k % 64) % 2) as f32).collect();
    let tex = Texture::from_image(
        &Image::new(64, 64, 1, Depth::F32, data).unwrap(),
        &MipSpec::default(),
    );
    let o = LookupOptions::default();
    let s = 1.5 / 64.0; // centre of stripe 1 (value 1)
    // 8 texels by 1: within the eight probes, so level 0 and exact.
    let along_t = look(&tex, s, 0.5, (0.0, 8.0 / 64.0), (1.0 / 64.0, 0.0), &o);
    assert!((along_t - 1.0).abs() < 1e-5, "{along_t}");
    let along_s = look(&tex, s, 0.5, (8.0 / 64.0, 0.0), (0.0, 1.0 / 64.0), &o);
    assert!((along_s - 0.5).abs() < 1e-5, "{along_s}");
    // Plain trilinear filtering of the first footprint would pick level 3 (8 texels) and
    // return ½: the stripe is kept only because the probes follow the stretch. Past eight
    // to one the minor extent is widened: 32 by 1 reads level 2, the stripes averaged.
    let very = look(&tex, s, 0.5, (0.0, 0.5), (1.0 / 64.0, 0.0), &o);
    assert!((very - 0.5).abs() < 1e-5, "{very}");
}

#[test]
fn bad_coordinates_and_short_slices_do_not_panic() {
    let tex = Texture::from_image(&checker(8, 1), &MipSpec::default());
    let fp = Footprint {
        s: &[f32::NAN, 1e30, -1e30, 0.5],
        t: &[f32::INFINITY, 0.5, 0.5],
        dsdx: &[f32::NAN, 1e30, 0.0],
        dtdx: &[0.0; 3],
        dsdy: &[0.0; 3],
        dtdy: &[f32::NEG_INFINITY, 0.0, 0.0],
    };
    let mut out = [9.0f32; 4];
    tex.lookup_footprint(&fp, &LookupOptions::default(), &mut [&mut out[..]]);
    assert!(out[..3].iter().all(|v| v.is_finite()), "{out:?}");
    assert_eq!(out[3], 9.0, "past the shortest slice: untouched");
}
