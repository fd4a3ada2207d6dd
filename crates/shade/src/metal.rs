//! The spec's metals (RISpec 3.2 Appendix A): `metal`, and `shinymetal`, which adds a
//! mirror reflection of the surroundings read from an environment map.
//!
//! ```text
//! surface metal(float Ka = 1, Ks = 1, roughness = .1) {
//!     normal Nf = faceforward(normalize(N), I); vector V = -normalize(I);
//!     Oi = Os; Ci = Os * Cs * (Ka*ambient() + Ks*specular(Nf, V, roughness)); }
//! surface shinymetal(float Ka = 1, Ks = 1, Kr = 1, roughness = .1; string texturename = "") {
//!     normal Nf = faceforward(normalize(N), I); vector V = -normalize(I);
//!     vector D = reflect(I, normalize(Nf));
//!     D = vtransform("current", "world", D);
//!     Oi = Os;
//!     Ci = Os * Cs * (Ka*ambient() + Ks*specular(Nf, V, roughness)
//!                     + Kr*color environment(texturename, D)); }
//! ```
//!
//! `reflect(I, N) = I − 2 (I·N) N`. With no `texturename`, or one that cannot be loaded
//! (warned about once by the library), the `Kr` term is 0 and shinymetal is metal. The
//! lookup itself is [`crate::environment::environment_lookup`], once per batch; "world" is
//! reached with the camera → world transformation the library was given
//! ([`crate::ShaderLibrary::with_world_to_camera`]).

use std::sync::Arc;

use glam::{Mat3, Vec3};

use crate::batch::{ShadingInput, ShadingOutput};
use crate::environment::environment_lookup;
use crate::light::{Illuminance, LightShader};
use crate::params::Params;
use crate::standard::{copy_os, roughness};
use crate::surface::{SurfaceShader, at, checked_len, mut3, nf, view_dir, view3, zeros3};
use crate::texture::Texture;

/// `reflect(I, N)`: `I` mirrored about the plane whose normal is the unit vector `n`.
pub fn reflect(i: Vec3, n: Vec3) -> Vec3 {
    i - 2.0 * i.dot(n) * n
}

/// `metal`: `Ci = Os · Cs · (Ka · ambient() + Ks · specular(Nf, V, roughness))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metal {
    pub ka: f32,
    pub ks: f32,
    pub roughness: f32,
}

impl Default for Metal {
    fn default() -> Self {
        Metal {
            ka: 1.0,
            ks: 1.0,
            roughness: 0.1,
        }
    }
}

impl Metal {
    pub(crate) fn from_params(p: &mut Params<'_>, shader: &str) -> Metal {
        let d = Metal::default();
        Metal {
            ka: p.float("Ka", d.ka),
            ks: p.float("Ks", d.ks),
            roughness: roughness(p, shader, d.roughness),
        }
    }

    /// Metal's formula plus `env(Nf)` (already multiplied by `Kr`), when it gives one,
    /// inside the bracket.
    fn shade_with(
        &self,
        input: &ShadingInput<'_>,
        lights: &[Arc<dyn LightShader>],
        env: impl FnOnce(&[Vec<f32>; 3]) -> Option<[Vec<f32>; 3]>,
        out: &mut ShadingOutput<'_>,
    ) {
        let Some(n) = checked_len(input, out) else {
            return;
        };
        let illum = Illuminance::gather(lights, input.p);
        let nf = nf(input);
        let v = view_dir(input);
        let mut amb = zeros3(n);
        let mut spec = zeros3(n);
        illum.ambient(mut3(&mut amb));
        illum.specular(view3(&nf), view3(&v), self.roughness, mut3(&mut spec));
        let env = env(&nf).unwrap_or_else(|| zeros3(n));
        copy_os(input, out);
        for c in 0..3 {
            let ci = out.ci[c].iter_mut().zip(input.os[c]).zip(input.cs[c]);
            let lit = amb[c].iter().zip(&spec[c]).zip(&env[c]);
            for (((ci, os), cs), ((a, s), e)) in ci.zip(lit) {
                *ci = os * cs * (self.ka * a + self.ks * s + e);
            }
        }
    }
}

impl SurfaceShader for Metal {
    fn name(&self) -> &str {
        "metal"
    }

    fn shade(
        &self,
        input: &ShadingInput<'_>,
        lights: &[Arc<dyn LightShader>],
        out: &mut ShadingOutput<'_>,
    ) {
        self.shade_with(input, lights, |_| None, out);
    }
}

/// `shinymetal`: metal plus `Kr · environment(texturename, D)`.
#[derive(Clone, Debug, PartialEq)]
pub struct ShinyMetal {
    pub metal: Metal,
    pub kr: f32,
    /// The `texturename` as given (for diagnostics).
    pub texturename: String,
    /// The environment map, `None` when none was named or it could not be loaded.
    pub environment: Option<Arc<Texture>>,
    /// Camera → world for directions (`vtransform("current", "world", ·)`).
    pub camera_to_world: Mat3,
}

impl SurfaceShader for ShinyMetal {
    fn name(&self) -> &str {
        "shinymetal"
    }

    fn shade(
        &self,
        input: &ShadingInput<'_>,
        lights: &[Arc<dyn LightShader>],
        out: &mut ShadingOutput<'_>,
    ) {
        let Some(map) = self.environment.as_deref() else {
            self.metal.shade_with(input, lights, |_| None, out);
            return;
        };
        let env = |nf: &[Vec<f32>; 3]| {
            let n = nf[0].len();
            // D = vtransform("world", reflect(I, Nf)) for every point, then one lookup.
            let mut d: [Vec<f32>; 3] = std::array::from_fn(|_| Vec::with_capacity(n));
            for k in 0..n {
                let w = self.camera_to_world * reflect(at(input.i, k), at(view3(nf), k));
                for (c, x) in d.iter_mut().zip(w.to_array()) {
                    c.push(x);
                }
            }
            let mut env = zeros3(n);
            environment_lookup(map, view3(&d), mut3(&mut env));
            for c in env.iter_mut().flatten() {
                *c *= self.kr;
            }
            Some(env)
        };
        self.metal.shade_with(input, lights, env, out);
    }
}
