//! Texture maps for the shaders: a thin facade over the `texture` crate (imported here as
//! `texmap`), keeping the names the shaders were written against.
//!
//! - [`Texture`] is the crate's texture: MIP-mapped, with its file's wrap modes, read as a
//!   colour by [`Texture::lookup`] / [`Texture::lookup_batch`] (bilinear, finest level) or
//!   filtered over a footprint by [`Texture::lookup_rgb`] and
//!   [`Texture::lookup_footprint`] (RISpec's "blur", "width", "fill", channels).
//! - [`TextureCache`] is the crate's [`texmap::TextureSystem`]: names resolved through
//!   [`TextureSearch`] (the RIB's directory, then `Option "searchpath" "texture"`), each
//!   loaded once for all threads, texture-file tiles under one memory limit
//!   ([`TextureCache::set_memory_limit_kb`] for `Option "limits" "texturememory"`).
//!   [`TextureCache::get`] says whether the call was the first for the name, so that a
//!   missing map is reported once.
//! - [`read_tiff`] reads any supported image file (TIFF, PNG, OpenEXR, JPEG: the format is
//!   told by its signature) as a texture with a periodic pyramid.
//!
//! A texture that cannot be had shades black ([`Texture::black`]), as issue 4 asks; the
//! first texture code shaded white ([`Texture::white`] remains for shaders whose missing
//! map means "no tint").

use std::path::Path;

pub use texmap::{
    CacheStats, Filter, Footprint, FootprintBuf, Kind, Lookup, LookupOptions, TextureError,
    TextureSearch, Wrap,
};

/// A texture or environment map (see the `texture` crate).
pub type Texture = texmap::Texture;

/// The textures of one render, loaded on first use and shared by every thread.
pub type TextureCache = texmap::TextureSystem;

/// The colour of `texture` at each point's `(s, t)`, filtered over the footprint of the
/// point's `du` and `dv` (taken as the (s, t) steps: exact for the default `s = u`,
/// `t = v`), into `out` (three channels of `input.len()` values). What paintedplastic
/// and texture_mapper both look up.
pub fn lookup_at_points(
    texture: &Texture,
    input: &crate::batch::ShadingInput<'_>,
    out: [&mut [f32]; 3],
) {
    let zeros = vec![0.0; input.len()];
    let footprint = Footprint {
        s: input.s,
        t: input.t,
        dsdx: input.du,
        dtdx: &zeros,
        dsdy: &zeros,
        dtdy: input.dv,
    };
    texture.lookup_rgb(&footprint, &LookupOptions::default(), out);
}

/// Reads an image file (by its signature: TIFF, PNG, OpenEXR or JPEG) as a texture,
/// periodic in both directions, its MIP levels box-filtered. A stipple texture file
/// (`MakeTexture`'s output) is better opened through a [`TextureCache`], which keeps its
/// own modes and filter and loads its tiles on demand.
pub fn read_tiff(path: &Path) -> Result<Texture, TextureError> {
    let image = texmap::read_image(path)?;
    Ok(Texture::from_image(&image, &texmap::MipSpec::default()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_facade_reads_files_and_shares_names() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("one.png");
        let file = std::fs::File::create(&path).unwrap();
        let mut enc = png::Encoder::new(file, 1, 1);
        enc.set_color(png::ColorType::Rgb);
        enc.write_header()
            .unwrap()
            .write_image_data(&[255, 0, 51])
            .unwrap();
        let tex = read_tiff(&path).unwrap();
        assert!((tex.lookup(0.5, 0.5)[2] - 0.2).abs() < 1e-6);
        let cache = TextureCache::new(TextureSearch::new(Some(dir.path()), None));
        let (a, first) = cache.get("one.png");
        let (b, again) = cache.get("one.png");
        assert!(first && !again);
        assert!(std::sync::Arc::ptr_eq(&a.unwrap(), &b.unwrap()));
    }
}
