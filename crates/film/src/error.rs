//! The one error type of the crate.
//!
//! Every failure names what was wrong in words a user can act on (which filter name, which
//! width, which file); the renderer adds the RIB location, which this crate never sees.

use std::path::PathBuf;

/// Everything that can go wrong in the film stage.
#[derive(Debug, thiserror::Error)]
pub enum FilmError {
    /// `PixelFilter` named a filter this crate does not know.
    #[error(
        "unknown pixel filter \"{0}\" (known: box, triangle, catmull-rom, sinc, gaussian, mitchell, blackman-harris, disk)"
    )]
    UnknownFilter(String),
    /// A filter width that is not a positive finite number of sensible size.
    #[error(
        "pixel filter width {xwidth} x {ywidth} is invalid (each must be finite and in (0, {max}])"
    )]
    BadFilterWidth {
        /// The x width given.
        xwidth: f32,
        /// The y width given.
        ywidth: f32,
        /// The largest width accepted.
        max: f32,
    },
    /// `Display` named a mode this crate does not know.
    #[error("unknown display mode \"{0}\" (known: rgb, rgba, a, z, az, rgbz, rgbaz)")]
    UnknownMode(String),
    /// `Display` named a driver this crate does not know.
    #[error(
        "unknown display driver \"{0}\" (known: file, tiff, png, openexr, exr, zfile, framebuffer)"
    )]
    UnknownDriver(String),
    /// Exposure or Quantize values that cannot be applied.
    #[error("invalid {what}: {why}")]
    BadSetting {
        /// Which request or setting.
        what: &'static str,
        /// Why it was refused.
        why: String,
    },
    /// An image or object image with impossible dimensions.
    #[error("invalid image size: {0}")]
    BadSize(String),
    /// A batch of points whose arrays do not all have the same length.
    #[error("point batch arrays differ in length: {0}")]
    BatchLength(String),
    /// A layer composited into a scene image with a different frame.
    #[error("layer does not fit the scene image: {0}")]
    LayerMismatch(String),
    /// Writing an image file failed.
    #[error("cannot write image \"{path}\": {why}")]
    Write {
        /// The destination.
        path: PathBuf,
        /// What the I/O or encoder layer said.
        why: String,
    },
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, FilmError>;
