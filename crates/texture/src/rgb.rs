//! Colour conveniences for the shading library: a texture read as RGB.
//!
//! Shaders mostly want a colour, whatever the file holds. Read as a colour, a texture of
//! one or two channels (grey, grey + alpha) gives its grey in all three, and one of three
//! or four gives its first three (alpha is not colour), as stipple's first texture code
//! did; channel-exact reads with "fill" are [`Texture::lookup_footprint`]'s job.

use crate::image::{Depth, Image};
use crate::lookup::{Footprint, FootprintBuf, LookupOptions};
use crate::mip::MipSpec;
use crate::texture::Texture;

impl Texture {
    /// An RGB texture from interleaved values (periodic, box-filtered pyramid); `None`
    /// unless `rgb` holds exactly `3 · width · height` values and neither side is zero.
    pub fn from_rgb(width: usize, height: usize, rgb: Vec<f32>) -> Option<Texture> {
        let image = Image::new(width, height, 3, Depth::F32, rgb)?;
        Some(Texture::from_image(&image, &MipSpec::default()))
    }

    /// One white RGB texel.
    pub fn white() -> Texture {
        Texture::constant(&[1.0; 3]).expect("a 1×1 RGB texture is valid")
    }

    /// The colour of texel `(i, j)` of the finest level, indices wrapped by the texture's
    /// modes (black outside a black-wrapped texture).
    pub fn pixel(&self, i: i64, j: i64) -> [f32; 3] {
        self.as_rgb(self.texel(0, i, j))
    }

    /// The bilinearly interpolated colour at `(s, t)` on the finest level.
    pub fn lookup(&self, s: f32, t: f32) -> [f32; 3] {
        let mut out = [[0.0f32]; 3];
        let [r, g, b] = &mut out;
        self.lookup_batch(&[s], &[t], [r, g, b]);
        out.map(|c| c[0])
    }

    /// [`Texture::lookup`] for a batch: `out[c][k]` is channel `c` at `(s[k], t[k])`.
    pub fn lookup_batch(&self, s: &[f32], t: &[f32], out: [&mut [f32]; 3]) {
        let fp = FootprintBuf::points(s, t);
        self.lookup_rgb(&fp.view(), &LookupOptions::default(), out);
    }

    /// The colour filtered over each point's footprint (see [`Texture::lookup_footprint`]).
    pub fn lookup_rgb(&self, fp: &Footprint<'_>, opts: &LookupOptions, out: [&mut [f32]; 3]) {
        let [r, g, b] = out;
        if self.channels() >= 3 {
            let opts = LookupOptions {
                first_channel: 0,
                ..*opts
            };
            self.lookup_footprint(fp, &opts, &mut [r, g, b]);
        } else {
            let opts = LookupOptions {
                first_channel: 0,
                ..*opts
            };
            self.lookup_footprint(fp, &opts, &mut [&mut *r]);
            let n = r.len().min(g.len()).min(b.len());
            g[..n].copy_from_slice(&r[..n]);
            b[..n].copy_from_slice(&r[..n]);
        }
    }

    fn as_rgb(&self, px: [f32; 4]) -> [f32; 3] {
        if self.channels() >= 3 {
            [px[0], px[1], px[2]]
        } else {
            [px[0]; 3]
        }
    }
}

/// Equal when they are the same texture, or have the same kind, modes, size, channels
/// and finest-level texels (so shaders holding textures can derive `PartialEq`).
impl PartialEq for Texture {
    fn eq(&self, other: &Texture) -> bool {
        if std::ptr::eq(self, other) {
            return true;
        }
        let (w, h) = (self.width(), self.height());
        self.meta() == other.meta()
            && self.channels() == other.channels()
            && (w, h) == (other.width(), other.height())
            && (0..h as i64)
                .all(|j| (0..w as i64).all(|i| self.texel(0, i, j) == other.texel(0, i, j)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Texels: (0,0) = 0, (1,0) = 1, (0,1) = 2, (1,1) = 3 in every channel.
    fn two_by_two() -> Texture {
        let v = [0.0, 1.0, 2.0, 3.0];
        Texture::from_rgb(2, 2, v.iter().flat_map(|&x| [x, x, x]).collect()).unwrap()
    }

    #[test]
    fn texel_centres_and_bilinear_between() {
        let tex = two_by_two();
        assert_eq!(tex.lookup(0.25, 0.25), [0.0; 3]);
        assert_eq!(tex.lookup(0.75, 0.75), [3.0; 3]);
        assert_eq!(tex.lookup(0.5, 0.5), [1.5; 3]);
        // fx = 0.4·2 − 0.5 = 0.3, fy = 0.6·2 − 0.5 = 0.7: top 0.3, bottom 2.3 → 1.7.
        assert!((tex.lookup(0.4, 0.6)[0] - 1.7).abs() < 1e-5);
        // Periodic: s = 0 is halfway between column 0 and (wrapped) column 1.
        assert_eq!(tex.lookup(0.0, 0.25), [0.5; 3]);
        assert_eq!(tex.lookup(-0.75, 0.25), tex.lookup(0.25, 0.25));
        assert_eq!(tex.pixel(3, -1), [3.0; 3]);
    }

    #[test]
    fn grey_reads_as_grey_colour_and_equality_is_by_content() {
        let grey = Texture::constant(&[0.25, 1.0]).unwrap();
        assert_eq!(grey.lookup(0.3, 0.3), [0.25; 3]);
        assert_eq!(two_by_two(), two_by_two());
        assert_ne!(two_by_two(), Texture::white());
        assert!(Texture::from_rgb(2, 2, vec![0.0; 11]).is_none());
        assert_eq!(Texture::black().pixel(0, 0), [0.0; 3]);
    }
}
