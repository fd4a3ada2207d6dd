//! The thesis's ch. 3 table: the subrectangles input to each loop of the algorithm for the
//! two torus patches of its appendix RIB (`examples/thesis/donut.rib`), rendered with the
//! thesis's own four-way split.
//!
//! The thesis reports 1, 4, 16, …, 16384, then 0 for one patch and …, 13280, 0 for the
//! other. What must hold whatever the details of culling and termination: the first loop
//! gets the one whole patch, the second its four quarters (a patch this large can neither
//! be culled nor terminate at once), no loop gets more than four times the pieces of the
//! one before (four-way split), the counts grow for several loops, and the last loop gets
//! nothing (every piece ended). The test prints the table it measured.
//!
//! With `PixelSamples 1 1` (the sampling rate no finer than `ShadingRate 1`) the table is
//! the thesis's own, to the piece: 1, 4, 16, …, 16384, 0 and 1, 4, …, 16384, 13280, 0. (The
//! printed thesis table lacks the 16 row and so numbers the loops one short; 4¹ is followed
//! by 4³ there.) Under the default hider, "hidden", the sampler meets the shading rate only
//! and the hider takes PixelSamples at its subpixel samples, so the appendix RIB as it
//! stands gives that same table. Under the thesis's own compositing (`Hider "zbuffer"`),
//! RenderMan's default `PixelSamples 2 2` asks the sampler for points half a pixel apart:
//! one more loop of four-way splits (…, 65536, 0 and …, 65536, 53296, 0; 53296 / 65536 =
//! 0.813 against the thesis's 13280 / 16384 = 0.811).

mod common;

use std::path::Path;

/// The appendix RIB, writing into `{dir}`, with `extra` options before `WorldBegin` and the
/// four-way sampler.
fn donut_rib_with(extra: &str) -> String {
    donut_rib().replacen("WorldBegin", &format!("{extra}\nWorldBegin"), 1)
}

fn donut_rib() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/thesis/donut.rib");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    assert!(text.contains("Display \"donut.tiff\""), "the display line");
    text.replace("Display \"donut.tiff\"", "Display \"{dir}/donut.tiff\"")
        .replacen(
            "WorldBegin",
            "WorldBegin\n  Attribute \"stipple\" \"string sampler\" [\"fourway\"]",
            1,
        )
}

#[test]
fn fourway_table_has_the_thesis_shape() {
    let dir = tempfile::tempdir().unwrap();
    let r = common::render_in(dir.path(), &donut_rib());
    let stats = r.stats();
    assert_eq!(stats.len(), 2, "two torus patches");
    println!("{}", render::format_table(stats));
    for p in stats {
        assert_eq!(p.request, "Torus");
        assert_eq!(p.sampler, "fourway");
        let t = &p.sampling.pieces_per_loop;
        assert!(t.len() >= 6, "patch {}: too few loops {t:?}", p.index);
        assert_eq!(&t[..2], &[1, 4], "patch {}: {t:?}", p.index);
        assert_eq!(t.last(), Some(&0), "patch {}: ends with 0: {t:?}", p.index);
        for w in t.windows(2) {
            assert!(w[1] <= 4 * w[0], "patch {}: more than 4× {t:?}", p.index);
        }
        // Growth: the counts rise to their peak over at least five loops, then fall.
        let peak = t
            .iter()
            .enumerate()
            .max_by_key(|(_, n)| **n)
            .map(|(k, _)| k)
            .unwrap();
        assert!(
            peak >= 5,
            "patch {}: peak at loop {} {t:?}",
            p.index,
            peak + 1
        );
        assert!(
            t[..=peak].windows(2).all(|w| w[1] > w[0]),
            "patch {}: growing up to the peak {t:?}",
            p.index
        );
        assert!(p.sampling.shaded > 0 && p.sampling.sent + p.sampling.quads > 0);
    }
    assert!(dir.path().join("donut.tiff").exists());
}

/// Renders the appendix RIB with `extra` options and checks both patches' tables: 4⁰ …
/// 4^(loops − 1) pieces, then the flower patch's `flower_tail` and a final 0 (the santa
/// patch ends one loop earlier, with 0).
fn check_exact_table(extra: &str, loops: u32, flower_tail: usize) {
    let dir = tempfile::tempdir().unwrap();
    let r = common::render_in(dir.path(), &donut_rib_with(extra));
    let stats = r.stats();
    println!("{}", render::format_table(stats));
    let powers: Vec<usize> = (0..loops).map(|k| 4usize.pow(k)).collect();
    let santa: Vec<usize> = powers.iter().copied().chain([0]).collect();
    let flowers: Vec<usize> = powers.iter().copied().chain([flower_tail, 0]).collect();
    assert_eq!(stats.len(), 2);
    assert_eq!(stats[0].sampling.pieces_per_loop, santa, "santa patch");
    assert_eq!(stats[1].sampling.pieces_per_loop, flowers, "flower patch");
}

#[test]
fn the_thesis_compositing_samples_at_the_default_pixel_samples() {
    check_exact_table("Hider \"zbuffer\"", 9, 53296);
}

#[test]
fn one_pixel_sample_gives_the_thesis_table_exactly() {
    check_exact_table("PixelSamples 1 1", 8, 13280);
}
