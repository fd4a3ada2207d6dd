//! The simplest light sources of RISpec 3.2 Appendix A: `ambientlight`, `distantlight`,
//! and `pointlight` (the fourth, `spotlight`, is [`crate::spotlight`]).
//!
//! Their shader-space positions are moved to camera space once, when the light is built
//! from its `ri::Shader` (whose `to_camera` is the transformation in force at the
//! `LightSource` request), so lighting a batch is a loop over constants.
//!
//! ```text
//! light ambientlight(float intensity = 1; color lightcolor = 1)
//!     { Cl = intensity * lightcolor; L = 0; }
//! light distantlight(float intensity = 1; color lightcolor = 1;
//!                    point from = point "shader" (0,0,0); point to = point "shader" (0,0,1))
//!     { solar(to - from, 0.0) Cl = intensity * lightcolor; }
//! light pointlight(float intensity = 1; color lightcolor = 1;
//!                  point from = point "shader" (0,0,0))
//!     { illuminate(from) Cl = intensity * lightcolor / (L . L); }
//! ```

use glam::{DMat4, DVec3, Vec3};

use crate::light::{Emission, LightInput, LightOut, LightShader, positional};
use crate::params::Params;

fn intensity_color(p: &mut Params<'_>) -> Vec3 {
    let intensity = p.float("intensity", 1.0);
    let color = p.color("lightcolor", [1.0; 3]);
    Vec3::from(color) * intensity
}

fn fill(out: &mut [f32], value: f32) {
    out.fill(value);
}

/// `ambientlight`: `Cl = intensity · lightcolor`, no direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AmbientLight {
    pub cl: Vec3,
}

impl AmbientLight {
    pub(crate) fn from_params(p: &mut Params<'_>) -> AmbientLight {
        AmbientLight {
            cl: intensity_color(p),
        }
    }
}

impl LightShader for AmbientLight {
    fn emission(&self) -> Emission {
        Emission::Ambient
    }

    fn illuminate(&self, _input: LightInput<'_>, out: LightOut<'_>) {
        let [lx, ly, lz] = out.l;
        let [r, g, b] = out.cl;
        for c in [lx, ly, lz] {
            fill(c, 0.0);
        }
        fill(r, self.cl.x);
        fill(g, self.cl.y);
        fill(b, self.cl.z);
    }
}

/// `distantlight`: light travelling along `to − from`, with `Cl = intensity · lightcolor`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DistantLight {
    pub cl: Vec3,
    /// Camera space, from the surface towards the light: `from − to`, unit length (zero
    /// when `from` and `to` coincide, which lights nothing).
    pub towards_light: Vec3,
}

impl DistantLight {
    pub(crate) fn from_params(p: &mut Params<'_>, to_camera: DMat4) -> DistantLight {
        let cl = intensity_color(p);
        let from = p.point("from", DVec3::ZERO);
        let to = p.point("to", DVec3::Z);
        let dir = to_camera.transform_point3(from) - to_camera.transform_point3(to);
        let towards_light = dir.normalize_or_zero().as_vec3();
        if towards_light == Vec3::ZERO {
            p.warn(
                "distantlight: from = to".into(),
                "light shader \"distantlight\": \"from\" and \"to\" coincide; the light has no direction and lights nothing".into(),
            );
        }
        DistantLight { cl, towards_light }
    }
}

impl LightShader for DistantLight {
    fn emission(&self) -> Emission {
        Emission::Solar
    }

    fn illuminate(&self, _input: LightInput<'_>, out: LightOut<'_>) {
        let [lx, ly, lz] = out.l;
        let [r, g, b] = out.cl;
        let lit = self.towards_light != Vec3::ZERO;
        let cl = if lit { self.cl } else { Vec3::ZERO };
        fill(lx, self.towards_light.x);
        fill(ly, self.towards_light.y);
        fill(lz, self.towards_light.z);
        fill(r, cl.x);
        fill(g, cl.y);
        fill(b, cl.z);
    }
}

/// `pointlight`: light from `from`, falling off with the square of the distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    pub cl: Vec3,
    /// The light's position in camera space.
    pub from: Vec3,
}

impl PointLight {
    pub(crate) fn from_params(p: &mut Params<'_>, to_camera: DMat4) -> PointLight {
        let cl = intensity_color(p);
        let from = p.point("from", DVec3::ZERO);
        PointLight {
            cl,
            from: to_camera.transform_point3(from).as_vec3(),
        }
    }
}

impl LightShader for PointLight {
    fn emission(&self) -> Emission {
        Emission::Positional
    }

    fn illuminate(&self, input: LightInput<'_>, out: LightOut<'_>) {
        positional(input, out, |p| {
            let l = self.from - p;
            let d2 = l.length_squared();
            // A surface point at the light itself gets no light rather than infinity.
            let cl = if d2 > 0.0 { self.cl / d2 } else { Vec3::ZERO };
            (l, cl)
        });
    }
}
