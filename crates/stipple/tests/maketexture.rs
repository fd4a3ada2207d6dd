//! `stipple maketexture IN OUT`, and the MakeTexture request in a rendered scene: the texture
//! file is made (a MIP pyramid down to 1 × 1, its first level the picture), bad arguments
//! are errors that say why, and a scene that makes a map and then uses it shows the map.

mod common;

use std::path::Path;

/// A 4 × 2 RGB 8-bit TIFF: the left half red, the right half blue.
fn write_picture(path: &Path) {
    let mut data = Vec::new();
    for _row in 0..2 {
        for col in 0..4 {
            data.extend(if col < 2 { [255u8, 0, 0] } else { [0, 0, 255] });
        }
    }
    let file = std::fs::File::create(path).unwrap();
    let mut enc = tiff::encoder::TiffEncoder::new(file).unwrap();
    enc.write_image::<tiff::encoder::colortype::RGB8>(4, 2, &data)
        .unwrap();
}

fn stipple(dir: &Path, args: &[&str]) -> (bool, String) {
    common::stipple_in(dir, args)
}

#[test]
fn maketexture_writes_a_mip_mapped_texture_file() {
    let dir = tempfile::tempdir().unwrap();
    write_picture(&dir.path().join("in.tif"));
    let (ok, err) = stipple(
        dir.path(),
        &["maketexture", "in.tif", "out.tex", "--swrap", "clamp"],
    );
    assert!(ok, "{err}");
    let file = texture::TextureFile::open(&dir.path().join("out.tex"))
        .expect("readable")
        .expect("a stipple texture file");
    let sizes: Vec<(usize, usize)> = file.levels().iter().map(|l| (l.width, l.height)).collect();
    assert_eq!(sizes, [(4, 2), (2, 1), (1, 1)]);
    let top = file.read_level(0).unwrap();
    assert_eq!(top.pixel(0, 0)[..3], [1.0, 0.0, 0.0]);
    assert_eq!(top.pixel(3, 1)[..3], [0.0, 0.0, 1.0]);
}

#[test]
fn maketexture_errors_say_why() {
    let dir = tempfile::tempdir().unwrap();
    write_picture(&dir.path().join("in.tif"));
    let (ok, err) = stipple(
        dir.path(),
        &["maketexture", "in.tif", "o.tex", "--filter", "x"],
    );
    assert!(!ok && err.contains("unknown filter \"x\""), "{err}");
    let (ok, err) = stipple(dir.path(), &["maketexture", "missing.tif", "o.tex"]);
    assert!(!ok && err.contains("missing.tif"), "{err}");
    assert!(!dir.path().join("o.tex").exists());
}

#[test]
fn a_scene_makes_a_map_and_shades_with_it() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("maps")).unwrap();
    write_picture(&dir.path().join("maps/in.tif"));
    // Orthographic, the disk filling the middle; texture_mapper shows its map unlit.
    let rib = r#"Option "searchpath" "texture" ["maps"]
MakeTexture "in.tif" "made.tex" "clamp" "clamp" "box" 1 1
Display "out.tif" "tiff" "rgba"
Format 32 32 1
ScreenWindow -1 1 -1 1
Projection "orthographic"
PixelFilter "box" 1 1
WorldBegin
  Surface "texture_mapper" "mapname" "made.tex"
  Translate 0 0 5
  Disk 0 1 360
WorldEnd
"#;
    std::fs::write(dir.path().join("scene.rib"), rib).unwrap();
    let (ok, err) = stipple(dir.path(), &["scene.rib"]);
    assert!(ok, "{err}");
    assert!(dir.path().join("made.tex").is_file(), "{err}");
    assert!(
        !err.contains("made.tex"),
        "the made map was not found: {err}"
    );
    // The disk's u runs round it from +x: the top half (u < ½) shows the map's left half
    // (red), the bottom half its right half (blue).
    let file = std::fs::File::open(dir.path().join("out.tif")).unwrap();
    let mut dec = tiff::decoder::Decoder::new(file).unwrap();
    let tiff::decoder::DecodingResult::U8(px) = dec.read_image().unwrap() else {
        panic!("8-bit RGBA expected");
    };
    let at = |i: usize, j: usize| &px[(j * 32 + i) * 4..][..4];
    assert_eq!(at(16, 6), [255, 0, 0, 255], "top");
    assert_eq!(at(16, 25), [0, 0, 255, 255], "bottom");
}
