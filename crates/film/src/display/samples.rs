//! Turning a float image into the interleaved sample values a driver stores: exposure on
//! colour, then the colour or depth `Quantize`, per channel of the display mode.

use crate::image::{Channel, FloatImage};
use crate::quantize::Quantize;

use super::OutputSettings;

/// The storage type of one sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum SampleKind {
    U8,
    U16,
    U32,
    F32,
}

impl SampleKind {
    /// The integer storage an integer quantization needs.
    pub(super) fn for_quantize(q: &Quantize) -> Self {
        if q.is_float() {
            Self::F32
        } else if q.max <= 0xFF {
            Self::U8
        } else if q.max <= 0xFFFF {
            Self::U16
        } else {
            Self::U32
        }
    }

    /// Largest storable integer (unused for float).
    pub(super) fn max_value(self) -> f64 {
        match self {
            Self::U8 => 255.0,
            Self::U16 => 65535.0,
            Self::U32 => f64::from(u32::MAX),
            Self::F32 => f64::MAX,
        }
    }
}

/// The quantization that applies to a channel.
pub(super) fn quantize_for(channel: Channel, s: &OutputSettings) -> Quantize {
    if channel == Channel::Z {
        s.depth
    } else {
        s.color
    }
}

/// Interleaved values, pixel by pixel, channel by channel. With `float`, values are the
/// exposed floats; otherwise each is quantized by its channel's `Quantize` (or by `force`
/// when given, for drivers that cannot store what was asked).
pub(super) fn values<'a>(
    image: &'a FloatImage,
    channels: &'a [Channel],
    s: &'a OutputSettings,
    float: bool,
    force: Option<Quantize>,
) -> impl Iterator<Item = f64> + 'a {
    // An iterator, not a vector: an 8K frame's samples as f64 would take a gigabyte
    // beside the image; each driver collects them straight into its own sample type.
    let w = image.width().max(1);
    (0..image.len()).flat_map(move |p| {
        let (x, y) = ((p as u32) % w, (p as u32) / w);
        channels.iter().enumerate().map(move |(k, &ch)| {
            let mut v = image.channel(p, ch);
            if matches!(ch, Channel::R | Channel::G | Channel::B) {
                v = s.exposure.apply(v);
            }
            if float {
                f64::from(v)
            } else {
                force
                    .unwrap_or_else(|| quantize_for(ch, s))
                    .apply(v, x, y, k as u32)
            }
        })
    })
}

/// Clamps to the storage range and converts.
pub(super) fn to_int<T: TryFrom<u64> + Default>(v: f64, kind: SampleKind) -> T {
    let c = if v.is_nan() {
        0.0
    } else {
        v.clamp(0.0, kind.max_value())
    };
    T::try_from(c.round() as u64).unwrap_or_default()
}
