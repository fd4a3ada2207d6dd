//! `environment(name, D)`: the colour an environment map holds for direction `D`.
//!
//! The texture engineer's environment maps (cube faces from `MakeCubeFaceEnvironment`,
//! latitude-longitude maps from `MakeLatLongEnvironment`) are not here yet; until they are,
//! any texture named in an environment lookup is read as a **latitude-longitude** map of
//! the world-space direction, with +y up:
//!
//! ```text
//! s = 1/2 + atan2(D.x, D.z) / 2π      (+z at the image centre, +x to its right)
//! t = acos(D.y / |D|) / π             (the top row is +y, the bottom row −y)
//! ```
//!
//! Everything about the mapping is behind [`environment_lookup`], so that the real
//! environment maps can replace it without touching the shaders that call it.

use glam::Vec3;

use crate::texture::Texture;

/// The (s, t) of direction `d` in a latitude-longitude map (see the module docs), or
/// `None` for a zero or non-finite direction.
pub fn latlong_st(d: Vec3) -> Option<(f32, f32)> {
    let len = d.length();
    if len == 0.0 || !len.is_finite() {
        return None;
    }
    let s = 0.5 + d.x.atan2(d.z) / std::f32::consts::TAU;
    let t = (d.y / len).clamp(-1.0, 1.0).acos() / std::f32::consts::PI;
    Some((s, t))
}

/// The colour `map` gives world-space direction `d`; black for a direction that has
/// none (a zero vector).
///
/// Longitude wraps; latitude does not (the top row is one pole, the bottom row the other),
/// so `t` is held between the first and last rows' centres rather than blending the two
/// poles as a periodic lookup would.
pub fn environment_lookup(map: &Texture, d: Vec3) -> [f32; 3] {
    match latlong_st(d) {
        Some((s, t)) => {
            let half = 0.5 / map.height() as f32;
            map.lookup(s, t.clamp(half, 1.0 - half))
        }
        None => [0.0; 3],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: (f32, f32), b: (f32, f32)) -> bool {
        (a.0 - b.0).abs() < 1e-6 && (a.1 - b.1).abs() < 1e-6
    }

    #[test]
    fn the_axes_land_where_the_mapping_says() {
        assert!(close(latlong_st(Vec3::Z).unwrap(), (0.5, 0.5)));
        assert!(close(latlong_st(Vec3::X).unwrap(), (0.75, 0.5)));
        assert!(close(latlong_st(-Vec3::X).unwrap(), (0.25, 0.5)));
        assert_eq!(latlong_st(Vec3::Y).unwrap().1, 0.0);
        assert!((latlong_st(-Vec3::Y).unwrap().1 - 1.0).abs() < 1e-6);
        // Length does not matter.
        assert!(close(latlong_st(Vec3::X * 7.0).unwrap(), (0.75, 0.5)));
        assert_eq!(latlong_st(Vec3::ZERO), None);
        assert_eq!(latlong_st(Vec3::splat(f32::INFINITY)), None);
    }

    #[test]
    fn a_lookup_reads_the_pixel_the_direction_maps_to() {
        // 4 × 2 map: the top row (up) is 1, the bottom row (down) is 0; columns 0..3.
        let rgb = (0..8)
            .flat_map(|k| {
                let v = if k < 4 { 1.0 } else { 0.0 };
                [v, k as f32 % 4.0, 0.0]
            })
            .collect();
        let map = Texture::from_rgb(4, 2, rgb).unwrap();
        // Up and a little forward, at a pixel centre: s = 0.625 (column 2), t = 0.25.
        // (√½, 1, √½): 45° round from +z towards +x and 45° down from +y.
        let d = Vec3::new(0.5f32.sqrt(), 1.0, 0.5f32.sqrt());
        let c = environment_lookup(&map, d);
        assert!(
            (c[0] - 1.0).abs() < 1e-4 && (c[1] - 2.0).abs() < 1e-4,
            "{c:?}"
        );
        assert_eq!(environment_lookup(&map, Vec3::ZERO), [0.0; 3]);
        // Straight up and straight down read the top and bottom rows, not their blend.
        assert_eq!(environment_lookup(&map, Vec3::Y)[0], 1.0);
        assert_eq!(environment_lookup(&map, -Vec3::Y)[0], 0.0);
    }
}
