//! The thesis's own surface, `texture_mapper` (thesis p. 41–42): "It takes as a parameter
//! the name of a texture map, and it utilizes the named texture map and the specified light
//! sources in its color determination of a point."
//!
//! The thesis gives no formula. We light the texture as `matte` lights `Cs`:
//!
//! ```text
//! surface texture_mapper(string mapname = ""; float Ka = 1, Kd = 1) {
//!     normal Nf = faceforward(normalize(N), I);
//!     Oi = Os; Ci = Os * texture(mapname, s, t) * (Ka*ambient() + Kd*diffuse(Nf)); }
//! ```
//!
//! The texture replaces the surface colour (`Cs` is not used): the thesis says the colour
//! comes from "the named texture map and the specified light sources".
//!
//! One departure, for the thesis's own appendix scene: that RIB (examples/thesis/donut.rib)
//! declares no light at all, yet its figure 3.3 shows the two texture maps on the torus
//! patches. Lit by the formula above, the scene would be black. So when a primitive has no
//! lights whatsoever, texture_mapper shows the texture unlit (`Ci = Os · texture`); with
//! any light, ambient or not, the formula above holds.
//!
//! The lookup is filtered over each point's footprint, so a map seen small or edge-on does
//! not alias: the footprint is centred on `(s, t)` with axes `(du, 0)` and `(0, dv)`,
//! which is exact for the default `s = u`, `t = v` (the thesis's patches) and a first
//! approximation otherwise — the shading batch carries no `∂(s,t)/∂(u,v)`. Where the
//! batch's `du` and `dv` are 0 the lookup is bilinear on the finest level.

use std::sync::Arc;

use crate::batch::{ShadingInput, ShadingOutput};
use crate::light::{Illuminance, LightShader};
use crate::surface::{SurfaceShader, checked_len, mut3, nf, view3, zeros3};
use crate::texture::Texture;

/// `texture_mapper`: a texture map lit like matte.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureMapper {
    pub ka: f32,
    pub kd: f32,
    /// The `mapname` as given (for diagnostics).
    pub mapname: String,
    /// The loaded map (or the stand-in the library gives when it could not be had).
    pub texture: Arc<Texture>,
}

impl SurfaceShader for TextureMapper {
    fn name(&self) -> &str {
        "texture_mapper"
    }

    fn shade(
        &self,
        input: &ShadingInput<'_>,
        lights: &[Arc<dyn LightShader>],
        out: &mut ShadingOutput<'_>,
    ) {
        let Some(n) = checked_len(input, out) else {
            return;
        };
        let mut tex = zeros3(n);
        crate::texture::lookup_at_points(&self.texture, input, mut3(&mut tex));
        let mut light = [vec![1.0; n], vec![1.0; n], vec![1.0; n]];
        if !lights.is_empty() {
            let illum = Illuminance::gather(lights, input.p);
            let nf = nf(input);
            let mut amb = zeros3(n);
            let mut diff = zeros3(n);
            illum.ambient(mut3(&mut amb));
            illum.diffuse(view3(&nf), mut3(&mut diff));
            for c in 0..3 {
                for ((l, a), d) in light[c].iter_mut().zip(&amb[c]).zip(&diff[c]) {
                    *l = self.ka * a + self.kd * d;
                }
            }
        }
        for c in 0..3 {
            let lit = tex[c].iter().zip(&light[c]);
            for (((ci, oi), os), (t, l)) in out.ci[c]
                .iter_mut()
                .zip(out.oi[c].iter_mut())
                .zip(input.os[c])
                .zip(lit)
            {
                *oi = *os;
                *ci = os * t * l;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::batch::{OutputBuffer, ShadingBatch};

    /// A 16×16 checkerboard of single texels, black and white.
    fn checker() -> Arc<Texture> {
        let rgb = (0..256)
            .flat_map(|k: usize| [((k % 16 + k / 16) % 2) as f32; 3])
            .collect();
        Arc::new(Texture::from_rgb(16, 16, rgb).unwrap())
    }

    fn shade_at(du: f32, dv: f32) -> [f32; 3] {
        let tm = TextureMapper {
            ka: 1.0,
            kd: 1.0,
            mapname: "checker".into(),
            texture: checker(),
        };
        let mut batch = ShadingBatch::new(1);
        // The centre of texel (3, 5): black, 3 + 5 being even.
        (batch.s, batch.t) = (vec![3.5 / 16.0], vec![5.5 / 16.0]);
        (batch.du, batch.dv) = (vec![du], vec![dv]);
        let mut out = OutputBuffer::new(1);
        tm.shade(&batch.input(&[]), &[], &mut out.output());
        out.ci_at(0)
    }

    #[test]
    fn the_map_is_filtered_over_the_du_dv_footprint() {
        // A point: the texel itself. A footprint of a whole period of the map: its mean.
        assert_eq!(shade_at(0.0, 0.0), [0.0; 3]);
        let wide = shade_at(1.0, 1.0);
        assert!(wide.iter().all(|c| (c - 0.5).abs() < 1e-5), "{wide:?}");
    }
}
