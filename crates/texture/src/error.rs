//! Why a texture could not be read, made or found.
//!
//! One error type for the whole crate, because its callers (the shading library, the
//! `MakeTexture` request, `stipple maketexture`) all do the same thing with any of these:
//! report it once, with the file's path, and carry on. Decoder errors of the four image
//! crates are kept as their messages so that this type does not expose their versions.

use std::path::{Path, PathBuf};

/// Why a texture could not be had.
#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    #[error("texture \"{name}\" not found (looked in: {searched})")]
    NotFound { name: String, searched: String },
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The file is not a readable image of its format (bad, truncated, or hostile).
    #[error("{}: not a readable {format} file: {message}", path.display())]
    Decode {
        path: PathBuf,
        format: &'static str,
        message: String,
    },
    /// A readable file whose contents this crate does not handle.
    #[error("{}: unsupported texture: {what}", path.display())]
    Unsupported { path: PathBuf, what: String },
    /// Arguments that make no texture (an empty image list, a bad field of view...).
    #[error("{what}")]
    Invalid { what: String },
}

impl TextureError {
    pub(crate) fn io(path: &Path, source: std::io::Error) -> TextureError {
        TextureError::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    pub(crate) fn decode(
        path: &Path,
        format: &'static str,
        message: impl ToString,
    ) -> TextureError {
        TextureError::Decode {
            path: path.to_path_buf(),
            format,
            message: message.to_string(),
        }
    }

    pub(crate) fn unsupported(path: &Path, what: impl Into<String>) -> TextureError {
        TextureError::Unsupported {
            path: path.to_path_buf(),
            what: what.into(),
        }
    }

    pub(crate) fn invalid(what: impl Into<String>) -> TextureError {
        TextureError::Invalid { what: what.into() }
    }
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, TextureError>;
