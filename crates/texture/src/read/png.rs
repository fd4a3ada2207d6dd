//! PNG through the `png` crate. Palettes, low bit depths and transparency chunks are
//! expanded by the decoder, so what arrives is 8 or 16 bits of grey, grey + alpha, RGB or
//! RGBA; 16-bit samples are big-endian in the buffer.

use std::io::Cursor;
use std::path::Path;

use png::{BitDepth, ColorType, Transformations};

use crate::error::{Result, TextureError};
use crate::image::{Depth, Image};

pub(super) fn read(path: &Path, bytes: &[u8]) -> Result<Image> {
    let err = |e: png::DecodingError| TextureError::decode(path, "PNG", e);
    let mut dec = png::Decoder::new(Cursor::new(bytes));
    dec.set_transformations(Transformations::EXPAND);
    let mut reader = dec.read_info().map_err(err)?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| TextureError::unsupported(path, "PNG too large"))?;
    let mut buf = vec![0; size];
    let info = reader.next_frame(&mut buf).map_err(err)?;
    buf.truncate(info.buffer_size());
    let channels = match info.color_type {
        ColorType::Grayscale => 1,
        ColorType::GrayscaleAlpha => 2,
        ColorType::Rgb => 3,
        ColorType::Rgba => 4,
        ColorType::Indexed => {
            return Err(TextureError::unsupported(path, "PNG palette not expanded"));
        }
    };
    let (w, h) = (info.width as usize, info.height as usize);
    // Rows may carry no padding at 8 and 16 bits, so the buffer is the pixels in order.
    let (depth, data) = match info.bit_depth {
        BitDepth::Eight => (Depth::U8, buf.iter().map(|&x| x as f32 / 255.0).collect()),
        BitDepth::Sixteen => (
            Depth::U16,
            buf.chunks_exact(2)
                .map(|b| u16::from_be_bytes([b[0], b[1]]) as f32 / 65535.0)
                .collect(),
        ),
        other => {
            return Err(TextureError::unsupported(
                path,
                format!("PNG bit depth {other:?} after expansion"),
            ));
        }
    };
    super::assemble(path, (w, h, channels), depth, data)
}
