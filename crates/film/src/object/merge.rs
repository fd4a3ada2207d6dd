//! Adding one object image into another: the sums of Step 6 are sums, so the object
//! image of a primitive sampled in parts is the sum of the parts' images.
//!
//! Why: a primitive that fills the frame is one object image fed by one thread, and its
//! sends are most of its time (thesis Step 6). The renderer may instead cut such a
//! primitive's u-v rectangle into a fixed grid of parts, sample each part into an object
//! image of its own on any thread, and add the parts into the primitive's image in a fixed
//! order before Step 1. Every per-pixel quantity (the filtered sums, the tallies, the
//! coverage) is additive, so the result is the one object image of the thesis, computed in
//! parallel without any locking, and the same bytes whatever the thread count (the order of
//! the additions is the parts' order, not the schedule's).

use std::sync::Arc;

use super::{ACC, ObjectImage, TAL};
use crate::error::{FilmError, Result};

impl ObjectImage {
    /// Adds `part` into this image: every filtered sum, tally and coverage of its pixels,
    /// and its counts. `part` must have been made for the same frame, sides, samples per
    /// pixel and filter (the same shared filter), and its pixels must lie inside this
    /// image's.
    pub fn absorb(&mut self, part: &ObjectImage) -> Result<()> {
        let compatible = part.frame == self.frame
            && part.sides == self.sides
            && part.samples_per_pixel == self.samples_per_pixel
            && Arc::ptr_eq(&part.filter, &self.filter);
        if !compatible {
            return Err(FilmError::BadSetting {
                what: "object image part",
                why: "made for another frame, sides, sampling rate or filter".into(),
            });
        }
        if !self.rect.contains_rect(&part.rect) {
            return Err(FilmError::BadSetting {
                what: "object image part",
                why: format!(
                    "its pixels {:?} are not inside the image's {:?}",
                    part.rect, self.rect
                ),
            });
        }
        let ns = Self::nsides(self.sides);
        let (w, pw) = (self.rect.width() as usize, part.rect.width() as usize);
        if pw > 0 {
            let dx = (part.rect.x0 - self.rect.x0) as usize;
            let dy = (part.rect.y0 - self.rect.y0) as usize;
            for row in 0..part.rect.height() as usize {
                let (dst, src) = ((dy + row) * w + dx, row * pw);
                let add = |to: &mut [f32], from: &[f32], per: usize| {
                    let n = pw * ns * per;
                    let to = &mut to[dst * ns * per..][..n];
                    for (t, f) in to.iter_mut().zip(&from[src * ns * per..][..n]) {
                        *t += f;
                    }
                };
                add(&mut self.acc, &part.acc, ACC);
                add(&mut self.tally, &part.tally, TAL);
                add(&mut self.cov, &part.cov, 1);
            }
        }
        self.tallied += part.tallied;
        self.coverage_sent |= part.coverage_sent;
        self.covered |= part.covered;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use crate::filter::PixelFilter;
    use crate::object::{CoverageBatch, ObjectImage, PointBatch, Sides};
    use crate::rect::PixelRect;

    thread_local! {
        static FILTER: Arc<PixelFilter> =
            Arc::new(PixelFilter::from_name("gaussian", 2.0, 2.0).unwrap());
    }

    fn image(bounds: [f32; 4], sides: Sides) -> ObjectImage {
        let filter = FILTER.with(Arc::clone);
        ObjectImage::new(bounds, PixelRect::frame(32, 32), filter, sides, 4.0).unwrap()
    }

    /// A few points and an octagon around (cx, cy), some back-facing.
    fn send_around(img: &mut ObjectImage, cx: f32, cy: f32) {
        let xs: Vec<f32> = (0..12).map(|k| cx + 0.37 * k as f32 - 2.0).collect();
        let ys: Vec<f32> = (0..12).map(|k| cy + 0.23 * k as f32 - 1.3).collect();
        let zs = vec![0.5; 12];
        let c: Vec<f32> = (0..12).map(|k| k as f32 / 12.0).collect();
        let o = vec![1.0; 12];
        let front: Vec<bool> = (0..12).map(|k| k % 3 != 0).collect();
        img.send(&PointBatch {
            x: &xs,
            y: &ys,
            z: &zs,
            color: [&c, &c, &c],
            opacity: [&o, &o, &o],
            front: &front,
        })
        .unwrap();
        let ang = |k: usize| k as f32 * std::f32::consts::TAU / 8.0;
        let px: Vec<f32> = (0..8).map(|k| cx + 1.7 * ang(k).cos()).collect();
        let py: Vec<f32> = (0..8).map(|k| cy + 1.7 * ang(k).sin()).collect();
        img.send_coverage(&CoverageBatch {
            poly_x: &px,
            poly_y: &py,
            z: &[0.5],
            front: &[true],
        })
        .unwrap();
    }

    #[test]
    fn parts_added_give_the_whole_image() {
        for sides in [Sides::One, Sides::Two] {
            // The whole: both groups into one image.
            let mut whole = image([2.0, 2.0, 28.0, 28.0], sides);
            send_around(&mut whole, 8.0, 9.0);
            send_around(&mut whole, 20.0, 18.0);
            // The parts: each group into an image of its own, added into an empty whole.
            let mut merged = image([2.0, 2.0, 28.0, 28.0], sides);
            let mut a = image([4.0, 5.0, 12.0, 13.0], sides);
            let mut b = image([16.0, 14.0, 24.0, 22.0], sides);
            send_around(&mut a, 8.0, 9.0);
            send_around(&mut b, 20.0, 18.0);
            merged.absorb(&a).unwrap();
            merged.absorb(&b).unwrap();
            let (l1, l2) = (whole.finalize().unwrap(), merged.finalize().unwrap());
            assert_eq!(l1.rect, l2.rect);
            for p in 0..l1.color.len() {
                for k in 0..3 {
                    assert!(
                        (l1.color[p][k] - l2.color[p][k]).abs() < 1e-5,
                        "{sides:?} {p}"
                    );
                }
                assert!((l1.z[p] - l2.z[p]).abs() < 1e-5 || l1.z[p] == l2.z[p]);
            }
        }
    }

    #[test]
    fn a_part_outside_or_unlike_the_image_is_refused() {
        let mut whole = image([2.0, 2.0, 12.0, 12.0], Sides::One);
        let outside = image([10.0, 10.0, 28.0, 28.0], Sides::One);
        assert!(whole.absorb(&outside).is_err());
        let two = image([4.0, 4.0, 8.0, 8.0], Sides::Two);
        assert!(whole.absorb(&two).is_err());
    }
}
