//! The spec's `paintedplastic` (RISpec 3.2 Appendix A): plastic whose surface colour is
//! multiplied by a texture map at (s, t).
//!
//! ```text
//! surface paintedplastic(float Ka = 1, Kd = .5, Ks = .5, roughness = .1;
//!                        color specularcolor = 1; string texturename = "") {
//!     normal Nf = faceforward(normalize(N), I); vector V = -normalize(I);
//!     Oi = Os;
//!     Ci = Os * (Cs * color texture(texturename, s, t) * (Ka*ambient() + Kd*diffuse(Nf))
//!                + specularcolor * Ks*specular(Nf, V, roughness)); }
//! ```
//!
//! With no `texturename` the texture factor is 1 (Pixar's `paintedplastic.sl` writes
//! `Ct = 1` for that case), so the shader is plastic. A named texture that cannot be
//! loaded warns once and reads as black, as issue 4 asks of missing textures: only the
//! highlight is left.
//!
//! The lookup is filtered over each point's footprint as texture_mapper's is: centred on
//! `(s, t)` with axes `(du, 0)` and `(0, dv)` — exact for the default `s = u`, `t = v`,
//! a first approximation otherwise (the batch carries no `∂(s,t)/∂(u,v)`); bilinear on the
//! finest level where `du` and `dv` are 0.

use std::sync::Arc;

use crate::batch::{ShadingInput, ShadingOutput};
use crate::light::LightShader;
use crate::params::Params;
use crate::standard::{Plastic, roughness};
use crate::surface::{SurfaceShader, checked_len, mut3, zeros3};
use crate::texture::Texture;

/// `paintedplastic`: plastic with `Cs · texture(texturename, s, t)` as the surface colour.
#[derive(Clone, Debug, PartialEq)]
pub struct PaintedPlastic {
    pub plastic: Plastic,
    /// The `texturename` as given (for diagnostics).
    pub texturename: String,
    /// The map (black when it could not be loaded), `None` when none was named (a factor
    /// of 1).
    pub texture: Option<Arc<Texture>>,
}

impl PaintedPlastic {
    /// Plastic's own parameters (the texture is the library's to resolve).
    pub(crate) fn plastic_params(p: &mut Params<'_>) -> Plastic {
        let d = Plastic::default();
        Plastic {
            ks: p.float("Ks", d.ks),
            kd: p.float("Kd", d.kd),
            ka: p.float("Ka", d.ka),
            roughness: roughness(p, "paintedplastic", d.roughness),
            specularcolor: p.color("specularcolor", [1.0; 3]).into(),
        }
    }
}

impl SurfaceShader for PaintedPlastic {
    fn name(&self) -> &str {
        "paintedplastic"
    }

    fn shade(
        &self,
        input: &ShadingInput<'_>,
        lights: &[Arc<dyn LightShader>],
        out: &mut ShadingOutput<'_>,
    ) {
        let Some(texture) = self.texture.as_deref() else {
            self.plastic.shade_tinted(input, lights, None, out);
            return;
        };
        let Some(n) = checked_len(input, out) else {
            return;
        };
        let mut tint = zeros3(n);
        crate::texture::lookup_at_points(texture, input, mut3(&mut tint));
        self.plastic.shade_tinted(input, lights, Some(&tint), out);
    }
}
