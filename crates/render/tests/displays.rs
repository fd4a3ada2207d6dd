//! Every display mode through every driver, written by a real render and read back: the
//! file holds exactly the mode's channels, in the driver's layout and sample type, with the
//! rendered values quantized as `Quantize` asks. Also several displays in one frame
//! ("+name"), a display without "+" replacing the earlier ones, and `Imager "background"`.
//!
//! The scene: a constant-coloured opaque disk in the middle of a 16 × 16 frame, 5 units
//! away with `Clipping 1 11`, so a covered pixel's depth is its camera-space z, 5 (RISpec's
//! depth; the thesis's 3D pixel space would say (5 − 1) / (11 − 1) = 0.4), and an empty
//! corner is black, transparent and at `FAR_Z`.

mod common;
mod readback;

use std::path::{Path, PathBuf};

use film::{Channel, DisplayMode, FAR_Z, FloatImage};
use readback::{Format, Kind, Stored};

const MODES: [&str; 6] = ["rgb", "rgba", "a", "z", "rgbz", "rgbaz"];
const DRIVERS: [&str; 4] = ["tiff", "png", "exr", "framebuffer"];

/// The colour quantizations tried: the `Quantize "rgba"` line and the integer code of 1.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Depth {
    Eight,
    Sixteen,
    Float,
}

impl Depth {
    fn quantize(self) -> &'static str {
        match self {
            Depth::Eight => r#"Quantize "rgba" 255 0 255 0"#,
            Depth::Sixteen => r#"Quantize "rgba" 65535 0 65535 0"#,
            Depth::Float => r#"Quantize "rgba" 0 0 0 0"#,
        }
    }
}

fn file_name(driver: &str, mode: &str) -> String {
    match driver {
        "tiff" => format!("{mode}.tif"),
        "png" => format!("{mode}.png"),
        "exr" => format!("{mode}.exr"),
        // The framebuffer fallback writes a TIFF file under the display's name as given.
        _ => format!("fb_{mode}"),
    }
}

/// The scene with one display per (driver, mode), the first without "+", in one frame.
fn scene(depth: Depth, drivers: &[&str], extra: &str) -> String {
    let mut displays = String::new();
    for d in drivers {
        for m in MODES {
            let plus = if displays.is_empty() { "" } else { "+" };
            displays.push_str(&format!(
                "Display \"{plus}{{dir}}/{}\" \"{d}\" \"{m}\"\n",
                file_name(d, m)
            ));
        }
    }
    format!(
        r#"{displays}Format 16 16 1
ScreenWindow -2 2 -2 2
Projection "orthographic"
Clipping 1 11
PixelFilter "box" 1 1
{}
{extra}
WorldBegin
  Color [1 0.5 0.25]
  Translate 0 0 5
  Disk 0 1 360
WorldEnd
"#,
        depth.quantize()
    )
}

/// The render itself is the scene described above.
fn check_image(img: &FloatImage) {
    assert_eq!((img.width(), img.height()), (16, 16));
    let centre = 8 * 16 + 8;
    let c = img.rgba(centre);
    let want = [1.0, 0.5, 0.25, 1.0];
    for k in 0..4 {
        assert!((c[k] - want[k]).abs() < 0.02, "centre {c:?}");
    }
    let z = img.z(centre).expect("a z plane");
    assert!((z - 5.0).abs() < 1e-4, "centre z {z}");
    assert_eq!(img.rgba(0), [0.0; 4], "corner");
    assert_eq!(img.z(0), Some(FAR_Z), "corner z");
}

/// What `driver` must store for `mode` at `depth`: the channels, and the sample kind.
fn expected_layout(driver: &str, mode: DisplayMode, depth: Depth) -> (Vec<Channel>, Kind) {
    let colour_kind = match depth {
        Depth::Eight => Kind::U8,
        Depth::Sixteen => Kind::U16,
        Depth::Float => Kind::F32,
    };
    let all = mode.channels().to_vec();
    match driver {
        "exr" => (all, Kind::F32),
        "png" => {
            let no_z: Vec<Channel> = all.iter().copied().filter(|&c| c != Channel::Z).collect();
            if no_z.is_empty() {
                // z alone: its (float) quantization is written as 16-bit.
                (vec![Channel::Z], Kind::U16)
            } else if colour_kind == Kind::F32 {
                (no_z, Kind::U16)
            } else {
                (no_z, colour_kind)
            }
        }
        // TIFF: one sample type; the default `Quantize "z"` is float, so any z makes the
        // whole file float.
        _ if mode.has_z() => (all, Kind::F32),
        _ => (all, colour_kind),
    }
}

/// Checks one file against the rendered image.
fn check_file(path: &Path, img: &FloatImage, driver: &str, mode_name: &str, depth: Depth) {
    let mode = DisplayMode::from_name(mode_name).unwrap();
    let what = format!("{} ({driver} {mode_name} {depth:?})", path.display());
    let s: Stored = readback::read(path);
    let want_format = match driver {
        "png" => Format::Png,
        "exr" => Format::Exr,
        _ => Format::Tiff,
    };
    assert_eq!(s.format, want_format, "{what}");
    assert_eq!((s.width, s.height), (16, 16), "{what}");
    let (channels, kind) = expected_layout(driver, mode, depth);
    assert_eq!(s.channels, channels.len(), "{what}: channels");
    assert_eq!(s.kind, kind, "{what}: sample kind");
    if want_format == Format::Tiff {
        // Associated alpha is marked 1, depth as an unspecified extra sample 0.
        let extra: &[u16] = match mode {
            DisplayMode::Rgba => &[1],
            DisplayMode::Rgbaz => &[1, 0],
            DisplayMode::Rgbz => &[0],
            _ => &[],
        };
        assert_eq!(s.extra, extra, "{what}: ExtraSamples");
    }
    if want_format == Format::Exr {
        let names: Vec<&str> = channels.iter().map(|c| c.exr_name()).collect();
        assert_eq!(s.names, names, "{what}: channel names");
    }
    // The values: floats exactly; integers the rendered value times the code of one,
    // rounded (no dither was asked), except where a driver forced its own 16-bit
    // quantization (dither 0.5 allowed).
    let forced = want_format == Format::Png && (depth == Depth::Float || mode == DisplayMode::Z);
    let tolerance = if forced { 1.0 } else { 0.5 + 1e-6 };
    for p in 0..img.len() {
        for (k, &ch) in channels.iter().enumerate() {
            let v = f64::from(img.channel(p, ch));
            let got = s.at(p, k);
            if kind == Kind::F32 {
                assert_eq!(got, f64::from(v as f32), "{what}: pixel {p} {ch:?}");
            } else {
                let code = (v * kind.one()).clamp(0.0, kind.one());
                assert!(
                    (got - code).abs() <= tolerance,
                    "{what}: pixel {p} {ch:?}: stored {got}, rendered {v}"
                );
            }
        }
    }
}

fn render_and_check(depth: Depth, drivers: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let r = common::render_in(dir.path(), &scene(depth, drivers, ""));
    let img = r.last_image().expect("an image");
    check_image(img);
    let mut want: Vec<PathBuf> = Vec::new();
    for d in drivers {
        for m in MODES {
            want.push(dir.path().join(file_name(d, m)));
        }
    }
    assert_eq!(r.written(), &want[..], "every display written, in order");
    for d in drivers {
        for m in MODES {
            check_file(&dir.path().join(file_name(d, m)), img, d, m, depth);
        }
    }
    // Nothing else in the directory: every temporary file was renamed.
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        drivers.len() * MODES.len()
    );
}

#[test]
fn every_mode_and_driver_8bit_in_one_frame() {
    render_and_check(Depth::Eight, &DRIVERS);
}

#[test]
fn every_mode_tiff_and_png_16bit() {
    render_and_check(Depth::Sixteen, &["tiff", "png"]);
}

#[test]
fn every_mode_float_tiff_png_exr() {
    render_and_check(Depth::Float, &["tiff", "png", "exr"]);
}

#[test]
fn a_display_without_plus_replaces_the_earlier_ones() {
    let dir = tempfile::tempdir().unwrap();
    // a and b are replaced by c (no "+"), to which d is added.
    let rib = format!(
        "Display \"{{dir}}/a.tif\" \"tiff\" \"rgb\"\n\
         Display \"+{{dir}}/b.tif\" \"tiff\" \"rgb\"\n\
         Display \"{{dir}}/c.png\" \"png\" \"rgba\"\n\
         Display \"+{{dir}}/d.exr\" \"exr\" \"z\"\n{}",
        scene(Depth::Eight, &[], "")
    );
    let r = common::render_in(dir.path(), &rib);
    assert_eq!(
        r.written(),
        &[dir.path().join("c.png"), dir.path().join("d.exr")]
    );
    assert!(!dir.path().join("a.tif").exists() && !dir.path().join("b.tif").exists());
    let img = r.last_image().unwrap();
    check_file(&dir.path().join("c.png"), img, "png", "rgba", Depth::Eight);
    check_file(&dir.path().join("d.exr"), img, "exr", "z", Depth::Eight);
}

#[test]
fn imager_background_fills_behind_the_coverage() {
    let bg = [0.2f32, 0.4, 0.6];
    let dir = tempfile::tempdir().unwrap();
    let rib = format!(
        "Display \"{{dir}}/bg.exr\" \"exr\" \"rgba\"\n{}",
        scene(
            Depth::Float,
            &[],
            "Imager \"background\" \"color background\" [0.2 0.4 0.6]"
        )
    );
    let with = common::render_in(dir.path(), &rib);
    let without = common::render_image(&format!(
        "Display \"{{dir}}/nobg.exr\" \"exr\" \"rgba\"\n{}",
        scene(Depth::Float, &[], "")
    ));
    let img = with.last_image().unwrap();
    // Every pixel: colour + (1 − α)·background, as RISpec's background imager has it,
    // and then α = 1: the background is behind every pixel.
    let mut partial = 0;
    for p in 0..img.len() {
        let (c, c0) = (img.rgba(p), without.rgba(p));
        assert_eq!(c[3], 1.0, "pixel {p}: alpha 1 over the background");
        for k in 0..3 {
            let want = c0[k] + (1.0 - c0[3]) * bg[k];
            assert!(
                (c[k] - want).abs() < 1e-5,
                "pixel {p} channel {k}: {} vs {want}",
                c[k]
            );
        }
        if c0[3] > 0.05 && c0[3] < 0.95 {
            partial += 1;
        }
    }
    assert_eq!(img.rgba(0), [bg[0], bg[1], bg[2], 1.0], "an empty corner");
    assert!(partial > 8, "the rim has partly covered pixels ({partial})");
    // And in the file written.
    let s = readback::read(&dir.path().join("bg.exr"));
    assert_eq!(&s.samples[..4], &[0.2f32, 0.4, 0.6, 1.0].map(f64::from));
}
