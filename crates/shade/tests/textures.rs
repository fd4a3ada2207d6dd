//! Texture files: reading TIFF layouts, finding names, caching, missing maps, and the
//! texture_mapper surface that uses them.

mod common;

use std::path::Path;
use std::sync::Arc;

use common::{Warnings, close, floats, light, shader};
use glam::DMat4;
use rib::Value;
use shade::{OutputBuffer, ShaderLibrary, ShadingBatch, TextureSearch, texture::read_tiff};
use tiff::encoder::{TiffEncoder, colortype};

fn write<C: colortype::ColorType>(path: &Path, w: u32, h: u32, data: &[C::Inner])
where
    [C::Inner]: tiff::encoder::TiffValue,
{
    let file = std::fs::File::create(path).unwrap();
    TiffEncoder::new(file)
        .unwrap()
        .write_image::<C>(w, h, data)
        .unwrap();
}

#[test]
fn reads_8_and_16_bit_rgb_rgba_and_grey() {
    let dir = tempfile::tempdir().unwrap();
    let p8 = dir.path().join("rgb8.tif");
    write::<colortype::RGB8>(&p8, 2, 1, &[255, 0, 51, 0, 255, 102]);
    let t = read_tiff(&p8).unwrap();
    assert_eq!((t.width(), t.height()), (2, 1));
    assert!(close(t.pixel(0, 0), [1.0, 0.0, 0.2]));
    assert!(close(t.pixel(1, 0), [0.0, 1.0, 0.4]));

    let p16 = dir.path().join("rgba16.tif");
    write::<colortype::RGBA16>(&p16, 1, 2, &[65535, 0, 0, 65535, 0, 32768, 65535, 0]);
    let t = read_tiff(&p16).unwrap();
    assert_eq!((t.width(), t.height()), (1, 2));
    assert!(close(t.pixel(0, 0), [1.0, 0.0, 0.0]));
    assert!(
        close(t.pixel(0, 1), [0.0, 32768.0 / 65535.0, 1.0]),
        "alpha dropped"
    );

    let pg = dir.path().join("grey.tif");
    write::<colortype::Gray8>(&pg, 1, 1, &[51]);
    assert!(close(read_tiff(&pg).unwrap().pixel(0, 0), [0.2; 3]));
}

#[test]
fn bad_files_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let junk = dir.path().join("junk.tif");
    std::fs::write(&junk, b"II*\0garbage that is not a directory").unwrap();
    assert!(read_tiff(&junk).is_err());
    std::fs::write(&junk, b"").unwrap();
    assert!(read_tiff(&junk).is_err());
    assert!(read_tiff(&dir.path().join("absent.tif")).is_err());
    // Truncated: a valid header and directory, missing pixel data.
    let good = dir.path().join("good.tif");
    write::<colortype::RGB8>(&good, 64, 64, &vec![7; 64 * 64 * 3]);
    let bytes = std::fs::read(&good).unwrap();
    std::fs::write(&junk, &bytes[..bytes.len() / 2]).unwrap();
    let _ = read_tiff(&junk); // must not panic; the crate may or may not notice
}

#[test]
fn names_resolve_with_suffixes_through_the_search_path() {
    let dir = tempfile::tempdir().unwrap();
    let sub = dir.path().join("maps");
    std::fs::create_dir(&sub).unwrap();
    write::<colortype::RGB8>(&sub.join("wall.tiff"), 1, 1, &[0, 0, 255]);
    write::<colortype::RGB8>(&dir.path().join("wall.tx"), 1, 1, &[255, 0, 0]);
    let search = TextureSearch::new(Some(&sub), Some(&format!("{}:", dir.path().display())));
    assert_eq!(search.dirs, vec![sub.clone(), dir.path().to_path_buf()]);
    // The RIB's directory comes before the search path.
    assert_eq!(search.resolve("wall"), Some(sub.join("wall.tiff")));
    assert_eq!(search.resolve("wall.tx"), Some(dir.path().join("wall.tx")));
    assert_eq!(search.resolve("nothing"), None);
    let cands = search.candidates("a");
    assert_eq!(
        cands[..4],
        ["a", "a.tif", "a.tiff", "a.tx"].map(std::path::PathBuf::from)
    );
    assert_eq!(cands.len(), 12);
    let abs = dir.path().join("wall");
    assert_eq!(
        search.resolve(abs.to_str().unwrap()),
        Some(dir.path().join("wall.tx"))
    );
}

#[test]
fn a_texture_is_read_once_and_shared() {
    let dir = tempfile::tempdir().unwrap();
    write::<colortype::RGB8>(&dir.path().join("m.tif"), 1, 1, &[0, 255, 0]);
    let lib = ShaderLibrary::new(TextureSearch::new(Some(dir.path()), None));
    let (a, first) = lib.textures().get("m");
    let (b, again) = lib.textures().get("m");
    assert!(first && !again);
    assert!(Arc::ptr_eq(&a.unwrap(), &b.unwrap()));
    assert_eq!(lib.textures().len(), 1);
}

#[test]
fn a_missing_texture_warns_once_and_is_black() {
    let lib = ShaderLibrary::default();
    let mut w = Warnings::default();
    let tm = shader(
        "texture_mapper",
        &[("mapname", Value::String("no_such_map".into()))],
        DMat4::IDENTITY,
    );
    let s1 = lib.surface(Some(&tm), &mut w.sink());
    let s2 = lib.surface(Some(&tm), &mut w.sink());
    assert_eq!(w.0.len(), 1, "{:?}", w.0);
    assert!(w.0[0].contains("no_such_map") && w.0[0].contains("black"));
    let batch = ShadingBatch::new(2);
    for s in [s1, s2] {
        let mut out = OutputBuffer::new(2);
        shade::shade(s.as_ref(), &batch.input(&[]), &[], &mut out.output()).unwrap();
        assert_eq!(out.ci_at(1), [0.0; 3]);
    }
}

/// A library with a 2×2 texture "quad": (0,0) red, (1,0) green, (0,1) blue, (1,1) white.
fn quad_library(dir: &Path) -> ShaderLibrary {
    #[rustfmt::skip]
    let px = [255, 0, 0,  0, 255, 0,
              0, 0, 255,  255, 255, 255];
    write::<colortype::RGB8>(&dir.join("quad.tif"), 2, 2, &px);
    ShaderLibrary::new(TextureSearch::new(Some(dir), None))
}

#[test]
fn texture_mapper_lights_the_map_like_matte() {
    let dir = tempfile::tempdir().unwrap();
    let lib = quad_library(dir.path());
    let mut w = Warnings::default();
    let tm = shader(
        "texture_mapper",
        &[
            ("mapname", Value::String("quad".into())),
            ("Kd", Value::Float(0.5)),
        ],
        DMat4::IDENTITY,
    );
    let s = lib.surface(Some(&tm), &mut w.sink());
    // A head-on distant light of intensity 1 and an ambient light of 0.25.
    let lights = lib.lights(
        &[
            light(
                "distantlight",
                &[
                    ("from", floats(&[0.0, 0.0, -1.0])),
                    ("to", floats(&[0.0, 0.0, 0.0])),
                ],
                DMat4::IDENTITY,
            ),
            light(
                "ambientlight",
                &[("intensity", Value::Float(0.25))],
                DMat4::IDENTITY,
            ),
        ],
        &mut w.sink(),
    );
    assert!(w.0.is_empty(), "{:?}", w.0);
    let mut batch = ShadingBatch::new(3);
    // Texel centres of (1,0) and (0,1), and the middle of all four.
    (batch.s, batch.t) = (vec![0.75, 0.25, 0.5], vec![0.25, 0.75, 0.5]);
    for c in 0..3 {
        batch.os[c][0] = 0.5;
        batch.cs[c][0] = 0.0; // ignored: the map is the colour
    }
    let mut out = OutputBuffer::new(3);
    shade::shade(s.as_ref(), &batch.input(&[]), &lights, &mut out.output()).unwrap();
    // Ci = Os · T · (Ka · 0.25 + Kd · 1) = Os · T · 0.75.
    assert!(close(out.ci_at(0), [0.0, 0.375, 0.0]), "{:?}", out.ci_at(0));
    assert!(close(out.ci_at(1), [0.0, 0.0, 0.75]), "{:?}", out.ci_at(1));
    assert!(
        close(out.ci_at(2), [0.375, 0.375, 0.375]),
        "{:?}",
        out.ci_at(2)
    );
    assert_eq!(out.oi_at(0), [0.5; 3]);
}

#[test]
fn texture_mapper_without_any_light_shows_the_map_unlit() {
    let dir = tempfile::tempdir().unwrap();
    let lib = quad_library(dir.path());
    let tm = shader(
        "texture_mapper",
        &[("mapname", Value::String("quad".into()))],
        DMat4::IDENTITY,
    );
    let s = lib.surface(Some(&tm), &mut |m| panic!("{m}"));
    let mut batch = ShadingBatch::new(1);
    (batch.s, batch.t) = (vec![0.25], vec![0.25]);
    let mut out = OutputBuffer::new(1);
    shade::shade(s.as_ref(), &batch.input(&[]), &[], &mut out.output()).unwrap();
    assert_eq!(out.ci_at(0), [1.0, 0.0, 0.0]);
}

#[test]
fn the_committed_thesis_textures_are_the_generators_output() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/thesis");
    for (name, motif) in [
        ("santa", shade::motif::santa()),
        ("flowers", shade::motif::flowers()),
        ("book_cover", shade::motif::book_cover()),
    ] {
        let tex = read_tiff(&root.join(format!("{name}.tif"))).unwrap();
        let want = motif.to_texture().unwrap();
        assert_eq!((tex.width(), tex.height()), (256, 256));
        for j in 0..256 {
            for i in 0..256 {
                assert!(
                    close(tex.pixel(i, j), want.pixel(i, j)),
                    "{name} ({i}, {j})"
                );
            }
        }
    }
}
