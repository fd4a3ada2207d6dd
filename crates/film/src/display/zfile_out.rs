//! The `"zfile"` driver: PRMan's and BMRT's depth file, the input of shadow-map making.
//!
//! Little-endian: the magic number `0x2f0867ab` (i32), width and height (i16 each), the
//! world-to-screen matrix `Np` and the world-to-camera matrix `Nl` (16 f32 each, row-major as
//! RenderMan writes matrices), then `width × height` f32 depths, row by row from the top.
//! Depths are written as the image holds them, unexposed and unquantized; a pixel no surface
//! covered keeps the image's far value. Only mode `"z"` makes sense for it.

use std::io::Write;
use std::path::Path;

use crate::error::{FilmError, Result};
use crate::image::{Channel, DisplayMode, FloatImage};

use super::atomic::write_atomically;
use super::{OutputSettings, ViewMatrices};

/// The first four bytes of a zfile, as a little-endian i32.
pub const ZFILE_MAGIC: i32 = 0x2f08_67ab;

/// Bytes before the depths: magic, width, height, two matrices.
pub const ZFILE_HEADER_BYTES: usize = 4 + 2 + 2 + 2 * 16 * 4;

/// Writes a zfile.
pub(super) fn write(
    image: &FloatImage,
    path: &Path,
    mode: DisplayMode,
    s: &OutputSettings,
) -> Result<()> {
    if mode != DisplayMode::Z {
        return Err(FilmError::BadSetting {
            what: "zfile display",
            why: format!(
                "\"{}\" takes only mode \"z\" (a depth file has no colour or alpha)",
                path.display()
            ),
        });
    }
    let side = |v: u32| i16::try_from(v).ok();
    let (Some(width), Some(height)) = (side(image.width()), side(image.height())) else {
        return Err(FilmError::BadSize(format!(
            "a zfile stores sizes as 16-bit numbers: {} x {} does not fit (at most {} x {})",
            image.width(),
            image.height(),
            i16::MAX,
            i16::MAX
        )));
    };
    let matrices = s.matrices.unwrap_or(ViewMatrices::IDENTITY);
    let mut bytes = Vec::with_capacity(ZFILE_HEADER_BYTES + 4 * image.len());
    bytes.extend_from_slice(&ZFILE_MAGIC.to_le_bytes());
    bytes.extend_from_slice(&width.to_le_bytes());
    bytes.extend_from_slice(&height.to_le_bytes());
    for m in [matrices.world_to_screen, matrices.world_to_camera] {
        bytes.extend(m.iter().flat_map(|v| v.to_le_bytes()));
    }
    bytes.extend((0..image.len()).flat_map(|p| image.channel(p, Channel::Z).to_le_bytes()));
    write_atomically(path, |out| out.write_all(&bytes).map_err(|e| e.to_string()))
}
