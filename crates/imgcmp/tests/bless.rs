//! Blessed-image checks: blessing writes the reference; a match passes; a mismatch leaves
//! the actual image and an actual | expected | error panel and says why.

use imgcmp::compose::GAP;
use imgcmp::{
    BLESS_ENV, BlessOptions, Image, Verdict, assert_matches_blessed, check_blessed, load,
};

fn checker(w: u32, h: u32, flip: bool) -> Image {
    let mut px = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let on = ((x / 4 + y / 4) % 2 == 0) != flip;
            let v = if on { 0.9 } else { 0.1 };
            px.push([v, v * 0.5, 0.2, 1.0]);
        }
    }
    Image::new(w, h, px).unwrap()
}

fn options(dir: &std::path::Path, bless: bool) -> BlessOptions {
    BlessOptions {
        bless,
        failure_dir: dir.join("failures"),
    }
}

#[test]
fn blessing_writes_the_reference_and_it_then_matches() {
    let dir = tempfile::tempdir().unwrap();
    let blessed = dir.path().join("blessed/checker.png");
    let img = checker(24, 16, false);
    let v = check_blessed(&img, &blessed, 0.01, &options(dir.path(), true)).unwrap();
    assert_eq!(
        v,
        Verdict::Blessed {
            path: blessed.clone()
        }
    );
    let written = load(&blessed).unwrap();
    assert_eq!(written.to_rgb8_over_black(), img.to_rgb8_over_black());

    let v = check_blessed(&img, &blessed, 0.0, &options(dir.path(), false)).unwrap();
    assert_eq!(v, Verdict::Matched { mean: 0.0 });
    assert!(
        !dir.path().join("failures").exists(),
        "a match writes nothing"
    );
}

#[test]
fn a_mismatch_writes_actual_and_a_three_panel_image() {
    let dir = tempfile::tempdir().unwrap();
    let blessed = dir.path().join("checker.png");
    check_blessed(
        &checker(24, 16, false),
        &blessed,
        0.0,
        &options(dir.path(), true),
    )
    .unwrap();

    let v = check_blessed(
        &checker(24, 16, true),
        &blessed,
        0.05,
        &options(dir.path(), false),
    )
    .unwrap();
    let Verdict::Mismatch {
        reason,
        mean,
        actual,
        panel,
    } = v
    else {
        panic!("expected a mismatch, got {v:?}");
    };
    let mean = mean.unwrap();
    assert!(mean > 0.05, "an inverted checker is far off: {mean}");
    assert!(reason.contains("exceeds threshold 0.05"), "{reason}");
    assert_eq!(actual, dir.path().join("failures/checker-actual.png"));
    assert_eq!(
        load(&actual).unwrap(),
        load_round_trip(&checker(24, 16, true))
    );
    let panel = load(panel.unwrap()).unwrap();
    assert_eq!((panel.width(), panel.height()), (3 * 24 + 2 * GAP, 16));

    // A looser threshold accepts the same images.
    let v = check_blessed(
        &checker(24, 16, true),
        &blessed,
        1.0,
        &options(dir.path(), false),
    )
    .unwrap();
    assert!(matches!(v, Verdict::Matched { .. }), "{v:?}");
}

/// What an image becomes after a trip through an 8-bit PNG.
fn load_round_trip(img: &Image) -> Image {
    Image::from_rgba8_straight(img.width(), img.height(), &img.to_rgba8_straight()).unwrap()
}

#[test]
fn missing_reference_and_size_change_are_mismatches() {
    let dir = tempfile::tempdir().unwrap();
    let blessed = dir.path().join("never-blessed.png");
    let check = |img: &Image, bless: bool| {
        check_blessed(img, &blessed, 0.1, &options(dir.path(), bless)).unwrap()
    };
    match check(&checker(8, 8, false), false) {
        Verdict::Mismatch {
            reason,
            mean: None,
            actual,
            panel: None,
        } => {
            assert!(reason.contains(BLESS_ENV), "{reason}");
            assert!(actual.is_file());
        }
        v => panic!("{v:?}"),
    }
    check(&checker(8, 8, false), true);
    match check(&checker(8, 12, false), false) {
        Verdict::Mismatch {
            reason,
            mean: None,
            panel: Some(p),
            ..
        } => {
            assert!(
                reason.contains("8x8") && reason.contains("8x12"),
                "{reason}"
            );
            let p = load(p).unwrap();
            assert_eq!((p.width(), p.height()), (8 + GAP + 8, 12));
        }
        v => panic!("{v:?}"),
    }
}

#[test]
fn bad_threshold_and_corrupt_reference_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let blessed = dir.path().join("x.png");
    let o = options(dir.path(), false);
    assert!(check_blessed(&checker(8, 8, false), &blessed, f32::NAN, &o).is_err());
    assert!(check_blessed(&checker(8, 8, false), &blessed, -1.0, &o).is_err());
    std::fs::write(&blessed, b"\x89PNG\r\n\x1a\nnot really").unwrap();
    assert!(check_blessed(&checker(8, 8, false), &blessed, 0.1, &o).is_err());
}

#[test]
fn the_assertion_panics_naming_the_failure_images() {
    if std::env::var_os(BLESS_ENV).is_some() {
        return; // blessing run: the assertion writes instead of failing.
    }
    let dir = tempfile::tempdir().unwrap();
    let blessed = dir.path().join("assert-case.png");
    check_blessed(
        &checker(16, 16, false),
        &blessed,
        0.0,
        &options(dir.path(), true),
    )
    .unwrap();
    // A match passes silently.
    assert_matches_blessed(&checker(16, 16, false), &blessed, 0.0);
    let err = std::panic::catch_unwind(|| {
        assert_matches_blessed(&checker(16, 16, true), &blessed, 0.01);
    })
    .unwrap_err();
    let msg = err.downcast_ref::<String>().unwrap();
    assert!(msg.contains("mean FLIP"), "{msg}");
    assert!(msg.contains("imgcmp-failures"), "{msg}");
    assert!(msg.contains("assert-case-panel.png"), "{msg}");
}

#[test]
fn failures_go_under_the_target_directory() {
    let d = imgcmp::default_failure_dir();
    assert!(d.ends_with("imgcmp-failures"), "{}", d.display());
    if std::env::var_os("CARGO_TARGET_DIR").is_none() {
        // This test binary runs from target/debug/deps.
        assert_eq!(
            d.parent().and_then(|p| p.file_name()),
            Some("target".as_ref())
        );
    }
}
