//! Procedural stand-ins for the thesis's texture maps, "a santa motif" and "a flower
//! motif" (thesis figs. 3.1 and 3.2), and the book cover of its chapter 1 example (fig.
//! 1.1, the cover of Preparata and Shamos's *Computational Geometry*), none of which were
//! published as files.
//!
//! Both are 256×256 RGB, built from discs, a triangle and rectangles with 4×4 supersampling
//! for smooth edges. Only `+ − × ÷` and `sqrt` are used — operations IEEE 754 rounds
//! exactly — so the images are the same bytes on every platform; the committed files
//! (examples/thesis/santa.tif, flowers.tif) are checked against them by a test. The flower
//! motif tiles periodically (it is a 4×4 grid of 64-pixel cells), so it wraps without a
//! seam, as texture_mapper's periodic lookup will show.

use std::path::Path;

use tiff::encoder::{TiffEncoder, colortype::RGB8};

/// An 8-bit RGB image, row-major, the top row first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Motif {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<u8>,
}

/// The side of both motifs.
pub const SIZE: u32 = 256;

type Rgb = [f64; 3];

const RED: Rgb = [0.80, 0.08, 0.10];
const DARK_RED: Rgb = [0.62, 0.03, 0.06];
const WHITE: Rgb = [1.0, 1.0, 1.0];
const SKIN: Rgb = [1.0, 0.80, 0.66];
const NOSE: Rgb = [0.93, 0.52, 0.50];
const BLACK: Rgb = [0.05, 0.05, 0.05];
const LEAF: Rgb = [0.18, 0.50, 0.22];
const LEAF_LIGHT: Rgb = [0.30, 0.62, 0.30];
const YELLOW: Rgb = [1.0, 0.84, 0.20];
const COVER_BLUE: Rgb = [0.10, 0.18, 0.45];
const CREAM: Rgb = [0.95, 0.90, 0.75];
const INK: Rgb = [0.12, 0.10, 0.20];
const PETALS: [Rgb; 3] = [[0.95, 0.45, 0.65], [0.60, 0.45, 0.90], [1.0, 1.0, 1.0]];

fn disc(x: f64, y: f64, cx: f64, cy: f64, r: f64) -> bool {
    (x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r
}

/// The santa motif: a face with a white beard under a red hat with a white brim and
/// pom-pom, on a red ground dotted with white snowflakes.
fn santa_at(x: f64, y: f64) -> Rgb {
    let mut c = RED;
    // Snow: white dots on a 32-pixel grid, alternate rows shifted by half a cell.
    let row = (y / 32.0).floor();
    let shift = if row % 2.0 == 0.0 { 0.0 } else { 16.0 };
    let gx = (x + shift) % 32.0;
    let gy = y % 32.0;
    if disc(gx, gy, 16.0, 16.0, 3.0) {
        c = WHITE;
    }
    // Face, and a beard over its lower half.
    if disc(x, y, 128.0, 140.0, 52.0) {
        c = SKIN;
    }
    if y > 148.0 && disc(x, y, 128.0, 146.0, 64.0) {
        c = WHITE;
    }
    // Hat: a triangle from the brim up to the pom-pom, bent to the right.
    let (ax, ay) = (168.0, 34.0);
    let (bx, by) = (76.0, 108.0);
    let (ex, ey) = (180.0, 108.0);
    let side = |px: f64, py: f64, qx: f64, qy: f64| (qx - px) * (y - py) - (qy - py) * (x - px);
    let inside_hat = {
        let s1 = side(ax, ay, bx, by);
        let s2 = side(bx, by, ex, ey);
        let s3 = side(ex, ey, ax, ay);
        (s1 >= 0.0 && s2 >= 0.0 && s3 >= 0.0) || (s1 <= 0.0 && s2 <= 0.0 && s3 <= 0.0)
    };
    if inside_hat {
        c = DARK_RED;
    }
    if (70.0..=186.0).contains(&x) && (100.0..=120.0).contains(&y) {
        c = WHITE;
    }
    if disc(x, y, ax, ay, 14.0) {
        c = WHITE;
    }
    // Eyes, nose and a mouth in the beard.
    if disc(x, y, 108.0, 138.0, 6.0) || disc(x, y, 148.0, 138.0, 6.0) {
        c = BLACK;
    }
    if disc(x, y, 128.0, 154.0, 9.0) {
        c = NOSE;
    }
    if disc(x, y, 128.0, 176.0, 10.0) && y > 176.0 {
        c = DARK_RED;
    }
    c
}

/// The book cover: a blue cover with a cream title band (two lines of "text" bars), a
/// convex polygon drawn in white around a scatter of yellow points (computational
/// geometry's emblem: a convex hull), and a cream author line at the foot.
fn book_cover_at(x: f64, y: f64) -> Rgb {
    let mut c = COVER_BLUE;
    if (24.0..=76.0).contains(&y) {
        c = CREAM;
        // Title "words": bars with gaps, on two lines.
        let word = |x0: f64, x1: f64| (x0..=x1).contains(&x);
        let line1 = (34.0..=46.0).contains(&y)
            && (word(36.0, 104.0) || word(114.0, 162.0) || word(172.0, 220.0));
        let line2 = (54.0..=66.0).contains(&y) && (word(60.0, 124.0) || word(134.0, 196.0));
        if line1 || line2 {
            c = INK;
        }
    }
    // The hull: a hexagon's outline, 4 pixels wide, around (128, 156).
    let (cx, cy) = (128.0, 156.0);
    let h = 3.0f64.sqrt() / 2.0;
    let inside = |r: f64| {
        // A regular hexagon with flat top and bottom: |dy| ≤ h r and the slanted sides.
        let (dx, dy) = ((x - cx).abs(), (y - cy).abs());
        dy <= h * r && h * dx + 0.5 * dy <= h * r
    };
    if inside(64.0) && !inside(60.0) {
        c = WHITE;
    }
    for (px, py) in [
        (100.0, 140.0),
        (150.0, 130.0),
        (128.0, 172.0),
        (112.0, 184.0),
        (160.0, 170.0),
        (90.0, 160.0),
        (134.0, 150.0),
    ] {
        if disc(x, y, px, py, 4.0) {
            c = YELLOW;
        }
    }
    if (226.0..=238.0).contains(&y) && ((70.0..=120.0).contains(&x) || (132.0..=186.0).contains(&x))
    {
        c = CREAM;
    }
    c
}

/// The flower motif: six-petalled flowers on a green ground with lighter diagonal bands,
/// one per 64-pixel cell, alternate rows shifted by half a cell, petals in three colours.
fn flowers_at(x: f64, y: f64) -> Rgb {
    let cell = 64.0;
    let row = (y / cell).floor();
    let shifted = (x + if row % 2.0 == 0.0 { 0.0 } else { cell / 2.0 }) % 256.0;
    let col = (shifted / cell).floor();
    let lx = shifted - col * cell - cell / 2.0;
    let ly = y - row * cell - cell / 2.0;
    // Diagonal bands with a period dividing 256 in both directions, so the tile wraps.
    let band = (x + y) % 64.0;
    let mut c = if band < 20.0 { LEAF_LIGHT } else { LEAF };
    let petal = PETALS[((row.rem_euclid(4.0) * 4.0 + col) % 3.0) as usize];
    let h = 3.0f64.sqrt() / 2.0;
    let dirs = [
        (1.0, 0.0),
        (0.5, h),
        (-0.5, h),
        (-1.0, 0.0),
        (-0.5, -h),
        (0.5, -h),
    ];
    let (reach, r) = (14.0, 10.0);
    if dirs
        .iter()
        .any(|(dx, dy)| disc(lx, ly, dx * reach, dy * reach, r))
    {
        c = petal;
    }
    if disc(lx, ly, 0.0, 0.0, 7.5) {
        c = YELLOW;
    }
    c
}

fn render(f: impl Fn(f64, f64) -> Rgb) -> Motif {
    const SS: u32 = 4;
    let mut rgb = Vec::with_capacity((SIZE * SIZE * 3) as usize);
    for j in 0..SIZE {
        for i in 0..SIZE {
            let mut sum = [0.0; 3];
            for sj in 0..SS {
                for si in 0..SS {
                    let x = i as f64 + (si as f64 + 0.5) / SS as f64;
                    let y = j as f64 + (sj as f64 + 0.5) / SS as f64;
                    let c = f(x, y);
                    for k in 0..3 {
                        sum[k] += c[k];
                    }
                }
            }
            for s in sum {
                let v = s / (SS * SS) as f64;
                rgb.push((v * 255.0 + 0.5).clamp(0.0, 255.0) as u8);
            }
        }
    }
    Motif {
        width: SIZE,
        height: SIZE,
        rgb,
    }
}

/// The santa motif (256×256).
pub fn santa() -> Motif {
    render(santa_at)
}

/// The flower motif (256×256, periodic).
pub fn flowers() -> Motif {
    render(flowers_at)
}

/// The book cover of the thesis's chapter 1 example (256×256).
pub fn book_cover() -> Motif {
    render(book_cover_at)
}

impl Motif {
    /// Writes the image as an uncompressed 8-bit RGB TIFF.
    pub fn write_tiff(&self, path: &Path) -> Result<(), tiff::TiffError> {
        let file = std::fs::File::create(path)?;
        let mut enc = TiffEncoder::new(std::io::BufWriter::new(file))?;
        enc.write_image::<RGB8>(self.width, self.height, &self.rgb)
    }

    /// The image as a texture.
    pub fn to_texture(&self) -> Option<crate::Texture> {
        let rgb = self.rgb.iter().map(|&v| v as f32 / 255.0).collect();
        crate::Texture::from_rgb(self.width as usize, self.height as usize, rgb)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn motifs_have_their_size_and_colours() {
        let s = santa();
        assert_eq!(s.rgb.len(), 256 * 256 * 3);
        let px = |m: &Motif, i: usize, j: usize| {
            let k = 3 * (j * 256 + i);
            [m.rgb[k], m.rgb[k + 1], m.rgb[k + 2]]
        };
        // Red ground in a corner away from the snow dots, white brim, skin cheek.
        assert_eq!(px(&s, 2, 2), [204, 20, 26]);
        assert_eq!(px(&s, 128, 110), [255, 255, 255]);
        assert_eq!(px(&s, 100, 125), [255, 204, 168]);
        let f = flowers();
        // A flower's yellow heart at a cell centre.
        assert_eq!(px(&f, 32, 32), [255, 214, 51]);
        let b = book_cover();
        // Blue ground, cream title band, a title bar, the hull's white outline (its left
        // corner at x = 64), a yellow point.
        assert_eq!(px(&b, 4, 120), [26, 46, 115]);
        assert_eq!(px(&b, 20, 30), [242, 230, 191]);
        assert_eq!(px(&b, 50, 40), [31, 26, 51]);
        assert_eq!(px(&b, 66, 156), [255, 255, 255]);
        assert_eq!(px(&b, 100, 140), [255, 214, 51]);
    }

    #[test]
    fn the_flower_motif_tiles() {
        // Exactly periodic with period 256 in x and y, so a periodic lookup has no seam.
        // Dyadic coordinates, like the supersamples, keep the arithmetic exact (a sample
        // can sit exactly on a petal's edge).
        for j in 0..64 {
            for i in 0..64 {
                let (x, y) = (i as f64 * 4.125 + 0.375, j as f64 * 4.125 + 0.625);
                let c = flowers_at(x, y);
                assert_eq!(c, flowers_at(x + 256.0, y), "({x}, {y})");
                assert_eq!(c, flowers_at(x, y + 256.0), "({x}, {y})");
            }
        }
        assert_eq!(flowers(), flowers());
    }
}
