//! MIP maps: the pyramid of ever-halved images a filtered lookup picks its level from.
//!
//! Each level is made from the one below by separable resampling with the requested
//! [`Filter`] and widths, honouring the wrap mode of each direction (so a periodic map's
//! coarse levels tile as the map does, and a black-bordered one darkens at its edge).
//! Sides halve, rounding down, until both reach 1; a side already 1 is left alone rather
//! than blurred. The widths are in units of the coarser level's texels (see [`Filter`]),
//! so the default box of width 1 makes every texel the exact mean of the 2 × 2 below it.

use crate::filter::Filter;
use crate::image::Image;
use crate::wrap::Wrap;

/// How the levels of a pyramid are made and how its edges behave.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MipSpec {
    pub swrap: Wrap,
    pub twrap: Wrap,
    pub filter: Filter,
    pub swidth: f32,
    pub twidth: f32,
}

impl Default for MipSpec {
    /// Periodic in both directions, box filter of width 1 (exact 2 × 2 means).
    fn default() -> MipSpec {
        MipSpec {
            swrap: Wrap::Periodic,
            twrap: Wrap::Periodic,
            filter: Filter::Box,
            swidth: 1.0,
            twidth: 1.0,
        }
    }
}

/// The sizes of every level of a `width × height` pyramid, finest first.
pub fn level_sizes(width: usize, height: usize) -> Vec<(usize, usize)> {
    let mut sizes = vec![(width.max(1), height.max(1))];
    while let Some(&(w, h)) = sizes.last() {
        if w == 1 && h == 1 {
            break;
        }
        sizes.push(((w / 2).max(1), (h / 2).max(1)));
    }
    sizes
}

/// The whole pyramid of `image`, level 0 being the image itself.
pub fn build_pyramid(image: &Image, spec: &MipSpec) -> Vec<Image> {
    let sizes = level_sizes(image.width(), image.height());
    let mut levels = vec![image.clone()];
    for &(w, h) in &sizes[1..] {
        let below = levels.last().unwrap_or(image);
        levels.push(resample(below, w, h, spec));
    }
    levels
}

/// The source texels and weights that make each of `m` outputs from `n` inputs.
fn taps(n: usize, m: usize, filter: Filter, width: f32, wrap: Wrap) -> Vec<Vec<(usize, f32)>> {
    let scale = n as f64 / m as f64;
    let width = if width.is_finite() && width > 0.0 {
        width as f64
    } else {
        1.0
    };
    let half = width / 2.0 * scale;
    (0..m)
        .map(|i| {
            let c = (i as f64 + 0.5) * scale;
            let lo = (c - half - 0.5).floor() as i64;
            let hi = (c + half - 0.5).ceil() as i64;
            let mut taps = Vec::new();
            let mut total = 0.0;
            for j in lo..=hi {
                let w = filter.weight((j as f64 + 0.5 - c) / scale, width);
                if w == 0.0 {
                    continue;
                }
                // A black texel still counts in the normalisation: it darkens the edge.
                total += w;
                if let Some(src) = wrap.index(j, n) {
                    taps.push((src, w));
                }
            }
            if total.abs() < 1e-12 {
                // Degenerate (a sinc whose lobes cancel): the nearest texel.
                let nearest = wrap.index(c.floor() as i64, n);
                return nearest.map(|s| vec![(s, 1.0)]).unwrap_or_default();
            }
            taps.into_iter()
                .map(|(s, w)| (s, (w / total) as f32))
                .collect()
        })
        .collect()
}

/// `image` resampled to `w × h` with the spec's filter; an axis whose size does not
/// change is copied, not filtered.
pub fn resample(image: &Image, w: usize, h: usize, spec: &MipSpec) -> Image {
    let c = image.channels();
    let (sw, sh) = (image.width(), image.height());
    let src = image.data();
    // Horizontal pass: sw → w columns, sh rows.
    let horiz: Vec<f32> = if w == sw {
        src.to_vec()
    } else {
        let taps = taps(sw, w, spec.filter, spec.swidth, spec.swrap);
        let mut out = vec![0.0; w * sh * c];
        for y in 0..sh {
            for (x, t) in taps.iter().enumerate() {
                let o = (y * w + x) * c;
                for &(sx, wt) in t {
                    let s = (y * sw + sx) * c;
                    for k in 0..c {
                        out[o + k] += wt * src[s + k];
                    }
                }
            }
        }
        out
    };
    // Vertical pass: sh → h rows.
    let data = if h == sh {
        horiz
    } else {
        let taps = taps(sh, h, spec.filter, spec.twidth, spec.twrap);
        let mut out = vec![0.0; w * h * c];
        for (y, t) in taps.iter().enumerate() {
            for &(sy, wt) in t {
                for x in 0..w {
                    let o = (y * w + x) * c;
                    let s = (sy * w + x) * c;
                    for k in 0..c {
                        out[o + k] += wt * horiz[s + k];
                    }
                }
            }
        }
        out
    };
    // The sizes are consistent by construction; keep the input rather than panic.
    Image::new(w, h, c, image.depth(), data).unwrap_or_else(|| image.clone())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::image::Depth;

    fn checker(n: usize) -> Image {
        let data = (0..n * n)
            .map(|k| {
                if (k % n + k / n).is_multiple_of(2) {
                    1.0
                } else {
                    0.0
                }
            })
            .collect();
        Image::new(n, n, 1, Depth::F32, data).unwrap()
    }

    #[test]
    fn sizes_halve_down_to_one() {
        assert_eq!(level_sizes(8, 2), vec![(8, 2), (4, 1), (2, 1), (1, 1)]);
        assert_eq!(level_sizes(5, 5), vec![(5, 5), (2, 2), (1, 1)]);
        assert_eq!(level_sizes(1, 1), vec![(1, 1)]);
    }

    #[test]
    fn a_checkerboard_averages_to_its_mean_at_every_coarser_level() {
        for filter in [
            Filter::Box,
            Filter::Triangle,
            Filter::Gaussian,
            Filter::CatmullRom,
        ] {
            let spec = MipSpec {
                filter,
                swidth: 2.0,
                twidth: 2.0,
                ..MipSpec::default()
            };
            let levels = build_pyramid(&checker(16), &spec);
            assert_eq!(levels.len(), 5);
            for level in &levels[1..] {
                // A symmetric filter over whole periods of a periodic checkerboard.
                for v in level.data() {
                    assert!((v - 0.5).abs() < 1e-5, "{filter:?}: {v}");
                }
            }
        }
    }

    #[test]
    fn a_box_of_width_one_is_the_exact_2x2_mean() {
        let img = Image::new(2, 2, 1, Depth::F32, vec![0.0, 1.0, 2.0, 5.0]).unwrap();
        let levels = build_pyramid(&img, &MipSpec::default());
        assert_eq!(levels[1].data(), &[2.0]);
    }

    #[test]
    fn clamp_and_black_differ_at_the_edge() {
        // A constant 1 image, 4 wide, blurred by a wide triangle: clamp keeps 1, black
        // darkens every texel that reaches past the edge.
        let img = Image::filled(4, 1, &[1.0]).unwrap();
        let spec = |wrap| MipSpec {
            swrap: wrap,
            filter: Filter::Triangle,
            swidth: 2.0,
            ..MipSpec::default()
        };
        let clamp = resample(&img, 2, 1, &spec(Wrap::Clamp));
        let black = resample(&img, 2, 1, &spec(Wrap::Black));
        assert!(clamp.data().iter().all(|v| (v - 1.0).abs() < 1e-6));
        // Output texel 0 centred at source 1.0, taps at −0.5 (black) .. 2.5: weights of
        // offsets (j + ½ − 1)/2 for j = −1..=2 under a triangle of half-width 1: 0.25,
        // 0.75, 0.75, 0.25 → (0.75 + 0.75 + 0.25)/2 = 0.875.
        assert!((black.data()[0] - 0.875).abs() < 1e-6, "{:?}", black.data());
    }
}
