//! The spec's `bumpy` displacement (RISpec 3.2 Appendix A): moves the surface along its
//! normal by a texture's value.
//!
//! ```text
//! displacement bumpy(float amplitude = 1; string texturename = "") {
//!     if (texturename != "") {
//!         float amp = amplitude * float texture(texturename, s, t);
//!         P += amp * normalize(N);
//!         N = calculatenormal(P);
//!     }
//! }
//! ```
//!
//! `float texture` reads the map's first channel. `calculatenormal` is computed as the
//! [`crate::displacement`] module describes, with `dD/du = amplitude · (∂T/∂s · ds/du +
//! ∂T/∂t · dt/du)` (and likewise for v) from [`texture_gradient`]. With no texture, or
//! one that cannot be loaded (warned about once by the library), nothing moves and `N`
//! is passed through.

use std::sync::Arc;

use crate::displacement::{
    DisplacementInput, DisplacementOutput, DisplacementShader, displace_along_normal,
    texture_gradient,
};
use crate::texture::Texture;

/// `bumpy`.
#[derive(Clone, Debug, PartialEq)]
pub struct Bumpy {
    pub amplitude: f32,
    /// The `texturename` as given (for diagnostics).
    pub texturename: String,
    /// The map, `None` when none was named or it could not be loaded (no displacement).
    pub texture: Option<Arc<Texture>>,
}

/// The largest magnitude of a map's first channel.
fn max_first_channel(map: &Texture) -> f32 {
    let mut m: f32 = 0.0;
    for j in 0..map.height() as i64 {
        for i in 0..map.width() as i64 {
            m = m.max(map.pixel(i, j)[0].abs());
        }
    }
    m
}

impl DisplacementShader for Bumpy {
    fn name(&self) -> &str {
        "bumpy"
    }

    fn displace(&self, input: &DisplacementInput<'_>, out: &mut DisplacementOutput<'_>) {
        let n = input.len();
        if input.validate().is_err() || out.validate(n).is_err() {
            return;
        }
        let s = input.shading;
        match self.texture.as_deref() {
            None => {
                for c in 0..3 {
                    out.p[c].copy_from_slice(s.p[c]);
                    out.n[c].copy_from_slice(s.n[c]);
                }
            }
            Some(map) => {
                let a = self.amplitude;
                let d = |k: usize| {
                    let (sk, tk) = (s.s[k], s.t[k]);
                    let value = map.lookup(sk, tk)[0];
                    let (ts, tt) = texture_gradient(map, sk, tk);
                    let [dsdu, dtdu, dsdv, dtdv] = input.st_derivatives(k);
                    (
                        a * value,
                        a * (ts * dsdu + tt * dtdu),
                        a * (ts * dsdv + tt * dtdv),
                    )
                };
                displace_along_normal(&s, d, out);
            }
        }
    }

    fn max_displacement(&self) -> Option<f32> {
        Some(
            self.texture
                .as_deref()
                .map_or(0.0, |m| self.amplitude.abs() * max_first_channel(m)),
        )
    }
}
