//! MakeTexture and the environment makers, written and read back; the texture system's
//! names, sharing and memory limit.

use std::path::Path;
use std::sync::Arc;

use texture::{
    Depth, Filter, Image, Kind, LookupOptions, MipSpec, TextureError, TextureFile, TextureSearch,
    TextureSystem, Wrap, latlong_direction, make_cube_face_environment, make_latlong_environment,
    make_texture, write_texture,
};
use tiff::encoder::{TiffEncoder, colortype};

fn write_rgb8(path: &Path, w: u32, h: u32, data: &[u8]) {
    let file = std::fs::File::create(path).unwrap();
    TiffEncoder::new(file)
        .unwrap()
        .write_image::<colortype::RGB8>(w, h, data)
        .unwrap();
}

/// 100×60 RGB: r = column/99, g = row/59, b = 0.5 (8-bit).
fn gradient(path: &Path) -> Vec<u8> {
    let mut px = Vec::new();
    for j in 0..60u32 {
        for i in 0..100u32 {
            px.extend([(i * 255 / 99) as u8, (j * 255 / 59) as u8, 128]);
        }
    }
    write_rgb8(path, 100, 60, &px);
    px
}

#[test]
fn make_texture_round_trip_levels_sizes_values_and_modes() {
    let dir = tempfile::tempdir().unwrap();
    let (src, out) = (dir.path().join("g.tif"), dir.path().join("g.tx"));
    let px = gradient(&src);
    make_texture(
        &src,
        &out,
        Wrap::Clamp,
        Wrap::Black,
        Filter::Gaussian,
        2.0,
        2.0,
    )
    .unwrap();
    let file = TextureFile::open(&out)
        .unwrap()
        .expect("a stipple texture file");
    let m = *file.meta();
    assert_eq!(
        (m.kind, m.swrap, m.twrap, m.filter),
        (Kind::Texture, Wrap::Clamp, Wrap::Black, Filter::Gaussian)
    );
    let sizes: Vec<_> = file.levels().iter().map(|l| (l.width, l.height)).collect();
    assert_eq!(
        sizes,
        [
            (100, 60),
            (50, 30),
            (25, 15),
            (12, 7),
            (6, 3),
            (3, 1),
            (1, 1)
        ]
    );
    assert!(
        file.levels()
            .iter()
            .all(|l| l.tile_width == 64 && l.tile_height == 64)
    );
    // Level 0 is the input, at its 8 bits, exactly.
    let l0 = file.read_level(0).unwrap();
    let want: Vec<f32> = px.iter().map(|&v| v as f32 / 255.0).collect();
    assert_eq!(l0.data(), &want[..]);
    // Coarser levels are what the pyramid builder makes, to 8-bit rounding.
    let img = texture::read_image(&src).unwrap();
    let spec = MipSpec {
        swrap: Wrap::Clamp,
        twrap: Wrap::Black,
        filter: Filter::Gaussian,
        swidth: 2.0,
        twidth: 2.0,
    };
    let pyramid = texture::build_pyramid(&img, &spec);
    for (k, level) in pyramid.iter().enumerate() {
        let got = file.read_level(k).unwrap();
        let worst = got
            .data()
            .iter()
            .zip(level.data())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f32::max);
        assert!(worst <= 0.5 / 255.0 + 1e-6, "level {k}: {worst}");
    }
    // A lookup through the system uses the file's modes: black below the bottom edge
    // (t > 1), clamped past the right edge.
    let sys = TextureSystem::new(TextureSearch::new(Some(dir.path()), None));
    let (tex, first) = sys.get("g.tx");
    let tex = tex.unwrap();
    assert!(first && tex.is_tiled());
    let mut out = [[0.0f32; 2]; 3];
    let [r, g, b] = &mut out;
    tex.lookup_points(
        &[5.0, 0.5],
        &[0.5, 3.0],
        &LookupOptions::default(),
        &mut [r, g, b],
    );
    assert!(
        (out[0][0] - 1.0).abs() < 1e-6,
        "clamped s: the right column's red"
    );
    assert_eq!(
        [out[0][1], out[1][1], out[2][1]],
        [0.0; 3],
        "black past t = 1"
    );
}

#[test]
fn float_and_16_bit_inputs_keep_their_precision() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("f.tx");
    let img = Image::new(3, 2, 1, Depth::F32, vec![0.1, 2.5, -1.0, 0.0, 1e-3, 7.0]).unwrap();
    write_texture(&img, &out, &MipSpec::default()).unwrap();
    let file = TextureFile::open(&out).unwrap().unwrap();
    assert_eq!(file.read_level(0).unwrap().data(), img.data());
    // Level 1 (1×1): a box one coarse texel wide covers all 3 × 2 texels: their mean.
    let want = (0.1 + 2.5 - 1.0 + 0.0 + 1e-3 + 7.0) / 6.0;
    assert!((file.read_level(1).unwrap().data()[0] - want).abs() < 1e-6);

    let data: Vec<f32> = (0..4).map(|k| (k * 20000) as f32 / 65535.0).collect();
    let img16 = Image::new(2, 2, 1, Depth::U16, data.clone()).unwrap();
    write_texture(&img16, &out, &MipSpec::default()).unwrap();
    let back = TextureFile::open(&out)
        .unwrap()
        .unwrap()
        .read_level(0)
        .unwrap();
    assert!(
        back.data()
            .iter()
            .zip(&data)
            .all(|(a, b)| (a - b).abs() < 1e-7)
    );
}

#[test]
fn the_tile_cache_stays_under_a_tiny_limit_and_lookups_stay_right() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("big.tx");
    // 256×256 grey where texel (i, j) = ((i + 3j) mod 256)/255: 16 tiles at level 0.
    let data: Vec<f32> = (0..256 * 256)
        .map(|k| ((k % 256 + 3 * (k / 256)) % 256) as f32 / 255.0)
        .collect();
    let img = Image::new(256, 256, 1, Depth::U8, data).unwrap();
    write_texture(&img, &out, &MipSpec::default()).unwrap();
    let sys = TextureSystem::new(TextureSearch::new(Some(dir.path()), None));
    sys.set_memory_limit_kb(32); // two 64×64 float tiles
    let tex = sys.get("big.tx").0.unwrap();
    let reference = texture::Texture::from_image(&img, &MipSpec::default());
    // Texel centres all over the map, in a scattered order that defeats any small cache.
    let n = 2000;
    let s: Vec<f32> = (0..n)
        .map(|k| ((k * 37) % 256) as f32 / 256.0 + 0.5 / 256.0)
        .collect();
    let t: Vec<f32> = (0..n)
        .map(|k| ((k * 101) % 256) as f32 / 256.0 + 0.5 / 256.0)
        .collect();
    let (mut got, mut want) = (vec![0.0; n], vec![0.0; n]);
    let o = LookupOptions::default();
    tex.lookup_points(&s, &t, &o, &mut [&mut got[..]]);
    reference.lookup_points(&s, &t, &o, &mut [&mut want[..]]);
    for k in 0..n {
        assert!(
            (got[k] - want[k]).abs() < 1e-6,
            "{k}: {} vs {}",
            got[k],
            want[k]
        );
    }
    let stats = sys.cache_stats();
    assert!(stats.peak_bytes <= 32 * 1024, "{stats:?}");
    assert!(stats.evictions > 0 && stats.loads > 16, "{stats:?}");
    assert_eq!(tex.tile_errors(), 0);
}

#[test]
fn latlong_environment_maps_directions_by_the_spec() {
    let dir = tempfile::tempdir().unwrap();
    let (src, out) = (dir.path().join("sky.tif"), dir.path().join("sky.tx"));
    // 64×32: top half red (north, +z), bottom half blue; a green column at longitude 90°.
    let mut px = Vec::new();
    for j in 0..32 {
        for i in 0..64 {
            px.extend(if (16..17).contains(&i) {
                [0, 255, 0]
            } else if j < 16 {
                [255, 0, 0]
            } else {
                [0, 0, 255]
            });
        }
    }
    write_rgb8(&src, 64, 32, &px);
    make_latlong_environment(&src, &out, Filter::Box, 1.0, 1.0).unwrap();
    let sys = TextureSystem::default();
    let tex = sys.open(&out).unwrap();
    assert_eq!(
        (tex.kind(), tex.swrap(), tex.twrap()),
        (Kind::LatLong, Wrap::Periodic, Wrap::Clamp)
    );
    let dirs = [
        [0.0, 0.0, 1.0],
        [0.3, 0.2, -1.0],
        latlong_direction(16.5 / 64.0, 0.3),
    ];
    let (x, y, z): (Vec<f32>, Vec<f32>, Vec<f32>) = (
        dirs.iter().map(|d| d[0]).collect(),
        dirs.iter().map(|d| d[1]).collect(),
        dirs.iter().map(|d| d[2]).collect(),
    );
    let mut out = [[0.0f32; 3]; 3];
    let [r, g, b] = &mut out;
    tex.environment(
        [&x, &y, &z],
        &[0.0; 3],
        &LookupOptions::default(),
        &mut [r, g, b],
    );
    assert_eq!(
        [out[0][0], out[1][0], out[2][0]],
        [1.0, 0.0, 0.0],
        "the north pole is the top row"
    );
    assert_eq!(
        [out[0][1], out[1][1], out[2][1]],
        [0.0, 0.0, 1.0],
        "down is the bottom"
    );
    assert_eq!(
        [out[0][2], out[1][2], out[2][2]],
        [0.0, 1.0, 0.0],
        "longitude 90° is a quarter across"
    );
    // A cone spanning everything averages the map.
    let mut wide = [[0.0f32; 1]; 3];
    let [r, g, b] = &mut wide;
    tex.environment(
        [&[1.0], &[0.0], &[0.0]],
        &[std::f32::consts::PI],
        &LookupOptions::default(),
        &mut [r, g, b],
    );
    assert!(
        wide[1][0] > 0.0 && wide[1][0] < 0.2 && wide[0][0] > 0.2,
        "{wide:?}"
    );
}

#[test]
fn cube_face_environment_picks_each_face() {
    let dir = tempfile::tempdir().unwrap();
    let colours: [[u8; 3]; 6] = [
        [255, 0, 0],
        [0, 255, 0],
        [0, 0, 255],
        [255, 255, 0],
        [0, 255, 255],
        [255, 0, 255],
    ];
    let paths: Vec<_> = (0..6)
        .map(|k| dir.path().join(format!("f{k}.tif")))
        .collect();
    for (p, c) in paths.iter().zip(&colours) {
        write_rgb8(p, 8, 8, &c.repeat(64));
    }
    let out = dir.path().join("cube.tx");
    let inputs = [
        &*paths[0], &*paths[1], &*paths[2], &*paths[3], &*paths[4], &*paths[5],
    ];
    make_cube_face_environment(inputs, &out, 90.0, Filter::Gaussian, 2.0, 2.0).unwrap();
    let tex = TextureSystem::default().open(&out).unwrap();
    assert_eq!(tex.kind(), Kind::CubeFace { fov: 90.0 });
    let x = [1.0, -1.0, 0.1, 0.2, -0.3, 0.1];
    let y = [0.2, 0.3, 1.0, -1.0, 0.1, -0.2];
    let z = [-0.1, 0.4, -0.2, 0.3, 1.0, -1.0];
    let mut out = [[0.0f32; 6]; 3];
    let [r, g, b] = &mut out;
    tex.environment(
        [&x, &y, &z],
        &[0.01; 6],
        &LookupOptions::default(),
        &mut [r, g, b],
    );
    for (face, c) in colours.iter().enumerate() {
        let got = [out[0][face], out[1][face], out[2][face]];
        let want = c.map(|v| v as f32 / 255.0);
        assert!(
            got.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-5),
            "face {face}: {got:?}"
        );
    }
    let bad = make_cube_face_environment(
        inputs,
        &dir.path().join("bad.tx"),
        180.0,
        Filter::Box,
        1.0,
        1.0,
    );
    assert!(matches!(bad, Err(TextureError::Invalid { .. })));
}

#[test]
fn names_load_once_across_threads_and_missing_ones_fail_once() {
    let dir = tempfile::tempdir().unwrap();
    gradient(&dir.path().join("wall.tif"));
    let sys = Arc::new(TextureSystem::new(TextureSearch::new(
        Some(dir.path()),
        None,
    )));
    let handles: Vec<_> = (0..8)
        .map(|_| {
            let sys = sys.clone();
            std::thread::spawn(move || {
                let (a, first_a) = sys.get("wall");
                let (b, first_b) = sys.get("nowhere");
                (a.unwrap(), first_a, b.is_err(), first_b)
            })
        })
        .collect();
    let results: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert_eq!(
        results.iter().filter(|r| r.1).count(),
        1,
        "one thread loaded the wall"
    );
    assert_eq!(
        results.iter().filter(|r| r.3).count(),
        1,
        "one thread reports the missing map"
    );
    assert!(
        results
            .iter()
            .all(|r| r.2 && Arc::ptr_eq(&r.0, &results[0].0))
    );
    assert_eq!(sys.len(), 2);
    let (missing, again) = sys.get("nowhere");
    assert!(!again);
    let e = missing.unwrap_err();
    assert!(matches!(*e, TextureError::NotFound { .. }) && e.to_string().contains("nowhere"));
}

#[test]
fn makers_reject_bad_input_and_leave_no_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    let junk = dir.path().join("junk.tif");
    std::fs::write(&junk, b"II*\0not really").unwrap();
    let out = dir.path().join("out.tx");
    // Periodic, box-filtered, twidth 1: only the input, output and swidth vary.
    let make = |input: &std::path::Path, output: &std::path::Path, swidth: f32| {
        make_texture(
            input,
            output,
            Wrap::Periodic,
            Wrap::Periodic,
            Filter::Box,
            swidth,
            1.0,
        )
    };
    assert!(make(&junk, &out, 1.0).is_err());
    let src = dir.path().join("g.tif");
    gradient(&src);
    let e = make(&src, &out, f32::NAN);
    assert!(matches!(e, Err(TextureError::Invalid { .. })));
    // Writing into a directory that does not exist fails cleanly.
    let nowhere = dir.path().join("no/such/dir/out.tx");
    assert!(make(&src, &nowhere, 1.0).is_err());
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 2, "{left:?}");
}

#[test]
fn threads_share_one_tiled_texture_under_a_small_limit() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("shared.tx");
    let data: Vec<f32> = (0..128 * 128)
        .map(|k| ((k * 7) % 256) as f32 / 255.0)
        .collect();
    let img = Image::new(128, 128, 1, Depth::U8, data).unwrap();
    write_texture(&img, &out, &MipSpec::default()).unwrap();
    let sys = Arc::new(TextureSystem::new(TextureSearch::new(
        Some(dir.path()),
        None,
    )));
    sys.set_memory_limit_kb(40); // two and a half 64×64 float tiles
    let reference = Arc::new(texture::Texture::from_image(&img, &MipSpec::default()));
    let handles: Vec<_> = (0..4)
        .map(|th| {
            let (sys, reference) = (sys.clone(), reference.clone());
            std::thread::spawn(move || {
                let tex = sys.get("shared.tx").0.unwrap();
                let n = 500;
                let s: Vec<f32> = (0..n)
                    .map(|k| ((k * 13 + th * 5) % 128) as f32 / 128.0 + 0.3 / 128.0)
                    .collect();
                let t: Vec<f32> = (0..n)
                    .map(|k| ((k * 29 + th) % 128) as f32 / 128.0 + 0.6 / 128.0)
                    .collect();
                let (mut got, mut want) = (vec![0.0; n], vec![0.0; n]);
                let o = LookupOptions::default();
                tex.lookup_points(&s, &t, &o, &mut [&mut got[..]]);
                reference.lookup_points(&s, &t, &o, &mut [&mut want[..]]);
                got.iter().zip(&want).all(|(a, b)| (a - b).abs() < 1e-6)
            })
        })
        .collect();
    assert!(handles.into_iter().all(|h| h.join().unwrap()));
    let stats = sys.cache_stats();
    assert!(
        stats.peak_bytes <= 40 * 1024 && stats.evictions > 0,
        "{stats:?}"
    );
}

#[test]
fn a_lying_texture_description_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.tx");
    write_texture(
        &Image::filled(4, 4, &[0.5]).unwrap(),
        &out,
        &MipSpec::default(),
    )
    .unwrap();
    let mut bytes = std::fs::read(&out).unwrap();
    // Claim six planes (a cube's count) for a plain texture: same length, so offsets hold.
    let at = bytes.windows(8).position(|w| w == b"planes=1").unwrap();
    bytes[at + 7] = b'6';
    std::fs::write(&out, &bytes).unwrap();
    let e = TextureFile::open(&out).unwrap_err();
    assert!(e.to_string().contains("planes"), "{e}");
    // A file cut short after its first directory still opens as a plain image or fails
    // cleanly; what it must not do is panic.
    let cut = dir.path().join("cut.tx");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let _ = TextureSystem::default().open(&cut);
}

#[test]
fn a_texture_file_damaged_after_opening_reads_black_and_counts_the_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d.tx");
    write_texture(
        &Image::filled(128, 128, &[0.5]).unwrap(),
        &out,
        &MipSpec::default(),
    )
    .unwrap();
    let sys = TextureSystem::new(TextureSearch::new(Some(dir.path()), None));
    let tex = sys.get("d.tx").0.unwrap();
    // Cut the tile data away (the directories were read at open).
    std::fs::OpenOptions::new()
        .write(true)
        .open(&out)
        .unwrap()
        .set_len(16)
        .unwrap();
    let mut v = [9.0f32; 1];
    tex.lookup_points(&[0.2], &[0.2], &LookupOptions::default(), &mut [&mut v[..]]);
    assert_eq!(v[0], 0.0);
    assert!(tex.tile_errors() > 0);
}

#[test]
fn plain_images_count_against_the_limit_and_tiles_get_the_rest() {
    let dir = tempfile::tempdir().unwrap();
    // A plain 32×32 RGB TIFF (held whole) and a 256×256 texture file (tiled).
    write_rgb8(&dir.path().join("plain.tif"), 32, 32, &[100; 32 * 32 * 3]);
    let big = Image::filled(256, 256, &[0.25]).unwrap();
    write_texture(&big, &dir.path().join("big.tx"), &MipSpec::default()).unwrap();
    let sys = TextureSystem::new(TextureSearch::new(Some(dir.path()), None));
    sys.set_memory_limit_kb(48);
    let plain = sys.get("plain").0.unwrap();
    let tiled = sys.get("big.tx").0.unwrap();
    assert!(!plain.is_tiled() && tiled.is_tiled());
    // 32² + 16² + … + 1 texels of 3 floats.
    let texels: usize = [32, 16, 8, 4, 2, 1].iter().map(|n| n * n).sum();
    assert_eq!(plain.resident_bytes(), texels * 12);
    assert_eq!(sys.cache_stats().pinned_bytes, plain.resident_bytes());
    let s: Vec<f32> = (0..400).map(|k| (k % 20) as f32 / 20.0 + 0.01).collect();
    let t: Vec<f32> = (0..400).map(|k| (k / 20) as f32 / 20.0 + 0.01).collect();
    let mut v = vec![0.0; 400];
    tiled.lookup_points(&s, &t, &LookupOptions::default(), &mut [&mut v[..]]);
    assert!(v.iter().all(|x| (x - 0.25).abs() < 1e-6));
    let stats = sys.cache_stats();
    assert!(stats.bytes + stats.pinned_bytes <= 48 * 1024, "{stats:?}");
    assert!(stats.evictions > 0, "{stats:?}");
    // A texture dropped gives its pinned bytes back.
    let extra = sys.open(&dir.path().join("plain.tif")).unwrap();
    assert_eq!(sys.cache_stats().pinned_bytes, 2 * plain.resident_bytes());
    drop(extra);
    assert_eq!(sys.cache_stats().pinned_bytes, plain.resident_bytes());
}
