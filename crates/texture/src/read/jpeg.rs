//! JPEG through `zune-jpeg`: baseline and progressive, decoded to grey (for one-component
//! files) or RGB (YCbCr and the rest, converted by the decoder), 8 bits.

use std::io::Cursor;
use std::path::Path;

use zune_jpeg::JpegDecoder;
use zune_jpeg::zune_core::colorspace::ColorSpace;
use zune_jpeg::zune_core::options::DecoderOptions;

use crate::error::{Result, TextureError};
use crate::image::{Depth, Image};

pub(super) fn read(path: &Path, bytes: &[u8]) -> Result<Image> {
    let err = |e| TextureError::decode(path, "JPEG", format!("{e:?}"));
    let mut probe = JpegDecoder::new(Cursor::new(bytes));
    probe.decode_headers().map_err(err)?;
    let grey = probe.info().is_some_and(|i| i.components == 1);
    let out = if grey {
        ColorSpace::Luma
    } else {
        ColorSpace::RGB
    };
    let options = DecoderOptions::default().jpeg_set_out_colorspace(out);
    let mut dec = JpegDecoder::new_with_options(Cursor::new(bytes), options);
    let pixels = dec.decode().map_err(err)?;
    let info = dec
        .info()
        .ok_or_else(|| TextureError::decode(path, "JPEG", "no frame header"))?;
    let channels = match dec.output_colorspace() {
        Some(ColorSpace::Luma) => 1,
        Some(ColorSpace::RGB) => 3,
        other => {
            return Err(TextureError::unsupported(
                path,
                format!("JPEG decoded to {other:?}"),
            ));
        }
    };
    let data = pixels.iter().map(|&x| x as f32 / 255.0).collect();
    super::assemble(
        path,
        (info.width as usize, info.height as usize, channels),
        Depth::U8,
        data,
    )
}
