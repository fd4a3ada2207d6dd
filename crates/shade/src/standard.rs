//! The untextured standard surfaces of RISpec 3.2 Appendix A but the metals, with the
//! spec's formulas written out per point, plus the usual default surface. The others have
//! modules of their own: [`crate::metal`] (metal, shinymetal) and [`crate::paintedplastic`],
//! which reuses plastic's formula here with a texture multiplying `Cs`.
//!
//! ```text
//! surface constant() { Oi = Os; Ci = Os * Cs; }
//! surface matte(float Ka = 1, Kd = 1) {
//!     normal Nf = faceforward(normalize(N), I);
//!     Oi = Os; Ci = Os * Cs * (Ka*ambient() + Kd*diffuse(Nf)); }
//! surface plastic(float Ks = .5, Kd = .5, Ka = 1, roughness = .1; color specularcolor = 1) {
//!     normal Nf = faceforward(normalize(N), I); vector V = -normalize(I);
//!     Oi = Os; Ci = Os * (Cs * (Ka*ambient() + Kd*diffuse(Nf))
//!                         + specularcolor * Ks*specular(Nf, V, roughness)); }
//! ```
//!
//! The default surface. RISpec leaves the shader used when no `Surface` was given to the
//! implementation. Pixar's own `defaultsurface.sl` (1988–89, shipped with PRMan, and kept
//! by Aqsis and K-3D as their default) "just colours the surface, doesn't even look at
//! lights":
//!
//! ```text
//! surface defaultsurface(float Kd = .8, Ka = .2) {
//!     float d = normalize(I) . normalize(N);
//!     Ci = Os * Cs * (Ka + Kd*d*d); Oi = Os; }
//! ```
//!
//! so a surface seen head-on is `Cs`, one seen edge-on `0.2 · Cs`, with no lights needed.
//! Squaring `d` makes the result independent of which way `N` points. It is also the
//! fallback for a surface name we do not know.

use std::sync::Arc;

use glam::Vec3;

use crate::batch::{ShadingInput, ShadingOutput};
use crate::light::{Illuminance, LightShader};
use crate::params::Params;
use crate::surface::{SurfaceShader, at, checked_len, mut3, nf, view_dir, view3, zeros3};

/// Writes `Oi = Os` for every point.
pub(crate) fn copy_os(input: &ShadingInput<'_>, out: &mut ShadingOutput<'_>) {
    for (o, os) in out.oi.iter_mut().zip(input.os) {
        for (o, os) in o.iter_mut().zip(os) {
            *o = *os;
        }
    }
}

/// `constant`: `Oi = Os`, `Ci = Os · Cs`; ignores lights.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Constant;

impl SurfaceShader for Constant {
    fn name(&self) -> &str {
        "constant"
    }

    fn shade(
        &self,
        input: &ShadingInput<'_>,
        _: &[Arc<dyn LightShader>],
        out: &mut ShadingOutput<'_>,
    ) {
        if checked_len(input, out).is_none() {
            return;
        }
        copy_os(input, out);
        for c in 0..3 {
            for ((ci, os), cs) in out.ci[c].iter_mut().zip(input.os[c]).zip(input.cs[c]) {
                *ci = os * cs;
            }
        }
    }
}

/// `ambient()` and `diffuse(Nf)` for a batch, each as three channels.
fn ambient_diffuse(nf: &[Vec<f32>; 3], illum: &Illuminance) -> ([Vec<f32>; 3], [Vec<f32>; 3]) {
    let n = illum.len();
    let mut amb = zeros3(n);
    let mut diff = zeros3(n);
    illum.ambient(mut3(&mut amb));
    illum.diffuse(view3(nf), mut3(&mut diff));
    (amb, diff)
}

/// `matte`: `Ci = Os · Cs · (Ka · ambient() + Kd · diffuse(Nf))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Matte {
    pub ka: f32,
    pub kd: f32,
}

impl Default for Matte {
    fn default() -> Self {
        Matte { ka: 1.0, kd: 1.0 }
    }
}

impl Matte {
    pub(crate) fn from_params(p: &mut Params<'_>) -> Matte {
        Matte {
            ka: p.float("Ka", 1.0),
            kd: p.float("Kd", 1.0),
        }
    }
}

impl SurfaceShader for Matte {
    fn name(&self) -> &str {
        "matte"
    }

    fn shade(
        &self,
        input: &ShadingInput<'_>,
        lights: &[Arc<dyn LightShader>],
        out: &mut ShadingOutput<'_>,
    ) {
        if checked_len(input, out).is_none() {
            return;
        }
        let illum = Illuminance::gather(lights, input.p);
        let (amb, diff) = ambient_diffuse(&nf(input), &illum);
        copy_os(input, out);
        for c in 0..3 {
            let ci = out.ci[c].iter_mut().zip(input.os[c]).zip(input.cs[c]);
            for (((ci, os), cs), (a, d)) in ci.zip(amb[c].iter().zip(&diff[c])) {
                *ci = os * cs * (self.ka * a + self.kd * d);
            }
        }
    }
}

/// `plastic`: matte plus a `specularcolor · Ks · specular(Nf, V, roughness)` highlight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plastic {
    pub ks: f32,
    pub kd: f32,
    pub ka: f32,
    pub roughness: f32,
    pub specularcolor: Vec3,
}

impl Default for Plastic {
    fn default() -> Self {
        Plastic {
            ks: 0.5,
            kd: 0.5,
            ka: 1.0,
            roughness: 0.1,
            specularcolor: Vec3::ONE,
        }
    }
}

/// The smallest roughness used: `1/roughness` is an exponent, and zero or a negative
/// value has no meaning.
const MIN_ROUGHNESS: f32 = 1e-4;

/// The `roughness` parameter of surface `shader`, raised to [`MIN_ROUGHNESS`] (with a
/// warning) when it is not positive.
pub(crate) fn roughness(p: &mut Params<'_>, shader: &str, default: f32) -> f32 {
    let roughness = p.float("roughness", default);
    if roughness < MIN_ROUGHNESS {
        p.warn(
            format!("{shader}: roughness"),
            format!("surface shader \"{shader}\": roughness {roughness} is not positive; {MIN_ROUGHNESS} is used"),
        );
        return MIN_ROUGHNESS;
    }
    roughness
}

impl Plastic {
    pub(crate) fn from_params(p: &mut Params<'_>) -> Plastic {
        let d = Plastic::default();
        let roughness = roughness(p, "plastic", d.roughness);
        Plastic {
            ks: p.float("Ks", d.ks),
            kd: p.float("Kd", d.kd),
            ka: p.float("Ka", d.ka),
            roughness,
            specularcolor: Vec3::from(p.color("specularcolor", [1.0; 3])),
        }
    }
}

impl Plastic {
    /// Plastic's formula with `Cs` multiplied by `tint` where one is given (paintedplastic's
    /// texture colour).
    pub(crate) fn shade_tinted(
        &self,
        input: &ShadingInput<'_>,
        lights: &[Arc<dyn LightShader>],
        tint: Option<&[Vec<f32>; 3]>,
        out: &mut ShadingOutput<'_>,
    ) {
        let Some(n) = checked_len(input, out) else {
            return;
        };
        if tint.is_some_and(|t| t.iter().any(|c| c.len() != n)) {
            return;
        }
        let illum = Illuminance::gather(lights, input.p);
        let nf = nf(input);
        let v = view_dir(input);
        let mut amb = zeros3(n);
        let mut diff = zeros3(n);
        let mut spec = zeros3(n);
        illum.ambient(mut3(&mut amb));
        illum.diffuse_specular(
            view3(&nf),
            view3(&v),
            self.roughness,
            mut3(&mut diff),
            mut3(&mut spec),
        );
        copy_os(input, out);
        let sc = self.specularcolor.to_array();
        for c in 0..3 {
            let ci = out.ci[c].iter_mut().zip(input.os[c]).zip(input.cs[c]);
            let lit = amb[c].iter().zip(&diff[c]).zip(&spec[c]);
            for (k, (((ci, os), cs), ((a, d), s))) in ci.zip(lit).enumerate() {
                let cs = tint.map_or(*cs, |t| cs * t[c][k]);
                *ci = os * (cs * (self.ka * a + self.kd * d) + sc[c] * self.ks * s);
            }
        }
    }
}

impl SurfaceShader for Plastic {
    fn name(&self) -> &str {
        "plastic"
    }

    fn shade(
        &self,
        input: &ShadingInput<'_>,
        lights: &[Arc<dyn LightShader>],
        out: &mut ShadingOutput<'_>,
    ) {
        self.shade_tinted(input, lights, None, out);
    }
}

/// `defaultsurface`: `Ci = Os · Cs · (Ka + Kd · d²)`, `d = normalize(I) · normalize(N)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultSurface {
    pub ka: f32,
    pub kd: f32,
}

impl Default for DefaultSurface {
    fn default() -> Self {
        DefaultSurface { ka: 0.2, kd: 0.8 }
    }
}

impl DefaultSurface {
    pub(crate) fn from_params(p: &mut Params<'_>) -> DefaultSurface {
        DefaultSurface {
            ka: p.float("Ka", 0.2),
            kd: p.float("Kd", 0.8),
        }
    }
}

impl SurfaceShader for DefaultSurface {
    fn name(&self) -> &str {
        "defaultsurface"
    }

    fn shade(
        &self,
        input: &ShadingInput<'_>,
        _: &[Arc<dyn LightShader>],
        out: &mut ShadingOutput<'_>,
    ) {
        let Some(n) = checked_len(input, out) else {
            return;
        };
        copy_os(input, out);
        for k in 0..n {
            let d = at(input.i, k)
                .normalize_or_zero()
                .dot(at(input.n, k).normalize_or_zero());
            let w = self.ka + self.kd * d * d;
            for c in 0..3 {
                out.ci[c][k] = input.os[c][k] * input.cs[c][k] * w;
            }
        }
    }
}
