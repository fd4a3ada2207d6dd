use std::fs::File;

use tiff::decoder::{Decoder, DecodingResult};
use tiff::tags::Tag;

use super::*;
use crate::image::FAR_Z;

/// A 3 x 2 image with known values.
fn sample_image() -> FloatImage {
    let mut img = FloatImage::new(3, 2, true);
    let vals = [
        [0.0, 0.0, 0.0, 0.0],
        [1.0, 0.5, 0.25, 1.0],
        [0.2, 0.4, 0.6, 0.8],
        [2.0, -1.0, 0.1, 0.5],
        [0.0, 0.0, 1.0, 0.25],
        [0.75, 0.75, 0.75, 1.0],
    ];
    for (p, v) in vals.iter().enumerate() {
        img.set_rgba(p, *v);
        img.set_z(p, if p == 0 { FAR_Z } else { p as f32 * 0.1 });
    }
    img
}

fn no_dither() -> OutputSettings {
    OutputSettings {
        color: Quantize::new(255, 0, 255, 0.0).unwrap(),
        ..OutputSettings::default()
    }
}

fn q8(v: f32) -> u8 {
    (v * 255.0).round().clamp(0.0, 255.0) as u8
}

fn decode(path: &Path) -> (Decoder<File>, DecodingResult) {
    let mut d = Decoder::new(File::open(path).unwrap()).unwrap();
    let r = d.read_image().unwrap();
    (d, r)
}

#[test]
fn tiff_8bit_rgba_is_marked_associated_alpha() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.tif");
    let img = sample_image();
    let w = write_display(&img, &path, Driver::Tiff, DisplayMode::Rgba, &no_dither()).unwrap();
    assert!(w.is_empty(), "{w:?}");
    let (mut d, r) = decode(&path);
    assert_eq!(d.dimensions().unwrap(), (3, 2));
    assert_eq!(
        d.get_tag_u16_vec(Tag::ExtraSamples).unwrap(),
        vec![1],
        "associated alpha"
    );
    let DecodingResult::U8(px) = r else {
        panic!("not 8-bit")
    };
    let want: Vec<u8> = (0..6).flat_map(|p| img.rgba(p).map(q8)).collect();
    assert_eq!(px, want);
    assert_eq!(
        &px[12..16],
        &[255, 0, 26, 128],
        "clamped 2.0 and -1.0; 0.5 -> 128"
    );
    // Nothing but the image in the directory: the temporary file was renamed.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn tiff_16bit_and_exposure() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out16.tiff");
    let s = OutputSettings {
        exposure: Exposure::new(2.0, 1.0).unwrap(),
        color: Quantize::new(65535, 0, 65535, 0.0).unwrap(),
        ..OutputSettings::default()
    };
    write_display(
        &sample_image(),
        &path,
        Driver::from_name("file").unwrap(),
        DisplayMode::Rgb,
        &s,
    )
    .unwrap();
    let (mut d, r) = decode(&path);
    assert!(d.find_tag(Tag::ExtraSamples).unwrap().is_none());
    let DecodingResult::U16(px) = r else {
        panic!("not 16-bit")
    };
    // pixel 2: gain 2 on (0.2, 0.4, 0.6) -> (0.4, 0.8, 1.2 -> clamp).
    assert_eq!(&px[6..9], &[26214, 52428, 65535]);
}

#[test]
fn tiff_float_rgba_and_float_z() {
    let dir = tempfile::tempdir().unwrap();
    let img = sample_image();
    let float = OutputSettings {
        color: Quantize::new(0, 0, 0, 0.0).unwrap(),
        ..OutputSettings::default()
    };
    let path = dir.path().join("f.tif");
    write_display(&img, &path, Driver::Tiff, DisplayMode::Rgba, &float).unwrap();
    let (_, r) = decode(&path);
    let DecodingResult::F32(px) = r else {
        panic!("not float")
    };
    let want: Vec<f32> = (0..6).flat_map(|p| img.rgba(p)).collect();
    assert_eq!(px, want);

    let zpath = dir.path().join("z.tif");
    write_display(
        &img,
        &zpath,
        Driver::Tiff,
        DisplayMode::Z,
        &OutputSettings::default(),
    )
    .unwrap();
    let (_, r) = decode(&zpath);
    let DecodingResult::F32(z) = r else {
        panic!("z not float")
    };
    assert_eq!(z, (0..6).map(|p| img.z(p).unwrap()).collect::<Vec<_>>());
}

#[test]
fn tiff_rgbaz_has_five_samples_and_mixed_types_become_float() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("rgbaz.tif");
    let w = write_display(
        &sample_image(),
        &path,
        Driver::Tiff,
        DisplayMode::Rgbaz,
        &no_dither(),
    )
    .unwrap();
    assert_eq!(
        w.len(),
        1,
        "warns that 8-bit colour is written as float: {w:?}"
    );
    let mut d = Decoder::new(File::open(&path).unwrap()).unwrap();
    assert_eq!(d.get_tag_u32(Tag::SamplesPerPixel).unwrap(), 5);
    assert_eq!(d.get_tag_u16_vec(Tag::ExtraSamples).unwrap(), vec![1, 0]);
    assert_eq!(d.get_tag_u16_vec(Tag::SampleFormat).unwrap(), vec![3; 5]);
    // Integer z: everything integer, 16-bit because z needs it.
    let s = OutputSettings {
        depth: Quantize::new(1000, 0, 1000, 0.0).unwrap(),
        ..no_dither()
    };
    let p2 = dir.path().join("rgbz.tif");
    write_display(&sample_image(), &p2, Driver::Tiff, DisplayMode::Rgbz, &s).unwrap();
    let mut d = Decoder::new(File::open(&p2).unwrap()).unwrap();
    assert_eq!(d.get_tag_u16_vec(Tag::BitsPerSample).unwrap(), vec![16; 4]);
    assert_eq!(d.get_tag_u16_vec(Tag::ExtraSamples).unwrap(), vec![0]);
}

#[test]
fn png_8_and_16_bit() {
    let dir = tempfile::tempdir().unwrap();
    let img = sample_image();
    let path = dir.path().join("a.png");
    write_display(&img, &path, Driver::Png, DisplayMode::Rgba, &no_dither()).unwrap();
    let dec = png::Decoder::new(std::io::BufReader::new(File::open(&path).unwrap()));
    let mut r = dec.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    assert_eq!(
        (info.width, info.height, info.color_type, info.bit_depth),
        (3, 2, png::ColorType::Rgba, png::BitDepth::Eight)
    );
    let want: Vec<u8> = (0..6).flat_map(|p| img.rgba(p).map(q8)).collect();
    assert_eq!(&buf[..info.buffer_size()], &want[..]);

    let path = dir.path().join("b.png");
    let s = OutputSettings {
        color: Quantize::new(65535, 0, 65535, 0.0).unwrap(),
        ..OutputSettings::default()
    };
    let w = write_display(&img, &path, Driver::Png, DisplayMode::Rgbz, &s).unwrap();
    assert!(w.iter().any(|m| m.contains("depth")), "{w:?}");
    let dec = png::Decoder::new(std::io::BufReader::new(File::open(&path).unwrap()));
    let mut r = dec.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    assert_eq!(
        (info.color_type, info.bit_depth),
        (png::ColorType::Rgb, png::BitDepth::Sixteen)
    );
    let green_of_pixel_1 = u16::from_be_bytes([buf[8], buf[9]]);
    assert_eq!(green_of_pixel_1, 32768, "round(0.5 * 65535)");
}

#[test]
fn exr_has_float_channels_with_z() {
    use exr::prelude::*;
    let dir = tempfile::tempdir().unwrap();
    let img = sample_image();
    let path = dir.path().join("a.exr");
    write_display(
        &img,
        &path,
        Driver::from_name("openexr").unwrap(),
        DisplayMode::Rgbaz,
        &OutputSettings::default(),
    )
    .unwrap();
    let read = read_all_flat_layers_from_file(&path).unwrap();
    let layer = &read.layer_data[0];
    let names: Vec<String> = layer
        .channel_data
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    assert_eq!(names, ["A", "B", "G", "R", "Z"]);
    let chan = |n: &str| -> Vec<f32> {
        let c = layer
            .channel_data
            .list
            .iter()
            .find(|c| c.name.to_string() == n)
            .unwrap();
        c.sample_data.values_as_f32().collect()
    };
    assert_eq!(
        chan("R"),
        (0..6).map(|p| img.rgba(p)[0]).collect::<Vec<_>>()
    );
    assert_eq!(
        chan("A"),
        (0..6).map(|p| img.rgba(p)[3]).collect::<Vec<_>>()
    );
    assert_eq!(
        chan("Z"),
        (0..6).map(|p| img.z(p).unwrap()).collect::<Vec<_>>()
    );
}

#[test]
fn framebuffer_writes_a_file_and_warns_once() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("fb1");
    let b = dir.path().join("fb2");
    let w1 = write_display(
        &sample_image(),
        &a,
        Driver::Framebuffer,
        DisplayMode::Rgb,
        &no_dither(),
    )
    .unwrap();
    let w2 = write_display(
        &sample_image(),
        &b,
        Driver::Framebuffer,
        DisplayMode::Rgb,
        &no_dither(),
    )
    .unwrap();
    assert!(w1.len() + w2.len() <= 1, "at most one warning per process");
    assert!(w2.is_empty());
    let (_, r) = decode(&b);
    assert!(matches!(r, DecodingResult::U8(_)));
}

#[test]
fn errors_name_the_problem() {
    assert!(
        Driver::from_name("sgi")
            .unwrap_err()
            .to_string()
            .contains("sgi")
    );
    let img = FloatImage::new(0, 0, false);
    assert!(
        write_display(
            &img,
            Path::new("x.tif"),
            Driver::Tiff,
            DisplayMode::Rgb,
            &no_dither()
        )
        .is_err()
    );
    let e = write_display(
        &sample_image(),
        Path::new("/no/such/dir/x.tif"),
        Driver::Tiff,
        DisplayMode::Rgb,
        &no_dither(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("/no/such/dir"));
}

#[test]
fn dithered_output_is_reproducible() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.tif"), dir.path().join("b.tif"));
    let img = sample_image();
    write_display(
        &img,
        &a,
        Driver::Tiff,
        DisplayMode::Rgba,
        &OutputSettings::default(),
    )
    .unwrap();
    write_display(
        &img,
        &b,
        Driver::Tiff,
        DisplayMode::Rgba,
        &OutputSettings::default(),
    )
    .unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

/// A zfile read back: width, height, Np, Nl, depths.
fn read_zfile(bytes: &[u8]) -> (i16, i16, Vec<f32>, Vec<f32>, Vec<f32>) {
    let f32s = |b: &[u8]| -> Vec<f32> {
        b.chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect()
    };
    assert_eq!(
        i32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]),
        zfile_out::ZFILE_MAGIC
    );
    let w = i16::from_le_bytes([bytes[4], bytes[5]]);
    let h = i16::from_le_bytes([bytes[6], bytes[7]]);
    (
        w,
        h,
        f32s(&bytes[8..72]),
        f32s(&bytes[72..136]),
        f32s(&bytes[136..]),
    )
}

#[test]
fn zfile_round_trips_depths_and_matrices() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("depth.z");
    let img = sample_image();
    let np: [f32; 16] = std::array::from_fn(|k| k as f32 * 0.5 - 3.0);
    let nl: [f32; 16] = std::array::from_fn(|k| 100.0 + k as f32);
    let s = OutputSettings {
        matrices: Some(ViewMatrices {
            world_to_screen: np,
            world_to_camera: nl,
        }),
        // Exposure and quantization do not touch a zfile's depths.
        exposure: Exposure::new(2.0, 2.2).unwrap(),
        ..OutputSettings::default()
    };
    let w = write_display(
        &img,
        &path,
        Driver::from_name("zfile").unwrap(),
        DisplayMode::Z,
        &s,
    )
    .unwrap();
    assert!(w.is_empty(), "{w:?}");
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(bytes.len(), zfile_out::ZFILE_HEADER_BYTES + 6 * 4);
    assert_eq!(
        &bytes[..8],
        &[0xab, 0x67, 0x08, 0x2f, 3, 0, 2, 0],
        "magic, 3, 2"
    );
    let (w, h, rnp, rnl, depths) = read_zfile(&bytes);
    assert_eq!((w, h), (3, 2));
    assert_eq!(rnp, np);
    assert_eq!(rnl, nl);
    let want: Vec<f32> = (0..6).map(|p| img.z(p).unwrap()).collect();
    assert_eq!(depths, want, "row-major from the top, unexposed");
    assert_eq!(depths[0], FAR_Z);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);

    // Without matrices, identities.
    write_display(&img, &path, Driver::ZFile, DisplayMode::Z, &no_dither()).unwrap();
    let (_, _, rnp, rnl, _) = read_zfile(&std::fs::read(&path).unwrap());
    let identity: Vec<f32> = (0..16)
        .map(|k| if k % 5 == 0 { 1.0 } else { 0.0 })
        .collect();
    assert_eq!((rnp, rnl), (identity.clone(), identity));
}

#[test]
fn zfile_refuses_other_modes_and_huge_images() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("depth.z");
    let e = write_display(
        &sample_image(),
        &path,
        Driver::ZFile,
        DisplayMode::Rgbz,
        &no_dither(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("only mode \"z\""), "{e}");
    let wide = FloatImage::new(40_000, 1, true);
    let e = write_display(&wide, &path, Driver::ZFile, DisplayMode::Z, &no_dither()).unwrap_err();
    assert!(e.to_string().contains("16-bit"), "{e}");
    assert!(!path.exists());
}
