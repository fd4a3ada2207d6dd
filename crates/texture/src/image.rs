//! The one in-memory image type every reader produces and every later stage consumes.
//!
//! Textures come in many files (8-bit PNG, 16-bit TIFF, half-float EXR...) but filtering
//! wants one representation: 32-bit floats, interleaved, with integer formats scaled to
//! [0, 1]. The source precision is remembered ([`Depth`]) so that `MakeTexture` can write
//! its levels at the input's bit depth instead of inflating an 8-bit map fourfold.

/// The precision an image was stored at.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Depth {
    U8,
    U16,
    F32,
}

/// An image of 1 to 4 channels, row-major with the top row first, channels interleaved.
///
/// Texture coordinates follow RenderMan: `s` runs left to right across the columns and `t`
/// top to bottom down the rows, each over [0, 1]; pixel `(i, j)` is centred at
/// `s = (i + ½)/width`, `t = (j + ½)/height`.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    width: usize,
    height: usize,
    channels: usize,
    depth: Depth,
    data: Vec<f32>,
}

/// Largest side accepted, so that sizes times channels times 4 bytes never overflow and a
/// hostile header cannot ask for an absurd allocation by itself.
pub const MAX_SIDE: usize = 1 << 16;

impl Image {
    /// An image from interleaved values; `None` unless `data` holds exactly
    /// `channels · width · height` values, the channel count is 1 to 4 and neither side is
    /// zero or larger than [`MAX_SIDE`].
    pub fn new(
        width: usize,
        height: usize,
        channels: usize,
        depth: Depth,
        data: Vec<f32>,
    ) -> Option<Image> {
        let ok = (1..=MAX_SIDE).contains(&width)
            && (1..=MAX_SIDE).contains(&height)
            && (1..=4).contains(&channels)
            && width
                .checked_mul(height)
                .and_then(|n| n.checked_mul(channels))
                == Some(data.len());
        ok.then_some(Image {
            width,
            height,
            channels,
            depth,
            data,
        })
    }

    /// A `width × height` image of one colour (its length gives the channel count).
    pub fn filled(width: usize, height: usize, value: &[f32]) -> Option<Image> {
        let n = width.checked_mul(height)?;
        let data = value
            .iter()
            .copied()
            .cycle()
            .take(n.checked_mul(value.len())?)
            .collect();
        Image::new(width, height, value.len(), Depth::F32, data)
    }

    pub fn width(&self) -> usize {
        self.width
    }

    pub fn height(&self) -> usize {
        self.height
    }

    pub fn channels(&self) -> usize {
        self.channels
    }

    pub fn depth(&self) -> Depth {
        self.depth
    }

    /// The interleaved values.
    pub fn data(&self) -> &[f32] {
        &self.data
    }

    /// The values of pixel `(i, j)` (column, row).
    ///
    /// # Panics
    /// If the pixel is outside the image, like slice indexing.
    pub fn pixel(&self, i: usize, j: usize) -> &[f32] {
        assert!(
            i < self.width && j < self.height,
            "pixel ({i}, {j}) outside the image"
        );
        let k = self.channels * (j * self.width + i);
        &self.data[k..k + self.channels]
    }

    /// The mean of each channel.
    pub fn mean(&self) -> Vec<f32> {
        let mut sum = vec![0.0f64; self.channels];
        for px in self.data.chunks_exact(self.channels) {
            for (s, v) in sum.iter_mut().zip(px) {
                *s += *v as f64;
            }
        }
        let n = (self.width * self.height) as f64;
        sum.iter().map(|s| (s / n) as f32).collect()
    }

    /// Bytes the values take in memory.
    pub fn bytes(&self) -> usize {
        self.data.len() * 4
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_are_checked() {
        assert!(Image::new(2, 2, 3, Depth::U8, vec![0.0; 12]).is_some());
        assert!(Image::new(2, 2, 3, Depth::U8, vec![0.0; 11]).is_none());
        assert!(Image::new(0, 2, 1, Depth::U8, vec![]).is_none());
        assert!(Image::new(1, 1, 5, Depth::U8, vec![0.0; 5]).is_none());
        assert!(Image::new(usize::MAX, 2, 1, Depth::U8, vec![]).is_none());
    }

    #[test]
    fn pixels_and_mean() {
        let img = Image::new(2, 1, 2, Depth::F32, vec![0.0, 1.0, 0.5, 3.0]).unwrap();
        assert_eq!(img.pixel(1, 0), &[0.5, 3.0]);
        assert_eq!(img.mean(), vec![0.25, 2.0]);
        assert_eq!(Image::filled(3, 2, &[0.5]).unwrap().mean(), vec![0.5]);
    }
}
