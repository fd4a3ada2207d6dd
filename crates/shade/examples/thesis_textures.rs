//! Writes the stand-ins for the thesis's texture maps:
//!
//! ```text
//! cargo run -p shade --example thesis_textures [OUT_DIR] [PNG_DIR]
//! ```
//!
//! `OUT_DIR` (default `examples/thesis`, relative to the workspace root) receives
//! `santa.tif`, `flowers.tif` and `book_cover.tif`; with `PNG_DIR`, PNG copies are written there too, for
//! viewers that do not read TIFF.

use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args_os().skip(1);
    let out = args
        .next()
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/thesis"));
    let png_dir = args.next().map(PathBuf::from);
    std::fs::create_dir_all(&out)?;
    for (name, motif) in [
        ("santa", shade::motif::santa()),
        ("flowers", shade::motif::flowers()),
        ("book_cover", shade::motif::book_cover()),
    ] {
        let path = out.join(format!("{name}.tif"));
        motif.write_tiff(&path)?;
        println!("wrote {}", path.display());
        if let Some(dir) = &png_dir {
            std::fs::create_dir_all(dir)?;
            let path = dir.join(format!("{name}.png"));
            let file = std::io::BufWriter::new(std::fs::File::create(&path)?);
            let mut enc = png::Encoder::new(file, motif.width, motif.height);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            enc.write_header()?.write_image_data(&motif.rgb)?;
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}
