//! One sample's fragments composited front to back.
//!
//! `T` is the transmittance so far, `(1, 1, 1)` at first. Each fragment, nearest first, adds
//! `T ⊙ Ci` to the colour and `mean(T ⊙ Oi)` to alpha, then `T ⊙= 1 − Oi`; a matte fragment
//! (a holdout) adds nothing but still reduces `T`, so what it hides is cut out of both colour
//! and alpha. Compositing stops once every channel of `T` is at or below `1 − threshold`
//! (what is left could not show), and the opaque fragment, if the sample has one, comes last.

use super::fragments::{FragmentStore, Shade};

/// Adds one fragment under transmittance `t`.
#[inline]
fn over(shade: &Shade, t: &mut [f32; 3], rgba: &mut [f32; 4]) {
    if !shade.matte {
        for (c, (&ci, &ti)) in rgba.iter_mut().zip(shade.colour.iter().zip(t.iter())) {
            *c += ti * ci;
        }
        rgba[3] +=
            (t[0] * shade.opacity[0] + t[1] * shade.opacity[1] + t[2] * shade.opacity[2]) / 3.0;
    }
    for (ti, &oi) in t.iter_mut().zip(&shade.opacity) {
        *ti *= 1.0 - oi;
    }
}

/// The premultiplied colour and alpha of one sample, and the depth of its nearest fragment
/// (`INFINITY` where none). `order` is scratch space.
pub(crate) fn composite_sample(
    store: &FragmentStore,
    sample: usize,
    threshold: [f32; 3],
    order: &mut Vec<(f32, u32)>,
) -> ([f32; 4], f32) {
    let depth = store.visible(sample, order);
    let stop = threshold.map(|h| 1.0 - h);
    let done = |t: &[f32; 3]| t.iter().zip(&stop).all(|(&ti, &s)| ti <= s);
    let mut t = [1.0f32; 3];
    let mut rgba = [0.0f32; 4];
    for &(_, index) in order.iter() {
        if done(&t) {
            return (rgba, depth);
        }
        over(store.shade(index), &mut t, &mut rgba);
    }
    if let Some((_, shade)) = store.opaque(sample) {
        if !done(&t) {
            over(&shade, &mut t, &mut rgba);
        }
    }
    (rgba, depth)
}
