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
//! `float texture` reads the map's first channel ([`float_texture`]). `calculatenormal` is
//! computed as the [`crate::displacement`] module describes, with `dD/du = amplitude ·
//! (∂T/∂s · ds/du + ∂T/∂t · dt/du)` (and likewise for v) from [`texture_gradient`]; both
//! are batch lookups. They are bilinear on the map's finest level, not filtered over the
//! point's footprint as surface colour lookups are: a displacement that depended on the
//! shading spacing would move the shared edge of two pieces shaded at different rates to
//! two places, and crack the surface. With no texture, or
//! one that cannot be loaded (warned about once by the library), nothing moves and `N`
//! is passed through.

use std::sync::Arc;

use crate::displacement::{
    DisplacementInput, DisplacementOutput, DisplacementShader, displace_along_normal,
    float_texture, texture_gradient,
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
                let value = float_texture(map, s.s, s.t);
                let [ts, tt] = texture_gradient(map, s.s, s.t);
                let d = |k: usize| {
                    let [dsdu, dtdu, dsdv, dtdv] = input.st_derivatives(k);
                    (
                        a * value[k],
                        a * (ts[k] * dsdu + tt[k] * dtdu),
                        a * (ts[k] * dsdv + tt[k] * dtdv),
                    )
                };
                displace_along_normal(&s, d, out);
            }
        }
    }

    /// 0 without a texture. With one, unknown: scanning a map for its largest value would
    /// read every tile of a file the texture cache loads on demand, so the bound is the
    /// `displacementbound` attribute's to give, as the spec has it.
    fn max_displacement(&self) -> Option<f32> {
        match self.texture {
            None => Some(0.0),
            Some(_) => None,
        }
    }
}
