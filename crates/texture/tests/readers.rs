//! Every reader, on small files written here (TIFF through the tiff crate's encoder in
//! each layout and compression, PNG through png, OpenEXR through exr) or committed (two
//! 16×16 JPEGs made with libjpeg's cjpeg at quality 100: orange (200, 100, 50) and grey
//! 128), and bad files: each an error, none a panic.

use std::path::Path;

use texture::{Depth, Image, TextureError, read_image, read_image_bytes};
use tiff::encoder::{Compression, DeflateLevel, TiffEncoder, colortype};

fn close(a: &[f32], b: &[f32], tol: f32) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

fn tiff<C: colortype::ColorType>(path: &Path, w: u32, h: u32, data: &[C::Inner], comp: Compression)
where
    [C::Inner]: tiff::encoder::TiffValue,
{
    let file = std::fs::File::create(path).unwrap();
    TiffEncoder::new(file)
        .unwrap()
        .with_compression(comp)
        .write_image::<C>(w, h, data)
        .unwrap();
}

#[test]
fn tiff_bit_depths_channels_and_compressions() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("a.tif");
    for comp in [
        Compression::Uncompressed,
        Compression::Lzw,
        Compression::Deflate(DeflateLevel::Balanced),
        Compression::Packbits,
    ] {
        tiff::<colortype::RGB8>(&p, 2, 1, &[255, 0, 51, 0, 255, 102], comp);
        let img = read_image(&p).unwrap();
        assert_eq!(
            (img.width(), img.height(), img.channels(), img.depth()),
            (2, 1, 3, Depth::U8)
        );
        assert!(close(img.pixel(0, 0), &[1.0, 0.0, 0.2], 1e-6));
        assert!(close(img.pixel(1, 0), &[0.0, 1.0, 0.4], 1e-6));

        tiff::<colortype::RGBA16>(&p, 1, 2, &[65535, 0, 0, 65535, 0, 32768, 65535, 0], comp);
        let img = read_image(&p).unwrap();
        assert_eq!((img.channels(), img.depth()), (4, Depth::U16));
        assert!(close(
            img.pixel(0, 1),
            &[0.0, 32768.0 / 65535.0, 1.0, 0.0],
            1e-6
        ));

        tiff::<colortype::Gray8>(&p, 1, 1, &[51], comp);
        assert!(close(read_image(&p).unwrap().pixel(0, 0), &[0.2], 1e-6));

        tiff::<colortype::Gray16>(&p, 2, 1, &[0, 65535], comp);
        let img = read_image(&p).unwrap();
        assert_eq!((img.channels(), img.depth()), (1, Depth::U16));
        assert!(close(img.data(), &[0.0, 1.0], 1e-6));

        tiff::<colortype::RGB32Float>(&p, 1, 1, &[0.25, 1.5, -2.0], comp);
        let img = read_image(&p).unwrap();
        assert_eq!(img.depth(), Depth::F32);
        assert_eq!(img.pixel(0, 0), &[0.25, 1.5, -2.0], "floats kept as stored");

        tiff::<colortype::Gray32Float>(&p, 2, 1, &[0.5, 4.0], comp);
        assert_eq!(read_image(&p).unwrap().data(), &[0.5, 4.0]);
    }
}

#[test]
fn tiled_tiffs_read_as_images() {
    // A 40×24 grey map in 16×16 tiles (3 × 2 tiles, the last column and row partial),
    // written by the texture crate's own tiled writer: read back by the plain reader.
    let dir = tempfile::tempdir().unwrap();
    let data: Vec<f32> = (0..40 * 24).map(|k| (k % 251) as f32 / 255.0).collect();
    let img = Image::new(40, 24, 1, Depth::U8, data).unwrap();
    let p = dir.path().join("tiled.tx");
    texture::write_texture(&img, &p, &texture::MipSpec::default()).unwrap();
    let back = read_image(&p).unwrap();
    assert_eq!((back.width(), back.height()), (40, 24));
    assert!(close(back.data(), img.data(), 0.5 / 255.0));
}

#[test]
fn png_8_and_16_bit_grey_and_colour() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("x.png");
    let write = |ct, depth, w: u32, h: u32, bytes: &[u8]| {
        let file = std::fs::File::create(&p).unwrap();
        let mut enc = png::Encoder::new(file, w, h);
        enc.set_color(ct);
        enc.set_depth(depth);
        enc.write_header().unwrap().write_image_data(bytes).unwrap();
    };
    write(
        png::ColorType::Rgb,
        png::BitDepth::Eight,
        1,
        1,
        &[255, 51, 0],
    );
    let img = read_image(&p).unwrap();
    assert!(close(img.pixel(0, 0), &[1.0, 0.2, 0.0], 1e-6));
    write(
        png::ColorType::Grayscale,
        png::BitDepth::Sixteen,
        2,
        1,
        &[0x80, 0x00, 0xff, 0xff],
    );
    let img = read_image(&p).unwrap();
    assert_eq!((img.channels(), img.depth()), (1, Depth::U16));
    assert!(close(img.data(), &[32768.0 / 65535.0, 1.0], 1e-6));
    write(
        png::ColorType::Rgba,
        png::BitDepth::Eight,
        1,
        1,
        &[0, 0, 255, 128],
    );
    assert!(close(
        read_image(&p).unwrap().pixel(0, 0),
        &[0.0, 0.0, 1.0, 128.0 / 255.0],
        1e-6
    ));
    write(
        png::ColorType::GrayscaleAlpha,
        png::BitDepth::Eight,
        1,
        1,
        &[51, 255],
    );
    let img = read_image(&p).unwrap();
    assert_eq!(img.channels(), 2);
    assert!(close(img.pixel(0, 0), &[0.2, 1.0], 1e-6));
}

#[test]
fn openexr_rgba_and_grey() {
    use exr::prelude::*;
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("x.exr");
    write_rgba_file(&p, 3, 2, |x, y| (x as f32, y as f32, 0.5, 1.0)).unwrap();
    let img = read_image(&p).unwrap();
    assert_eq!((img.width(), img.height(), img.channels()), (3, 2, 4));
    assert!(close(img.pixel(2, 1), &[2.0, 1.0, 0.5, 1.0], 1e-3));
    let grey = Image::from_channels(
        (2, 1),
        SpecificChannels::build()
            .with_channel("Y")
            .with_pixel_fn(|pos: Vec2<usize>| (pos.x() as f32 * 0.25,)),
    );
    grey.write().to_file(&p).unwrap();
    let img = read_image(&p).unwrap();
    assert_eq!(img.channels(), 1);
    assert!(close(img.data(), &[0.0, 0.25], 1e-6));
}

#[test]
fn jpeg_colour_and_grey() {
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let img = read_image(&fixtures.join("orange16.jpg")).unwrap();
    assert_eq!((img.width(), img.height(), img.channels()), (16, 16, 3));
    // Quality 100 with chroma subsampling: within two levels of the source colour.
    let want = [200.0 / 255.0, 100.0 / 255.0, 50.0 / 255.0];
    assert!(close(&img.mean(), &want, 2.5 / 255.0), "{:?}", img.mean());
    let grey = read_image(&fixtures.join("grey16.jpg")).unwrap();
    assert_eq!(grey.channels(), 1);
    assert!(close(&grey.mean(), &[128.0 / 255.0], 1.5 / 255.0));
}

#[test]
fn format_is_told_by_signature_not_name() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("really_a_png.tif");
    let file = std::fs::File::create(&p).unwrap();
    let mut enc = png::Encoder::new(file, 1, 1);
    enc.set_color(png::ColorType::Grayscale);
    enc.write_header()
        .unwrap()
        .write_image_data(&[255])
        .unwrap();
    assert_eq!(read_image(&p).unwrap().data(), &[1.0]);
}

#[test]
fn bad_and_truncated_files_are_errors_not_panics() {
    let dir = tempfile::tempdir().unwrap();
    assert!(matches!(
        read_image(&dir.path().join("absent")),
        Err(TextureError::Io { .. })
    ));
    let junk = Path::new("junk");
    for bytes in [
        &b""[..],
        b"GIF89a....",
        b"II*\0garbage",
        b"\x89PNG\r\n\x1a\nnope",
        &[0xff, 0xd8, 0xff, 0, 1],
        &[0x76, 0x2f, 0x31, 0x01, 2, 0],
    ] {
        let e = read_image_bytes(junk, bytes).unwrap_err();
        assert!(e.to_string().contains("junk"), "{e}");
    }
    // Every prefix of real files of each format.
    let p = dir.path().join("good.tif");
    tiff::<colortype::RGB8>(&p, 32, 32, &vec![7; 32 * 32 * 3], Compression::Lzw);
    let mut files = vec![std::fs::read(&p).unwrap()];
    let q = dir.path().join("good.png");
    let mut enc = png::Encoder::new(std::fs::File::create(&q).unwrap(), 8, 8);
    enc.set_color(png::ColorType::Rgb);
    enc.write_header()
        .unwrap()
        .write_image_data(&[9; 8 * 8 * 3])
        .unwrap();
    files.push(std::fs::read(&q).unwrap());
    let r = dir.path().join("good.exr");
    exr::prelude::write_rgba_file(&r, 4, 4, |_, _| (0.5f32, 0.5f32, 0.5f32, 1.0f32)).unwrap();
    files.push(std::fs::read(&r).unwrap());
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    files.push(std::fs::read(fixtures.join("orange16.jpg")).unwrap());
    for bytes in &files {
        for cut in (0..bytes.len()).step_by(7) {
            // Must return (the decoders may accept some truncations); must not panic.
            let _ = read_image_bytes(junk, &bytes[..cut]);
        }
        assert!(read_image_bytes(junk, &bytes[..bytes.len() / 3]).is_err());
    }
}
