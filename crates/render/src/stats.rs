//! Per-primitive statistics and the `--stats` table.
//!
//! For each primitive: the thesis's ch. 3 table (u-v subrectangles input to each loop), the
//! points shaded, interpolated and sent, and the oversampling factor (points shaded ÷ the
//! projected area in pixels ÷ ShadingRate). The thesis quotes 20–25 for its renderer.

use std::fmt::Write;

use rib::Location;

/// What rendering one primitive did.
#[derive(Debug, Clone, PartialEq)]
pub struct PrimStats {
    /// Position in the world block's stream (0 first).
    pub index: usize,
    /// The request name ("Sphere").
    pub request: &'static str,
    pub location: Location,
    /// The sampler's name ("adaptive", "fourway", "uniform").
    pub sampler: &'static str,
    pub sampling: paps::Stats,
}

/// The table `--stats` prints: one block per primitive, then totals.
pub fn format_table(stats: &[PrimStats]) -> String {
    let mut s = String::new();
    let (mut shaded, mut interp, mut sent, mut quads, mut area) = (0u64, 0u64, 0u64, 0u64, 0f64);
    let mut required = 0f64;
    for p in stats {
        let st = &p.sampling;
        let _ = writeln!(
            s,
            "primitive {} {} at {} ({})",
            p.index, p.request, p.location, p.sampler
        );
        let _ = writeln!(s, "  loop  subrectangles");
        for (k, n) in st.pieces_per_loop.iter().enumerate() {
            let _ = writeln!(s, "  {:>4}  {n}", k + 1);
        }
        let over = st
            .oversampling()
            .map_or_else(|| "-".to_owned(), |o| format!("{o:.2}"));
        let _ = writeln!(
            s,
            "  shaded {}  interpolated {}  sent {}  quads {}  area {:.1} px²  oversampling {over}",
            st.shaded,
            st.interpolated,
            st.sent,
            st.quads,
            st.projected_area()
        );
        shaded += st.shaded;
        interp += st.interpolated;
        sent += st.sent;
        quads += st.quads;
        area += st.projected_area();
        if st.shading_rate > 0.0 {
            required += st.projected_area() / st.shading_rate;
        }
    }
    let over = if required > 0.0 {
        format!("{:.2}", shaded as f64 / required)
    } else {
        "-".to_owned()
    };
    let _ = writeln!(
        s,
        "total: {} primitives  shaded {shaded}  interpolated {interp}  sent {sent}  quads {quads}  area {area:.1} px²  oversampling {over}",
        stats.len()
    );
    s
}
