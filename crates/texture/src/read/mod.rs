//! Reading any supported image file into an [`Image`].
//!
//! The format is told by the file's first bytes, not its name: texture files are named by
//! habit (`.tx`, `.tex`, `.tif` holding anything), and a wrong guess from the extension
//! would turn a good file into a confusing decoder error. Each format has its own module
//! that only converts the decoder's samples; all of them end in [`Image::new`], which
//! checks the sizes, so a lying header is an error rather than an out-of-bounds index.

mod exr;
mod jpeg;
mod png;
mod tiff;

use std::path::Path;

use crate::error::{Result, TextureError};
use crate::image::Image;

pub(crate) use self::tiff::{samples_to_f32, tiff_channels};

/// The image formats recognised.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Tiff,
    Png,
    Exr,
    Jpeg,
}

impl Format {
    /// The format whose signature starts `bytes`, if any.
    pub fn sniff(bytes: &[u8]) -> Option<Format> {
        match bytes {
            [b'I', b'I', 42 | 43, 0, ..] | [b'M', b'M', 0, 42 | 43, ..] => Some(Format::Tiff),
            [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n', ..] => Some(Format::Png),
            [0x76, 0x2f, 0x31, 0x01, ..] => Some(Format::Exr),
            [0xff, 0xd8, 0xff, ..] => Some(Format::Jpeg),
            _ => None,
        }
    }
}

/// Reads the (first, largest) image of a TIFF, PNG, OpenEXR or JPEG file.
pub fn read_image(path: &Path) -> Result<Image> {
    let bytes = std::fs::read(path).map_err(|e| TextureError::io(path, e))?;
    read_image_bytes(path, &bytes)
}

/// [`read_image`] of a file already in memory; `path` is only for messages.
pub fn read_image_bytes(path: &Path, bytes: &[u8]) -> Result<Image> {
    match Format::sniff(bytes) {
        Some(Format::Tiff) => tiff::read(path, bytes),
        Some(Format::Png) => png::read(path, bytes),
        Some(Format::Exr) => exr::read(path, bytes),
        Some(Format::Jpeg) => jpeg::read(path, bytes),
        None => Err(TextureError::unsupported(
            path,
            "not a TIFF, PNG, OpenEXR or JPEG file (unknown signature)",
        )),
    }
}

/// The checked image of a decoder's output, or an error naming the mismatch.
fn assemble(
    path: &Path,
    (width, height, channels): (usize, usize, usize),
    depth: crate::Depth,
    data: Vec<f32>,
) -> Result<Image> {
    let got = data.len();
    Image::new(width, height, channels, depth, data).ok_or_else(|| {
        TextureError::unsupported(
            path,
            format!("{got} samples for {width}×{height} pixels of {channels} channels"),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signatures() {
        assert_eq!(Format::sniff(b"II*\0rest"), Some(Format::Tiff));
        assert_eq!(Format::sniff(b"MM\0*"), Some(Format::Tiff));
        assert_eq!(Format::sniff(b"\x89PNG\r\n\x1a\n"), Some(Format::Png));
        assert_eq!(
            Format::sniff(&[0x76, 0x2f, 0x31, 0x01, 2]),
            Some(Format::Exr)
        );
        assert_eq!(Format::sniff(&[0xff, 0xd8, 0xff, 0xe0]), Some(Format::Jpeg));
        assert_eq!(Format::sniff(b"II"), None);
        assert_eq!(Format::sniff(b"GIF89a"), None);
    }
}
