//! Per-primitive statistics: the thesis's ch. 3 table (u-v subrectangles per loop) and the
//! counts behind the oversampling factor the thesis discusses ("20-25 times the number of
//! samples required").

/// What one call of the sampler did for one primitive.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Stats {
    /// Pieces input to each loop, loop 1 first, ending with the loop that found none (the
    /// thesis's table: 1, 4, …, 16384, 0). The uniform sampler records one loop.
    pub pieces_per_loop: Vec<usize>,
    /// Points given to the shader (the root's four corners included).
    pub shaded: u64,
    /// Points coloured by the interpolation table instead (Step 5, sampling rate only).
    pub interpolated: u64,
    /// Colour points sent to the sink.
    pub sent: u64,
    /// Pieces pruned at Step 4 (both rates met), forced leaves included.
    pub leaves: u64,
    /// Pieces diced straight into a grid (optimised mode only).
    pub diced: u64,
    /// Pieces pruned at Step 3 (outside the view volume).
    pub culled: u64,
    /// Pieces that reached the depth limit while still failing a rate.
    pub forced_leaves: u64,
    /// Pieces dropped because the surface mapped one of their points to a non-finite value.
    pub non_finite: u64,
    /// Coverage samples sent.
    pub coverage_samples: u64,
    /// Micro-quads sent (micro-quad mode only; see [`crate::SentQuads`]). Their areas count
    /// in `front_area` and `back_area` as coverage samples' do, so the projected area and
    /// the oversampling factor keep their meaning.
    pub quads: u64,
    /// Summed coverage of front-facing leaves, in square pixels.
    pub front_area: f64,
    /// Summed coverage of back-facing leaves, in square pixels.
    pub back_area: f64,
    /// The ShadingRate the run used.
    pub shading_rate: f64,
}

impl Stats {
    /// Projected area of the primitive in square pixels (front and back), as measured by
    /// the leaves' coverage. Pieces culled at Step 3 are not included.
    pub fn projected_area(&self) -> f64 {
        self.front_area + self.back_area
    }

    /// Points shaded ÷ (projected area in pixels ÷ ShadingRate): how many times more points
    /// were shaded than the shading rate requires. `None` when the area is zero.
    pub fn oversampling(&self) -> Option<f64> {
        let required = self.projected_area() / self.shading_rate;
        (required > 0.0).then(|| self.shaded as f64 / required)
    }

    /// Adds the counters of `other` (its per-loop table is ignored).
    pub(crate) fn add_counts(&mut self, other: &Stats) {
        self.shaded += other.shaded;
        self.interpolated += other.interpolated;
        self.sent += other.sent;
        self.leaves += other.leaves;
        self.diced += other.diced;
        self.culled += other.culled;
        self.forced_leaves += other.forced_leaves;
        self.non_finite += other.non_finite;
        self.coverage_samples += other.coverage_samples;
        self.quads += other.quads;
        self.front_area += other.front_area;
        self.back_area += other.back_area;
    }

    /// Records a coverage sample's area on the right side.
    pub(crate) fn add_area(&mut self, area: f64, front: bool) {
        self.coverage_samples += 1;
        self.add_side(area, front);
    }

    /// Records a sent micro-quad's area on the right side.
    pub(crate) fn add_quad(&mut self, area: f64, front: bool) {
        self.quads += 1;
        self.add_side(area, front);
    }

    fn add_side(&mut self, area: f64, front: bool) {
        if front {
            self.front_area += area;
        } else {
            self.back_area += area;
        }
    }
}
