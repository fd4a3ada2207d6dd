//! Display drivers: `Display "name" "driver" "mode"` turned into a file.
//!
//! - `"tiff"` and `"file"` (RenderMan's "the renderer's default file format", TIFF here):
//!   8, 16 or 32-bit unsigned per the colour and depth `Quantize` (the larger need wins), or
//!   32-bit float if either is float; alpha is marked `ExtraSamples = 1` (associated alpha,
//!   the pixels being premultiplied), depth is an unspecified extra sample.
//! - `"png"`: 8 or 16 bit; PNG has no depth channel, so z is dropped unless it is the only
//!   channel (a warning says so); float quantization is written as 16-bit.
//! - `"openexr"` / `"exr"`: 32-bit float channels R, G, B, A, Z, unquantized.
//! - `"zfile"`: PRMan's depth file (mode `"z"` only), with the view matrices of
//!   [`OutputSettings::matrices`] ([`zfile_out`]).
//! - `"framebuffer"`: no window exists yet, so the image is written as TIFF to a file named
//!   after the display, with a warning the first time.
//!
//! Every file is written to a temporary file in the destination directory and renamed over
//! the destination ([`atomic`]), so a crash or kill leaves the old file or the new one, never
//! a torn one.

pub mod atomic;
mod exr_out;
mod png_out;
mod samples;
mod tiff_out;
pub mod zfile_out;

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::error::{FilmError, Result};
use crate::image::{DisplayMode, FloatImage};
use crate::quantize::{Exposure, Quantize};

/// A display driver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Driver {
    /// `"tiff"` or `"file"`.
    Tiff,
    /// `"png"`.
    Png,
    /// `"openexr"` or `"exr"`.
    Exr,
    /// `"framebuffer"` (written as a TIFF file for now).
    Framebuffer,
    /// `"zfile"`.
    ZFile,
}

impl Driver {
    /// Looks a driver up by its RIB name.
    pub fn from_name(name: &str) -> Result<Self> {
        Ok(match name {
            "tiff" | "file" => Self::Tiff,
            "png" => Self::Png,
            "openexr" | "exr" => Self::Exr,
            "framebuffer" => Self::Framebuffer,
            "zfile" => Self::ZFile,
            other => return Err(FilmError::UnknownDriver(other.to_owned())),
        })
    }
}

/// The image options that shape the written values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputSettings {
    /// `Exposure`, applied to colour.
    pub exposure: Exposure,
    /// `Quantize "rgba"`.
    pub color: Quantize,
    /// `Quantize "z"`.
    pub depth: Quantize,
    /// The view matrices a zfile records; `None` writes identities (a renderer that knows
    /// its camera passes them).
    pub matrices: Option<ViewMatrices>,
}

/// The matrices of the camera that rendered a depth image, row-major as RenderMan writes
/// matrices (a point is a row vector on the left).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewMatrices {
    /// World to screen, `Np`.
    pub world_to_screen: [f32; 16],
    /// World to camera, `Nl`.
    pub world_to_camera: [f32; 16],
}

impl ViewMatrices {
    /// Both matrices the identity.
    pub const IDENTITY: ViewMatrices = ViewMatrices {
        world_to_screen: IDENTITY_4X4,
        world_to_camera: IDENTITY_4X4,
    };
}

/// The 4 x 4 identity, row-major.
const IDENTITY_4X4: [f32; 16] = [
    1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
];

impl Default for OutputSettings {
    fn default() -> Self {
        Self {
            exposure: Exposure::default(),
            color: Quantize::RGBA_DEFAULT,
            depth: Quantize::Z_DEFAULT,
            matrices: None,
        }
    }
}

static FRAMEBUFFER_WARNED: AtomicBool = AtomicBool::new(false);

/// Writes `image` to `path` with `driver` and `mode`; returns the warnings to show the user.
pub fn write_display(
    image: &FloatImage,
    path: &Path,
    driver: Driver,
    mode: DisplayMode,
    settings: &OutputSettings,
) -> Result<Vec<String>> {
    if image.is_empty() {
        return Err(FilmError::BadSize(format!(
            "cannot write a {} x {} image to \"{}\"",
            image.width(),
            image.height(),
            path.display()
        )));
    }
    let mut warnings = Vec::new();
    match driver {
        Driver::Tiff => tiff_out::write(image, path, mode, settings, &mut warnings)?,
        Driver::Png => png_out::write(image, path, mode, settings, &mut warnings)?,
        Driver::Exr => exr_out::write(image, path, mode, settings)?,
        Driver::ZFile => zfile_out::write(image, path, mode, settings)?,
        Driver::Framebuffer => {
            if !FRAMEBUFFER_WARNED.swap(true, Ordering::Relaxed) {
                warnings.push(format!(
                    "no framebuffer window is available: writing display \"{}\" as a TIFF file instead",
                    path.display()
                ));
            }
            tiff_out::write(image, path, mode, settings, &mut warnings)?;
        }
    }
    Ok(warnings)
}

#[cfg(test)]
mod tests;
