//! `ReadArchive` resolution as users of other renderers expect it: a relative archive name
//! is looked for beside the including file, then on the archive search path, whose default
//! is the directory the renderer runs in (the conformance scenes rely on this).

mod common;

use std::fs;

fn check_in(dir: &std::path::Path, file: &str) -> (bool, String) {
    common::stipple_in(dir, &["--check", file])
}

#[test]
fn a_nested_archive_is_found_relative_to_the_working_directory() {
    let root = tempfile::tempdir().unwrap();
    fs::create_dir_all(root.path().join("scenes")).unwrap();
    fs::create_dir_all(root.path().join("lamps")).unwrap();
    fs::write(
        root.path().join("main.rib"),
        "WorldBegin\nReadArchive \"scenes/scene.rib\"\nWorldEnd\n",
    )
    .unwrap();
    // Named relative to the working directory, not to scenes/.
    fs::write(
        root.path().join("scenes/scene.rib"),
        "ReadArchive \"lamps/lamp.rib\"\n",
    )
    .unwrap();
    fs::write(
        root.path().join("lamps/lamp.rib"),
        "LightSource \"ambientlight\" 1\n",
    )
    .unwrap();
    let (ok, err) = check_in(root.path(), "main.rib");
    assert!(ok, "{err}");
}

#[test]
fn an_explicit_searchpath_replaces_the_default() {
    let root = tempfile::tempdir().unwrap();
    fs::create_dir_all(root.path().join("lib")).unwrap();
    fs::write(root.path().join("lib/a.rib"), "Sphere 1 -1 1 360\n").unwrap();
    fs::write(
        root.path().join("main.rib"),
        "Option \"searchpath\" \"archive\" [\"lib\"]\nWorldBegin\nReadArchive \"a.rib\"\nWorldEnd\n",
    )
    .unwrap();
    let (ok, err) = check_in(root.path(), "main.rib");
    assert!(ok, "{err}");
    // Without the option, a.rib is neither beside main.rib nor in the working directory.
    fs::write(
        root.path().join("main.rib"),
        "WorldBegin\nReadArchive \"a.rib\"\nWorldEnd\n",
    )
    .unwrap();
    let (ok, err) = check_in(root.path(), "main.rib");
    assert!(!ok);
    assert!(
        err.contains("main.rib:2:1: error: ReadArchive: cannot find archive \"a.rib\""),
        "{err}"
    );
}
