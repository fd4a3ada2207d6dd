//! # texture — texture maps for stipple
pub mod error;
pub mod filter;
pub mod image;
pub mod mip;
pub mod read;
pub mod wrap;

pub use error::{Result, TextureError};
pub use filter::Filter;
pub use image::{Depth, Image};
pub use mip::{MipSpec, build_pyramid};
pub use read::{Format, read_image};
pub use wrap::Wrap;
pub mod cache;
pub mod env;
pub mod file;
pub mod lookup;
pub mod meta;
pub mod texture;
