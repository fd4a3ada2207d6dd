//! Imager shaders: run over the finished image's pixels — colour and alpha, after
//! filtering and before exposure and quantisation — as the last step of a frame.
//!
//! The spec's imager globals are `Ci`, `Oi`, `alpha` and `P` (the pixel's raster
//! position). The film keeps one alpha per pixel rather than an RGB opacity, so
//! [`ImagerPixels`] carries `Ci` (premultiplied, as rendered), `alpha` and the raster
//! position of each pixel's centre. [`apply_rgba`] runs a shader over an RGBA image row
//! by row, so an imager, like every other shader here, sees batches.
//!
//! Built in, from RISpec 3.2 Appendix A:
//!
//! ```text
//! imager background(color background = 1) {
//!     Ci += (1 - alpha) * background;
//!     alpha = 1; }
//! ```
//!
//! which is the image composited over an opaque background colour. The `bgcolor` of
//! BMRT's and Aqsis's `background.sl` is accepted too (multiplied in, as they do).

use std::fmt::Debug;

use glam::Vec3;

use crate::batch::V3Mut;

/// A batch of pixels: colour and alpha in and out, and where each pixel is.
#[derive(Debug)]
pub struct ImagerPixels<'a> {
    /// Premultiplied colour.
    pub ci: V3Mut<'a>,
    pub alpha: &'a mut [f32],
    /// The raster x and y of each pixel's centre.
    pub x: &'a [f32],
    pub y: &'a [f32],
}

impl ImagerPixels<'_> {
    /// The number of pixels all fields agree on (the shortest slice).
    pub fn len(&self) -> usize {
        self.ci
            .iter()
            .map(|c| c.len())
            .chain([self.alpha.len(), self.x.len(), self.y.len()])
            .min()
            .unwrap_or(0)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// An imager shader.
pub trait ImagerShader: Send + Sync + Debug {
    /// The shader's name as the RIB gave it.
    fn name(&self) -> &str;

    /// Rewrites the colour and alpha of the first [`ImagerPixels::len`] pixels.
    fn image(&self, pixels: &mut ImagerPixels<'_>);
}

/// Runs `shader` over an RGBA image of `width` pixels per row, stored row-major (the top
/// row first); a final partial row is processed too. `width` 0 does nothing.
pub fn apply_rgba(shader: &dyn ImagerShader, rgba: &mut [[f32; 4]], width: usize) {
    if width == 0 {
        return;
    }
    let mut ci: [Vec<f32>; 3] = std::array::from_fn(|_| Vec::with_capacity(width));
    let mut alpha = Vec::with_capacity(width);
    let mut x = Vec::with_capacity(width);
    let mut y = Vec::with_capacity(width);
    for (j, row) in rgba.chunks_mut(width).enumerate() {
        for c in ci.iter_mut() {
            c.clear();
        }
        alpha.clear();
        x.clear();
        y.clear();
        for (i, px) in row.iter().enumerate() {
            for (c, v) in ci.iter_mut().zip(px) {
                c.push(*v);
            }
            alpha.push(px[3]);
            x.push(i as f32 + 0.5);
            y.push(j as f32 + 0.5);
        }
        {
            let [r, g, b] = &mut ci;
            let mut batch = ImagerPixels {
                ci: [r, g, b],
                alpha: &mut alpha,
                x: &x,
                y: &y,
            };
            shader.image(&mut batch);
        }
        for (k, px) in row.iter_mut().enumerate() {
            *px = [ci[0][k], ci[1][k], ci[2][k], alpha[k]];
        }
    }
}

/// `background`: composites the image over an opaque colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Background {
    pub background: Vec3,
}

impl Default for Background {
    fn default() -> Self {
        Background {
            background: Vec3::ONE,
        }
    }
}

impl ImagerShader for Background {
    fn name(&self) -> &str {
        "background"
    }

    fn image(&self, pixels: &mut ImagerPixels<'_>) {
        let bg = self.background.to_array();
        for k in 0..pixels.len() {
            let clear = 1.0 - pixels.alpha[k];
            for (c, b) in pixels.ci.iter_mut().zip(bg) {
                c[k] += clear * b;
            }
            pixels.alpha[k] = 1.0;
        }
    }
}
