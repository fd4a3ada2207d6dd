//! Running the built `stipple` binary in a directory, for the command-line tests.

use std::path::Path;
use std::process::Command;

/// Runs `stipple ARGS` in `dir`: whether it exited with success, and its standard error.
pub fn stipple_in(dir: &Path, args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_stipple"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the stipple binary runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
