//! The reconstruction filters `MakeTexture` can name, as RISpec's `PixelFilter` defines
//! them (box, triangle, catmull-rom, b-spline, gaussian, sinc, with widths `swidth` ×
//! `twidth`), used separably to make each MIP level from the one below.
//!
//! A filter here is a weight of the offset from a sample's centre, in units of the
//! *coarser* level's texels, with `width` its full support; so a "box" of width 1 averages
//! exactly the 2 × 2 texels under each coarse texel.

use std::f64::consts::PI;

/// A separable filter function.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Filter {
    #[default]
    Box,
    Triangle,
    CatmullRom,
    BSpline,
    Gaussian,
    Sinc,
}

impl Filter {
    /// The filter a RIB string names ("box", "triangle", "catmull-rom", "b-spline",
    /// "gaussian", "sinc"; the `Ri...Filter` spellings are accepted too).
    pub fn parse(name: &str) -> Option<Filter> {
        let n = name.to_ascii_lowercase();
        let n = n.trim_start_matches("ri").trim_end_matches("filter");
        match n {
            "box" => Some(Filter::Box),
            "triangle" => Some(Filter::Triangle),
            "catmull-rom" | "catmullrom" => Some(Filter::CatmullRom),
            "b-spline" | "bspline" => Some(Filter::BSpline),
            "gaussian" => Some(Filter::Gaussian),
            "sinc" => Some(Filter::Sinc),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Filter::Box => "box",
            Filter::Triangle => "triangle",
            Filter::CatmullRom => "catmull-rom",
            Filter::BSpline => "b-spline",
            Filter::Gaussian => "gaussian",
            Filter::Sinc => "sinc",
        }
    }

    /// The weight at offset `x` for a filter of full support `width` (> 0). Zero outside
    /// `|x| ≤ width / 2`.
    pub fn weight(self, x: f64, width: f64) -> f64 {
        let half = width / 2.0;
        if x.abs() > half || half <= 0.0 {
            return 0.0;
        }
        match self {
            Filter::Box => 1.0,
            Filter::Triangle => 1.0 - x.abs() / half,
            // The spec's Gaussian: exp(−2 (2x/width)²), whose value at the edge is e⁻².
            Filter::Gaussian => (-2.0 * (x / half).powi(2)).exp(),
            // Both cubics have support 4 in their own units; stretch it over the width.
            Filter::CatmullRom => {
                let u = (x / half * 2.0).abs();
                if u < 1.0 {
                    (3.0 * u * u * u - 5.0 * u * u + 2.0) / 2.0
                } else {
                    (-u * u * u + 5.0 * u * u - 8.0 * u + 4.0) / 2.0
                }
            }
            Filter::BSpline => {
                let u = (x / half * 2.0).abs();
                if u < 1.0 {
                    (3.0 * u * u * u - 6.0 * u * u + 4.0) / 6.0
                } else {
                    let v = 2.0 - u;
                    v * v * v / 6.0
                }
            }
            // A windowless sinc truncated at the width, as the spec's RiSincFilter.
            Filter::Sinc => {
                if x.abs() < 1e-9 {
                    1.0
                } else {
                    (PI * x).sin() / (PI * x)
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes() {
        assert_eq!(Filter::Box.weight(0.49, 1.0), 1.0);
        assert_eq!(Filter::Box.weight(0.51, 1.0), 0.0);
        assert_eq!(Filter::Triangle.weight(0.5, 2.0), 0.5);
        assert!((Filter::Gaussian.weight(1.0, 2.0) - (-2.0f64).exp()).abs() < 1e-12);
        assert_eq!(Filter::CatmullRom.weight(0.0, 4.0), 1.0);
        assert!(Filter::CatmullRom.weight(1.0, 4.0).abs() < 1e-12);
        assert!((Filter::BSpline.weight(0.0, 4.0) - 2.0 / 3.0).abs() < 1e-12);
        assert!(Filter::Sinc.weight(1.0, 4.0).abs() < 1e-12);
    }

    #[test]
    fn names_round_trip() {
        for f in [
            Filter::Box,
            Filter::Triangle,
            Filter::CatmullRom,
            Filter::BSpline,
            Filter::Gaussian,
            Filter::Sinc,
        ] {
            assert_eq!(Filter::parse(f.name()), Some(f));
        }
        assert_eq!(Filter::parse("RiGaussianFilter"), Some(Filter::Gaussian));
        assert_eq!(Filter::parse("lanczos"), None);
    }
}
