//! `--check` validates texture-making requests without making the maps: a well-formed
//! MakeTexture is clean, a malformed one is an error with its place.

mod common;

fn check(rib: &str) -> (bool, String) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("t.rib"), rib).unwrap();
    common::stipple_in(dir.path(), &["--check", "t.rib"])
}

#[test]
fn a_well_formed_maketexture_checks_clean() {
    let (ok, err) =
        check("MakeTexture \"in.tif\" \"out.tx\" \"periodic\" \"clamp\" \"gaussian\" 2 2\n");
    assert!(ok, "{err}");
}

#[test]
fn a_maketexture_missing_arguments_is_an_error_with_its_place() {
    let (ok, err) = check("\nMakeTexture \"in.tif\" \"out.tx\" \"periodic\"\n");
    assert!(!ok);
    assert!(
        err.contains("t.rib:2:1:") && err.contains("MakeTexture"),
        "{err}"
    );
}
