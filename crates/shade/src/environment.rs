//! `color environment(name, D)`: the colour an environment map holds for each direction
//! of a batch.
//!
//! The maps are the texture crate's ([`Texture::environment`]): latitude-longitude maps
//! as RISpec's `MakeLatLongEnvironment` defines them (the +z pole at the top, longitude
//! `atan2(y, x)` from the left edge), cube faces from `MakeCubeFaceEnvironment`, and a
//! plain texture read as a latlong map. Shaders go through [`environment_lookup`] only, so
//! that how a direction becomes texels stays the texture crate's business.
//!
//! The lookup is a mirror's: the batch carries no derivative of `D`, so the cone the
//! texture crate filters over has zero spread (its finest level, bilinear). A map with
//! fewer than three channels reads as grey, as `color texture()` reads such maps.

use crate::batch::{V3, V3Mut};
use crate::texture::{LookupOptions, Texture};

/// `environment(map, D)` for a batch: `out[c][k]` is channel `c` of `map` in the
/// world-space direction `(d[0][k], d[1][k], d[2][k])` (any length).
pub fn environment_lookup(map: &Texture, d: V3<'_>, out: V3Mut<'_>) {
    let n = d.iter().map(|c| c.len()).min().unwrap_or(0);
    let spread = vec![0.0; n];
    let opts = LookupOptions::default();
    let [r, g, b] = out;
    if map.channels() >= 3 {
        map.environment(d, &spread, &opts, &mut [r, g, b]);
    } else {
        map.environment(d, &spread, &opts, &mut [&mut *r]);
        g.copy_from_slice(r);
        b.copy_from_slice(r);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lookup(map: &Texture, d: [f32; 3]) -> [f32; 3] {
        let mut out = [[0.0f32]; 3];
        let [r, g, b] = &mut out;
        environment_lookup(map, [&[d[0]], &[d[1]], &[d[2]]], [r, g, b]);
        out.map(|c| c[0])
    }

    #[test]
    fn a_latlong_map_has_plus_z_at_the_top() {
        // 1 × 4 map, top to bottom: red, red, blue, blue.
        let (red, blue) = ([1.0, 0.0, 0.0], [0.0, 0.0, 1.0]);
        let rgb = [red, red, blue, blue].concat();
        let map = Texture::from_rgb(1, 4, rgb).unwrap();
        // Latitudes ±45° (t = ¼ and ¾) lie between two rows of one colour. (At a pole a
        // plain, periodic texture blends its top and bottom rows: that is its wrap mode.)
        let up = lookup(&map, [1.0, 0.0, 1.0]);
        let down = lookup(&map, [0.0, -2.0, -2.0]);
        assert!((up[0] - 1.0).abs() < 1e-6 && up[2].abs() < 1e-6, "{up:?}");
        assert!(
            (down[2] - 1.0).abs() < 1e-6 && down[0].abs() < 1e-6,
            "{down:?}"
        );
    }

    #[test]
    fn a_grey_map_reads_as_grey() {
        let image = texmap::Image::filled(1, 1, &[0.25]).unwrap();
        let map = Texture::from_image(&image, &texmap::MipSpec::default());
        assert_eq!(map.channels(), 1);
        assert_eq!(lookup(&map, [1.0, 0.0, 0.0]), [0.25; 3]);
    }
}
