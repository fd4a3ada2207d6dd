//! The spec's `spotlight` (RISpec 3.2 Appendix A): a point light restricted to a cone,
//! brightest on its axis, with a smooth edge.
//!
//! ```text
//! light spotlight(float intensity = 1; color lightcolor = 1;
//!                 point from = point "shader" (0,0,0); point to = point "shader" (0,0,1);
//!                 float coneangle = radians(30); float conedeltaangle = radians(5);
//!                 float beamdistribution = 2)
//! {
//!     uniform vector A = normalize(to - from);
//!     illuminate(from, A, coneangle) {
//!         float cosangle = (L . A) / length(L);
//!         float atten = pow(cosangle, beamdistribution) / (L . L);
//!         atten *= smoothstep(cos(coneangle), cos(coneangle - conedeltaangle), cosangle);
//!         Cl = atten * intensity * lightcolor;
//!     }
//! }
//! ```
//!
//! `L` there is the light shader's own, from the light to the surface point. So a point at
//! angle θ off the axis gets full light (times `cos^beamdistribution θ / d²`) when
//! θ ≤ coneangle − conedeltaangle, none when θ > coneangle (outside `illuminate`'s cone),
//! and the Hermite smoothstep of `cos θ` in between. As for every light here, `from`, `to`
//! are taken to camera space once, when the light is built.
//!
//! One guard the spec does not need to state: with a `coneangle` over 90°, points behind
//! the light (`cos θ ≤ 0`) would raise a negative number to `beamdistribution`, which is
//! not a real number for a fractional exponent; such points get no light.

use glam::{DMat4, DVec3, Vec3};

use crate::light::{Emission, LightInput, LightOut, LightShader, positional};
use crate::params::Params;

/// The spec's `smoothstep(min, max, x)`: 0 below `min`, 1 at or above `max`, and
/// `t²(3 − 2t)` with `t = (x − min)/(max − min)` between.
pub fn smoothstep(min: f32, max: f32, x: f32) -> f32 {
    if x < min {
        0.0
    } else if x >= max {
        1.0
    } else {
        let t = (x - min) / (max - min);
        t * t * (3.0 - 2.0 * t)
    }
}

/// `spotlight`, with everything uniform precomputed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotLight {
    /// `intensity · lightcolor`.
    pub cl: Vec3,
    /// The light's position, camera space.
    pub from: Vec3,
    /// The unit cone axis `normalize(to − from)`, camera space (zero if `from = to`,
    /// which lights nothing).
    pub axis: Vec3,
    /// `cos(coneangle)`: the cone's edge.
    pub cos_outside: f32,
    /// `cos(coneangle − conedeltaangle)`: where the falloff starts.
    pub cos_inside: f32,
    pub beamdistribution: f32,
}

impl SpotLight {
    /// A spotlight from its parameters already in camera space (for callers and tests that
    /// have no `ri::Shader`).
    pub fn new(
        cl: Vec3,
        from: Vec3,
        to: Vec3,
        coneangle: f32,
        conedeltaangle: f32,
        beamdistribution: f32,
    ) -> SpotLight {
        SpotLight {
            cl,
            from,
            axis: (to - from).normalize_or_zero(),
            cos_outside: coneangle.cos(),
            cos_inside: (coneangle - conedeltaangle).cos(),
            beamdistribution,
        }
    }

    pub(crate) fn from_params(p: &mut Params<'_>, to_camera: DMat4) -> SpotLight {
        let intensity = p.float("intensity", 1.0);
        let color = Vec3::from(p.color("lightcolor", [1.0; 3]));
        let from = to_camera.transform_point3(p.point("from", DVec3::ZERO));
        let to = to_camera.transform_point3(p.point("to", DVec3::Z));
        let coneangle = p.float("coneangle", 30f32.to_radians());
        let conedeltaangle = p.float("conedeltaangle", 5f32.to_radians());
        let beamdistribution = p.float("beamdistribution", 2.0);
        let light = SpotLight::new(
            color * intensity,
            from.as_vec3(),
            to.as_vec3(),
            coneangle,
            conedeltaangle,
            beamdistribution,
        );
        if light.axis == Vec3::ZERO {
            p.warn(
                "spotlight: from = to".into(),
                "light shader \"spotlight\": \"from\" and \"to\" coincide; the cone has no axis and lights nothing".into(),
            );
        }
        light
    }

    /// `Cl` arriving at a point whose offset from the light is `l` (the light shader's `L`).
    pub fn cl_at(&self, l: Vec3) -> Vec3 {
        let d2 = l.length_squared();
        if d2 == 0.0 || !d2.is_finite() || self.axis == Vec3::ZERO {
            return Vec3::ZERO;
        }
        let cosangle = l.dot(self.axis) / d2.sqrt();
        // Outside illuminate()'s cone: this light adds nothing to the point.
        if cosangle < self.cos_outside || cosangle <= 0.0 {
            return Vec3::ZERO;
        }
        let atten = cosangle.powf(self.beamdistribution) / d2
            * smoothstep(self.cos_outside, self.cos_inside, cosangle);
        self.cl * atten
    }
}

impl LightShader for SpotLight {
    fn emission(&self) -> Emission {
        Emission::Positional
    }

    fn illuminate(&self, input: LightInput<'_>, out: LightOut<'_>) {
        positional(input, out, |p| {
            let towards = self.from - p;
            (towards, self.cl_at(-towards))
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smoothstep_is_the_hermite_step() {
        assert_eq!(smoothstep(0.0, 1.0, -0.1), 0.0);
        assert_eq!(smoothstep(0.0, 1.0, 0.0), 0.0);
        assert_eq!(smoothstep(0.0, 1.0, 0.5), 0.5);
        assert_eq!(smoothstep(0.0, 1.0, 0.25), 0.15625);
        assert_eq!(smoothstep(0.0, 1.0, 1.0), 1.0);
        // A zero-width step does not divide by zero.
        assert_eq!(smoothstep(0.5, 0.5, 0.4), 0.0);
        assert_eq!(smoothstep(0.5, 0.5, 0.5), 1.0);
    }

    #[test]
    fn a_point_at_the_light_or_a_degenerate_axis_gets_nothing() {
        let s = SpotLight::new(Vec3::ONE, Vec3::ZERO, Vec3::Z, 0.5, 0.1, 2.0);
        assert_eq!(s.cl_at(Vec3::ZERO), Vec3::ZERO);
        assert_eq!(s.cl_at(Vec3::splat(f32::NAN)), Vec3::ZERO);
        let flat = SpotLight::new(Vec3::ONE, Vec3::ZERO, Vec3::ZERO, 0.5, 0.1, 2.0);
        assert_eq!(flat.cl_at(Vec3::Z), Vec3::ZERO);
    }
}
