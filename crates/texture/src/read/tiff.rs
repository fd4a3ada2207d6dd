//! TIFF through the `tiff` crate: 8/16/32-bit integer or 16/32/64-bit float samples, strips
//! or tiles, any compression the crate decodes, 1 to 4 channels (grey, grey + alpha, RGB,
//! RGBA). The decoder's default limits bound what a hostile header can make us allocate.

use std::io::Cursor;
use std::path::Path;

use tiff::ColorType;
use tiff::decoder::{Decoder, DecodingResult};

use crate::error::{Result, TextureError};
use crate::image::{Depth, Image};

pub(super) fn read(path: &Path, bytes: &[u8]) -> Result<Image> {
    let err = |e: tiff::TiffError| TextureError::decode(path, "TIFF", e);
    let mut dec = Decoder::new(Cursor::new(bytes)).map_err(err)?;
    let (w, h) = dec.dimensions().map_err(err)?;
    let channels = tiff_channels(path, dec.colortype().map_err(err)?)?;
    let (depth, data) = samples_to_f32(path, dec.read_image().map_err(err)?)?;
    super::assemble(path, (w as usize, h as usize, channels), depth, data)
}

/// The channel count of a TIFF colour type this crate reads.
pub(crate) fn tiff_channels(path: &Path, ct: ColorType) -> Result<usize> {
    match ct {
        ColorType::Gray(_) => Ok(1),
        ColorType::GrayA(_) => Ok(2),
        ColorType::RGB(_) => Ok(3),
        ColorType::RGBA(_) => Ok(4),
        other => Err(TextureError::unsupported(
            path,
            format!("TIFF colour type {other:?} (want grey, grey+alpha, RGB or RGBA)"),
        )),
    }
}

/// Decoded samples as floats: unsigned integers scaled to [0, 1], floats as stored.
pub(crate) fn samples_to_f32(path: &Path, samples: DecodingResult) -> Result<(Depth, Vec<f32>)> {
    Ok(match samples {
        DecodingResult::U8(v) => (Depth::U8, v.iter().map(|&x| x as f32 / 255.0).collect()),
        DecodingResult::U16(v) => (Depth::U16, v.iter().map(|&x| x as f32 / 65535.0).collect()),
        DecodingResult::U32(v) => (
            Depth::F32,
            v.iter()
                .map(|&x| (x as f64 / u32::MAX as f64) as f32)
                .collect(),
        ),
        DecodingResult::F16(v) => (Depth::F32, v.iter().map(|x| x.to_f32()).collect()),
        DecodingResult::F32(v) => (Depth::F32, v),
        DecodingResult::F64(v) => (Depth::F32, v.iter().map(|&x| x as f32).collect()),
        _ => {
            return Err(TextureError::unsupported(
                path,
                "signed TIFF samples (want unsigned integers or floats)",
            ));
        }
    })
}
