//! `floor` without a library call.
//!
//! Why: the workspace builds for the baseline x86-64 target, which has no SSE4.1 `roundss`,
//! so `f32::floor` and `f64::floor` are calls into libm, several per point and per polygon
//! on Step 6's hot paths. These give the same value as `floor` for every input (signed
//! zero, infinities and NaN included).

/// `v.floor()`.
#[inline(always)]
pub(crate) fn floor_f32(v: f32) -> f32 {
    // From 2^23 on every f32 is an integer (and NaN, ±∞ fail the test and pass through).
    if v.abs() < 8_388_608.0 {
        let t = v as i32 as f32;
        (if t > v { t - 1.0 } else { t }).copysign(v)
    } else {
        v
    }
}

/// `v.floor()`.
#[inline(always)]
pub(crate) fn floor_f64(v: f64) -> f64 {
    // From 2^52 on every f64 is an integer.
    if v.abs() < 4_503_599_627_370_496.0 {
        let t = v as i64 as f64;
        (if t > v { t - 1.0 } else { t }).copysign(v)
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_floor_bit_for_bit() {
        let mut vals: Vec<f32> = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            -1.5,
            2.999_999_8,
            -2.999_999_8,
            8_388_607.5,
            -8_388_607.5,
            8_388_608.0,
            -8_388_609.0,
            1e30,
            -1e30,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            f32::INFINITY,
            f32::NEG_INFINITY,
        ];
        // A sweep across pixel coordinates and their neighbourhood of integers.
        vals.extend((-4000..4000).map(|k| k as f32 * 0.37 - 0.25));
        vals.extend(
            (-100i32..100).map(|k| f32::from_bits(3.0f32.to_bits().wrapping_add_signed(k))),
        );
        for v in vals {
            assert_eq!(floor_f32(v).to_bits(), v.floor().to_bits(), "{v}");
            let d = f64::from(v) * 1.000_000_1;
            assert_eq!(floor_f64(d).to_bits(), d.floor().to_bits(), "{d}");
        }
        for d in [
            4_503_599_627_370_495.5,
            -4_503_599_627_370_495.5,
            1e300,
            -0.0,
        ] {
            assert_eq!(floor_f64(d).to_bits(), d.floor().to_bits(), "{d}");
        }
        assert!(floor_f32(f32::NAN).is_nan() && floor_f64(f64::NAN).is_nan());
    }
}
