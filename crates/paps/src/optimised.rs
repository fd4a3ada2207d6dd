//! The optimised mode: the thesis's loop with two changes aimed at its stated weakness,
//! "A u-v subrectangle that is just a little too large to satisfy the sampling rate results
//! in the creation of 4 new u-v subrectangles, and each new u-v subrectangle contains 5 new
//! sample points. In practice, this results in taking 20-25 times the number of samples
//! required. This suggests that a more judicious method of selecting new sample points is
//! desirable." (ch. 3)
//!
//! 1. **Anisotropic splits.** The eight sums give the screen length of the three u-lines
//!    (2.1, 2.6, 2.7) and of the three v-lines (2.2, 2.4, 2.8). A piece is split only across
//!    the direction that needs it: in u when its u-lines are too long for a dice, in v when
//!    its v-lines are (a two-way split when only one direction is too long). A piece small
//!    enough to dice is still split across one direction when that is estimated to shade
//!    fewer points: uneven lines (a disk's rings, a perspective floor) diced evenly would
//!    oversample their short side. The estimate is the shading lattice `(mu+1)(mv+1)` of
//!    the piece against the sum for its two halves, whose lines are read off the nine
//!    points.
//! 2. **Dicing.** A piece whose lines need at most [`DICE_SHADE_MAX`] shading spacings (and
//!    [`DICE_LATTICE_MAX`] sampling spacings) is diced at once into a lattice of the exact
//!    size needed: `mu = ceil(Lu / shading spacing)` shading intervals along u, each cut into
//!    `ru = ceil(Lu / mu / sampling spacing)` sampling intervals; the lattice points on the
//!    coarse `mu × mv` grid are mapped and shaded, the others take both their colour and
//!    their 3D-pixel-space position bilinearly from them (the `lattice` module says why,
//!    and bounds the error: second order in the shading spacing).
//!
//! 3. **Uneven rows.** A dice's lattice is sized by its longest u-line, but each row of its
//!    shading lattice shades only the points it needs: greedily, the farthest point along
//!    the row within one shading spacing of the last one shaded, both ends always. The
//!    points between are coloured linearly along the row before the sampling lattice is
//!    interpolated. A quadric's rows at a pole or an apex map to one point and shade only
//!    their ends. (The private `rows` module has the rule; `ShadeIn::du` of such a point is
//!    the u-distance to the next point shaded on its row.)
//! 4. **Coverage per shading cell.** Where a shading cell holds at most 2 × 2 sampling
//!    cells, it sends one coverage sample, its boundary through its sampling points (the
//!    octagon a h b g d i c e of a leaf for 2 × 2), instead of one quad per sampling cell:
//!    the same region, a quarter of the samples for the object image to clip and filter.
//! 5. **Sides 1** ([`Options::one_sided`]): nothing back-facing is sent, and a dice
//!    shades a back-facing shading point only when its colour reaches a front-facing
//!    lattice point (through a shading cell holding one, or through its row's unshaded
//!    points).
//!
//! The rate test here is on edges, `≤` the spacing, not on the diagonals: the shading rate
//! is an *area* per point, and a lattice whose edges are at most √ShadingRate has at most
//! ShadingRate of area per point, whatever its shear. (The diagonal sums cost the thesis
//! a factor 2 in point count on their own.)
//!
//! ## Don't-send, by ownership
//! Pieces now differ in size within a loop, so a point can be the corner of a small piece
//! and an edge midpoint of a large neighbour: the four-way neighbour test no longer holds.
//! Instead nothing is sent when a piece splits; a piece sends only when it ends (leaf or
//! dice), and then only the points it *owns*: those in its half-open rectangle
//! `[u0, u1) × [v0, v1)`, closed on the primitive's far edges u = 1 and v = 1. The ending
//! pieces tile the unit square, so every u-v point is owned by at most one piece: exactly
//! once, by construction. A leaf owns its corner a (and b, c, d on the far edges); a dice
//! owns its lattice less its right column and bottom row (unless on the far edges).

use crate::drive::{ChunkOut, Sizes, Span, Spares, chunk_len, par_map, pieces, walk};
use crate::error::PapsError;
use crate::interface::{POLY_VERTICES, PixelSpaceSurface, PointShader, PointSink, SentBatch};
use crate::lattice::{self, Dims};
use crate::measure::{self, A, B, C, CHANNELS, D, E, F, G, H, I};
use crate::options::{Options, Spacings};
use crate::root::root;
use crate::rows;
use crate::soa::{Cells, Geo, Point, push_sent, reserve_coverage, reserve_points};
use crate::stats::Stats;

/// Most shading intervals along one direction of a dice.
pub const DICE_SHADE_MAX: u64 = 32;
/// Most sampling intervals along one direction of a dice.
pub const DICE_LATTICE_MAX: u64 = 64;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Culled,
    NonFinite,
    Leaf { forced: bool },
    Split { su: bool, sv: bool, shade: bool },
    Dice { nu: u32, nv: u32, ru: u32, rv: u32 },
}

/// Intervals needed along one direction: (shading intervals, sampling per shading).
fn intervals(len: f32, sp: Spacings) -> (u64, u64) {
    // `as` saturates, and a NaN length was excluded before.
    let m = ((len / sp.shading).ceil() as u64).max(1);
    let r = ((len / m as f32 / sp.sampling).ceil() as u64).max(1);
    (m, r)
}

/// Shading points a dice of lines this long would shade: `(mu + 1) (mv + 1)`, its own
/// lattice and the far edges it shades for interpolation.
fn dice_cost(lu: f32, lv: f32, sp: Spacings) -> f32 {
    let m = |l: f32| (l / sp.shading).ceil().max(1.0) + 1.0;
    m(lu) * m(lv)
}

fn dist(p: [f32; 2], q: [f32; 2]) -> f32 {
    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt()
}

fn max3(a: f32, b: f32, c: f32) -> f32 {
    a.max(b).max(c)
}

/// Would splitting across v (`true`) or u (`false`) shade fewer points than dicing now?
/// Estimated from the nine points: each half's lines are the halves of the piece's lines.
fn split_pays(p: &[[f32; 2]; 9], sums: &[f32; 8], sp: Spacings, across_v: bool) -> bool {
    let ([umax, _], [vmax, _]) = measure::line_extents(sums);
    let now = dice_cost(umax, vmax, sp);
    let halves = if across_v {
        let top_v = max3(dist(p[A], p[E]), dist(p[H], p[F]), dist(p[B], p[G]));
        let bottom_v = max3(dist(p[E], p[C]), dist(p[F], p[I]), dist(p[G], p[D]));
        dice_cost(sums[0].max(sums[6]), top_v, sp) + dice_cost(sums[6].max(sums[5]), bottom_v, sp)
    } else {
        let left_u = max3(dist(p[A], p[H]), dist(p[E], p[F]), dist(p[C], p[I]));
        let right_u = max3(dist(p[H], p[B]), dist(p[F], p[G]), dist(p[I], p[D]));
        dice_cost(left_u, sums[1].max(sums[7]), sp) + dice_cost(right_u, sums[7].max(sums[3]), sp)
    };
    halves < now
}

fn classify(p: &[[f32; 2]; 9], depth: (u8, u8), opts: &Options, sp: Spacings) -> Kind {
    let sums = measure::eight_sums(p);
    let ([umax, _], [vmax, _]) = measure::line_extents(&sums);
    let shading_met = umax <= sp.shading && vmax <= sp.shading;
    if umax <= sp.sampling && vmax <= sp.sampling {
        return Kind::Leaf { forced: false };
    }
    let (mu, ru) = intervals(umax, sp);
    let (mv, rv) = intervals(vmax, sp);
    let (nu, nv) = (mu.saturating_mul(ru), mv.saturating_mul(rv));
    let too_big_u = mu > DICE_SHADE_MAX || nu > DICE_LATTICE_MAX;
    let too_big_v = mv > DICE_SHADE_MAX || nv > DICE_LATTICE_MAX;
    let can_u = depth.0 < opts.max_depth;
    let can_v = depth.1 < opts.max_depth;
    let (mut su, mut sv) = (too_big_u && can_u, too_big_v && can_v);
    if !su && !sv && !shading_met {
        // Uneven lines (a disk's rings, a perspective floor): split where it saves shading.
        let pays_v = can_v && mv > 1 && split_pays(p, &sums, sp, true);
        let pays_u = can_u && mu > 1 && split_pays(p, &sums, sp, false);
        (su, sv) = (pays_u, pays_v);
    }
    if su || sv {
        return Kind::Split {
            su,
            sv,
            shade: !shading_met,
        };
    }
    if too_big_u || too_big_v {
        return Kind::Leaf { forced: true };
    }
    Kind::Dice {
        nu: nu as u32,
        nv: nv as u32,
        ru: ru as u32,
        rv: rv as u32,
    }
}

/// Sends the points a piece owns among its corners (leaf case); with `one_sided`, only the
/// front-facing ones.
fn send_owned_corners(
    b: &mut SentBatch,
    st: &mut Stats,
    (r, one_sided): (&crate::UvRect, bool),
    corners: &[Point; 4],
) {
    let far_u = r.u1 == 1.0;
    let far_v = r.v1 == 1.0;
    let owned = [true, far_u, far_v, far_u && far_v];
    let uv = [(r.u0, r.v0), (r.u1, r.v0), (r.u0, r.v1), (r.u1, r.v1)];
    for n in 0..4 {
        if owned[n] && (corners[n].front || !one_sided) {
            push_sent(&mut b.points, uv[n].0, uv[n].1, &corners[n]);
            st.sent += 1;
        }
    }
}

fn is_corner(k: u32, l: u32, nu: u32, nv: u32) -> bool {
    (k == 0 || k == nu) && (l == 0 || l == nv)
}

/// One piece of a chunk and what Steps 3–4 decided for it.
struct Plan<'a> {
    cells: &'a Cells,
    k: usize,
    kind: Kind,
    /// Offset of e f g h i in the chunk's midpoint batch.
    mid: usize,
    /// Offset of the lattice in the chunk's lattice batch (dice only).
    lat: usize,
    /// Offset of the shading lattice in the chunk's mapped grid batch (dice only).
    grid: usize,
    /// Offset of the piece's shaded points in the chunk's shading batch.
    shade: usize,
}

fn chunk(
    (c, spares): (&[Span<'_>], &Spares),
    surface: &impl PixelSpaceSurface,
    shader: &impl PointShader,
    opts: &Options,
    sp: Spacings,
) -> ChunkOut {
    let mut st = Stats::default();
    // Step 3, then Step 2 for the survivors.
    let n = chunk_len(c);
    let mut plans = Vec::with_capacity(n);
    let mut mids = Geo::with_capacity(5 * n);
    for (cells, k) in pieces(c) {
        let r = cells.rect(k);
        let mut plan = Plan {
            cells,
            k,
            kind: Kind::Culled,
            mid: 0,
            lat: 0,
            grid: 0,
            shade: 0,
        };
        if opts.may_be_visible(&surface.bound(r)) {
            plan.kind = Kind::NonFinite;
            plan.mid = mids.len();
            let (um, vm) = (0.5 * (r.u0 + r.u1), 0.5 * (r.v0 + r.v1));
            for (u, v) in [(r.u0, vm), (um, vm), (r.u1, vm), (um, r.v0), (um, r.v1)] {
                mids.push_uv(u, v);
            }
        }
        plans.push(plan);
    }
    mids.map(surface);
    // Step 4; sizes of the lattices, of the shading batch and of the output.
    let mut n_edge = 0;
    let (mut n_lat, mut n_grid, mut n_sent, mut n_cov, mut n_children, mut n_shade) =
        (0, 0, 0, 0, 0, 0);
    for p in plans.iter_mut() {
        if p.kind == Kind::Culled {
            continue;
        }
        let corners = p.cells.corners(p.k);
        let finite = (0..5).all(|q| mids.finite(p.mid + q))
            && corners
                .iter()
                .all(|c| c.x.is_finite() && c.y.is_finite() && c.z.is_finite());
        if !finite {
            continue;
        }
        let xy = nine(&corners, &mids, p.mid);
        let depth = (p.cells.lu[p.k], p.cells.lv[p.k]);
        p.kind = classify(&xy, depth, opts, sp);
        match p.kind {
            Kind::Dice { nu, nv, ru, rv } => {
                let d = Dims { nu, nv, ru, rv };
                n_shade += d.shading_points();
                p.lat = n_lat;
                p.grid = n_grid;
                n_grid += d.shading_points();
                n_edge += lattice::boundary_points(d);
                n_lat += d.lattice_points();
                n_sent += d.lattice_points();
                n_cov += (nu * nv) as usize;
            }
            Kind::Leaf { .. } => {
                n_sent += 4;
                n_cov += 1;
            }
            Kind::Split { su, sv, .. } => {
                n_children += if su && sv { 4 } else { 2 };
                n_shade += 5;
            }
            _ => {}
        }
    }
    // Step 2 for the dice: only their shading lattices are mapped, in one batch; the
    // sampling lattices are interpolated from them (see `lattice` for why and how exact).
    let mut grid = Geo::with_capacity(n_grid);
    for p in &plans {
        if let Kind::Dice { nu, nv, ru, rv } = p.kind {
            lattice::push_shading(&mut grid, Dims { nu, nv, ru, rv }, &p.cells.rect(p.k));
        }
    }
    grid.map(surface);
    // Which shading points each row shades (see `rows`: uneven rows shade sparsely).
    let mut picked = Vec::with_capacity(n_grid);
    for p in &plans {
        if let Kind::Dice { nu, ru, .. } = p.kind {
            let gw = (nu / ru) as usize + 1;
            for row in (p.grid..p.grid + n_rows(p.kind) * gw).step_by(gw) {
                let q = row..row + gw;
                rows::pick_row(&grid.x[q.clone()], &grid.y[q], sp.shading, &mut picked);
            }
        }
    }
    let mut edge = Geo::with_capacity(n_edge);
    for p in &plans {
        if let Kind::Dice { nu, nv, ru, rv } = p.kind {
            lattice::push_boundary(&mut edge, Dims { nu, nv, ru, rv }, &p.cells.rect(p.k));
        }
    }
    edge.map(surface);
    let mut edge_at = 0;
    let mut lat = Geo::with_capacity(n_lat);
    let mut lattice_scratch = lattice::Scratch::default();
    for p in &plans {
        if let Kind::Dice { nu, nv, ru, rv } = p.kind {
            let d = Dims { nu, nv, ru, rv };
            let r = p.cells.rect(p.k);
            let sc = &mut lattice_scratch;
            lattice::push_lattice((&grid, p.grid), (&edge, edge_at), d, &r, sc, &mut lat);
            edge_at += lattice::boundary_points(d);
        }
    }
    // Sides 1: which shading points' colours reach a front-facing lattice point.
    let mut live = Vec::new();
    if opts.one_sided {
        live.reserve(n_grid);
        for p in &plans {
            if let Kind::Dice { nu, nv, ru, rv } = p.kind {
                let d = Dims { nu, nv, ru, rv };
                let picked = &picked[p.grid..p.grid + d.shading_points()];
                push_live(
                    &lat.front[p.lat..p.lat + d.lattice_points()],
                    d,
                    picked,
                    &mut live,
                );
            }
        }
    }
    let is_live = |g: usize| live.is_empty() || live[g];
    // Step 5: one shading batch for the chunk, queued in plan order.
    let mut queue = Geo::with_capacity(n_shade);
    for p in plans.iter_mut() {
        p.shade = queue.len();
        match p.kind {
            Kind::Split {
                su,
                sv,
                shade: true,
            } => {
                // The new points become corners of the children: their spacing.
                let r = p.cells.rect(p.k);
                let half = |yes: bool| if yes { 0.5 } else { 1.0 };
                let spacing = ((r.u1 - r.u0) * half(su), (r.v1 - r.v0) * half(sv));
                for q in new_points(su, sv) {
                    queue.push_from(&mids, p.mid + q - E, spacing);
                }
            }
            Kind::Dice { nu, nv, ru, rv } => {
                let d = Dims { nu, nv, ru, rv };
                let r = p.cells.rect(p.k);
                let (mu, mv) = d.shading();
                let gw = mu as usize + 1;
                let (du, dv) = ((r.u1 - r.u0) / f64::from(mu), (r.v1 - r.v0) / f64::from(mv));
                for ll in 0..=mv {
                    let row = p.grid + ll as usize * gw;
                    let pk = &picked[row..row + gw];
                    let sparse = pk.contains(&false);
                    for kk in 0..=mu {
                        let (k, l) = (kk * ru, ll * rv);
                        let g = row + kk as usize;
                        if pk[kk as usize]
                            && !is_corner(k, l, nu, nv)
                            && needs_colour(k, l, &d, &r, sparse)
                            && is_live(g)
                        {
                            let span = rows::picked_span(pk, kk as usize) as f64;
                            queue.push_from(&grid, g, (du * span, dv));
                        }
                    }
                }
            }
            _ => {}
        }
    }
    let shaded = queue.shade(shader);
    st.shaded += queue.len() as u64;
    // Steps 5–7 per piece: colours, sends, coverage, children.
    let mut b = spares.take();
    reserve_points(&mut b.points, n_sent);
    reserve_coverage(&mut b.coverage, n_cov);
    let mut children = spares.take_cells(n_children);
    let mut scratch = DiceScratch::default();
    for p in &plans {
        let (cells, k) = (p.cells, p.k);
        match p.kind {
            Kind::Culled => st.culled += 1,
            Kind::NonFinite => st.non_finite += 1,
            Kind::Leaf { forced } => {
                let (corners, r) = (cells.corners(k), cells.rect(k));
                st.leaves += 1;
                st.forced_leaves += u64::from(forced);
                send_owned_corners(&mut b, &mut st, (&r, opts.one_sided), &corners);
                let nine = nine(&corners, &mids, p.mid);
                let area = measure::leaf_area(&nine);
                let f = mids.point(p.mid + 1);
                if f.front || !opts.one_sided {
                    b.coverage.push(
                        [f.x, f.y, f.z],
                        area as f32,
                        f.front,
                        &measure::leaf_octagon(&nine),
                    );
                    st.add_area(area, f.front);
                } else {
                    st.back_area += area;
                }
            }
            Kind::Split { su, sv, shade } => {
                let corners = cells.corners(k);
                let mut pt = [Point::default(); 9];
                pt[..4].copy_from_slice(&corners);
                let interp = measure::interpolate(&std::array::from_fn(|c| corners[c].ch));
                for q in E..=I {
                    pt[q] = mids.point(p.mid + q - E);
                    pt[q].ch = interp[q - E];
                }
                let mut s = p.shade;
                for &q in new_points(su, sv) {
                    if shade {
                        pt[q].ch = std::array::from_fn(|c| shaded[c][s]);
                        s += 1;
                    } else {
                        st.interpolated += 1;
                    }
                }
                let (i, j) = (cells.i[k], cells.j[k]);
                let (lu, lv) = (cells.lu[k], cells.lv[k]);
                match (su, sv) {
                    (true, true) => {
                        let (l, m, ci, cj) = (lu + 1, lv + 1, 2 * i, 2 * j);
                        children.push(l, m, ci, cj, [&pt[A], &pt[H], &pt[E], &pt[F]]);
                        children.push(l, m, ci + 1, cj, [&pt[H], &pt[B], &pt[F], &pt[G]]);
                        children.push(l, m, ci, cj + 1, [&pt[E], &pt[F], &pt[C], &pt[I]]);
                        children.push(l, m, ci + 1, cj + 1, [&pt[F], &pt[G], &pt[I], &pt[D]]);
                    }
                    (true, false) => {
                        children.push(lu + 1, lv, 2 * i, j, [&pt[A], &pt[H], &pt[C], &pt[I]]);
                        children.push(lu + 1, lv, 2 * i + 1, j, [&pt[H], &pt[B], &pt[I], &pt[D]]);
                    }
                    _ => {
                        children.push(lu, lv + 1, i, 2 * j, [&pt[A], &pt[B], &pt[E], &pt[G]]);
                        children.push(lu, lv + 1, i, 2 * j + 1, [&pt[E], &pt[G], &pt[C], &pt[D]]);
                    }
                }
            }
            Kind::Dice { nu, nv, ru, rv } => {
                st.diced += 1;
                let dice = Dice {
                    d: Dims { nu, nv, ru, rv },
                    r: cells.rect(k),
                    corners: cells.corners(k),
                    lat: p.lat,
                    shade: p.shade,
                    one_sided: opts.one_sided,
                };
                let g = p.grid..p.grid + dice.d.shading_points();
                let live = if live.is_empty() {
                    None
                } else {
                    Some(&live[g.clone()])
                };
                let colours = (&shaded, &picked[g], live);
                dice.emit(&lat, colours, &mut scratch, &mut b, &mut st);
            }
        }
    }
    ChunkOut {
        batch: b,
        children,
        stats: st,
    }
}

/// Reused buffers of [`Dice::emit`].
#[derive(Default)]
struct DiceScratch {
    /// Colours of the shading lattice, channel-major: `grid[c][L * (mu + 1) + K]`.
    grid: [Vec<f32>; CHANNELS],
    /// One sampling row's colours at the shading columns, channel-major.
    row: [Vec<f32>; CHANNELS],
    /// One sampling row's interpolated colours, channel-major.
    out: [Vec<f32>; CHANNELS],
    /// The sampling columns' fractions j / ru inside a shading cell.
    frac: Vec<f32>,
}

/// One piece diced into a lattice, with where its data lie in the chunk's batches.
struct Dice {
    d: Dims,
    r: crate::UvRect,
    corners: [Point; 4],
    lat: usize,
    shade: usize,
    /// Sides 1: send front-facing points and samples only.
    one_sided: bool,
}

/// Colours a dice's emit reads: the chunk's shading batch, the dice's picks (see `rows`) and,
/// under Sides 1, its shading points' liveness (`None`: all live).
type Colours<'a> = (&'a [Vec<f32>; CHANNELS], &'a [bool], Option<&'a [bool]>);

impl Dice {
    /// Colours the lattice (shaded points from the chunk's shading batch, the shading
    /// points a row did not pick linear between its picks, the others bilinear within their
    /// shading cell) and sends its owned points and its cells' coverage, row by row over
    /// contiguous slices. A shading point that is not live (Sides 1: its colour reaches no
    /// front-facing point) was not shaded and colours only back-facing points, which are not
    /// sent.
    fn emit(
        &self,
        lat: &Geo,
        (shaded, picked, live): Colours<'_>,
        sc: &mut DiceScratch,
        b: &mut SentBatch,
        st: &mut Stats,
    ) {
        let Dims { nu, nv, ru, rv } = self.d;
        let (mu, mv) = (nu / ru, nv / rv);
        let (w, gw) = ((nu + 1) as usize, (mu + 1) as usize);
        // The shading lattice's colours, in the order they were queued; corners carried.
        for g in sc.grid.iter_mut() {
            g.clear();
            g.resize(gw * (mv + 1) as usize, 0.0);
        }
        let mut s = self.shade;
        for ll in 0..=mv {
            let row = ll as usize * gw..(ll as usize + 1) * gw;
            let pk = &picked[row.clone()];
            let sparse = pk.contains(&false);
            for kk in 0..=mu {
                let (k, l) = (kk * ru, ll * rv);
                let at = row.start + kk as usize;
                if !pk[kk as usize] {
                    // Coloured by `fill_row` below; counted where it is sent.
                    st.interpolated += u64::from(owned(k, l, nu, nv, &self.r));
                } else if is_corner(k, l, nu, nv) {
                    let n = usize::from(k == nu) + 2 * usize::from(l == nv);
                    for (g, &v) in sc.grid.iter_mut().zip(&self.corners[n].ch) {
                        g[at] = v;
                    }
                } else if needs_colour(k, l, &self.d, &self.r, sparse)
                    && live.is_none_or(|lv| lv[at])
                {
                    for (g, sh) in sc.grid.iter_mut().zip(shaded) {
                        g[at] = sh[s];
                    }
                    s += 1;
                }
            }
            if sparse {
                for g in sc.grid.iter_mut() {
                    rows::fill_row(&mut g[row.clone()], pk);
                }
            }
        }
        // The fractions of the sampling columns inside one shading cell.
        sc.frac.clear();
        sc.frac.extend((0..ru).map(|j| j as f32 / ru as f32));
        let far_u = self.r.u1 == 1.0;
        let far_v = self.r.v1 == 1.0;
        let nk = nu as usize + usize::from(far_u);
        let nl = nv + u32::from(far_v);
        let end = self.lat + w * (nv + 1) as usize;
        let all_finite = finite_all(&lat.x[self.lat..end])
            & finite_all(&lat.y[self.lat..end])
            & finite_all(&lat.z[self.lat..end]);
        let interpolated_per_row = |l: u32| {
            if l.is_multiple_of(rv) {
                nk - nk.div_ceil(ru as usize)
            } else {
                nk
            }
        };
        for l in 0..nl {
            let ll = (l / rv).min(mv - 1);
            let j = l - ll * rv;
            let t = j as f32 / rv as f32;
            let (top, bottom) = ((ll as usize) * gw, (ll as usize + 1) * gw);
            for c in 0..CHANNELS {
                let g = &sc.grid[c];
                // The row's colours at the shading columns: a shading row itself where
                // the sampling row lies on one (exact), else linear between two.
                let row = &mut sc.row[c];
                row.clear();
                if j == 0 {
                    row.extend_from_slice(&g[top..top + gw]);
                } else if l == nv {
                    row.extend_from_slice(&g[bottom..bottom + gw]);
                } else {
                    row.extend(
                        g[top..top + gw]
                            .iter()
                            .zip(&g[bottom..bottom + gw])
                            .map(|(&a, &z)| a + (z - a) * t),
                    );
                }
                // Then linear along the row within each shading cell (the far column is
                // the last shading column itself); only the first `nk` are owned.
                let out = &mut sc.out[c];
                out.clear();
                lattice::lerp_row(row, &sc.frac, out);
            }
            st.interpolated += interpolated_per_row(l) as u64;
            let at = self.lat + l as usize * w;
            let q = at..at + nk;
            let p = &mut b.points;
            let all_sent = !self.one_sided || lat.front[q.clone()].iter().all(|&f| f);
            if all_finite && all_sent {
                p.u.extend_from_slice(&lat.u[q.clone()]);
                p.v.extend_from_slice(&lat.v[q.clone()]);
                p.x.extend_from_slice(&lat.x[q.clone()]);
                p.y.extend_from_slice(&lat.y[q.clone()]);
                p.z.extend_from_slice(&lat.z[q.clone()]);
                p.front.extend_from_slice(&lat.front[q]);
                for c in 0..3 {
                    p.colour[c].extend_from_slice(&sc.out[c][..nk]);
                    p.opacity[c].extend_from_slice(&sc.out[3 + c][..nk]);
                }
                st.sent += nk as u64;
            } else {
                for (n, g) in q.enumerate() {
                    if lat.finite(g) && (lat.front[g] || !self.one_sided) {
                        let mut pt = lat.point(g);
                        pt.ch = std::array::from_fn(|c| sc.out[c][n]);
                        push_sent(p, lat.u[g], lat.v[g], &pt);
                        st.sent += 1;
                    }
                }
            }
        }
        if ru == 2 && rv == 2 && all_finite && !self.one_sided {
            self.cover_octagons(lat, b, st);
            return;
        }
        if ru <= 2 && rv <= 2 && ru * rv > 1 {
            self.cover_shading_cells(lat, b, st);
            return;
        }
        // Step 6, coverage: one sample per lattice cell, its area by the diagonals'
        // cross product (the shoelace formula of a quadrilateral), at the mean of its
        // corners, with its first corner's facing, and its quad as the polygon.
        let (n, cv) = (nu as usize, &mut b.coverage);
        for l in 0..nv as usize {
            let r0 = self.lat + l * w;
            let r1 = r0 + w;
            let (x0, x1) = (&lat.x[r0..r0 + w], &lat.x[r1..r1 + w]);
            let (y0, y1) = (&lat.y[r0..r0 + w], &lat.y[r1..r1 + w]);
            let (z0, z1) = (&lat.z[r0..r0 + w], &lat.z[r1..r1 + w]);
            let f0 = &lat.front[r0..r0 + n];
            // The four corners of every cell of the row, as slices of one length.
            let (xa, xb, xc, xd) = (&x0[..n], &x0[1..], &x1[1..], &x1[..n]);
            let (ya, yb, yc, yd) = (&y0[..n], &y0[1..], &y1[1..], &y1[..n]);
            let (za, zb, zc, zd) = (&z0[..n], &z0[1..], &z1[1..], &z1[..n]);
            let area = |k: usize| {
                let (dx1, dy1) = (xc[k] - xa[k], yc[k] - ya[k]);
                let (dx2, dy2) = (xd[k] - xb[k], yd[k] - yb[k]);
                0.5 * (dx1 * dy2 - dy1 * dx2).abs()
            };
            let mean = |a: &[f32], b: &[f32], c: &[f32], d: &[f32], k: usize| {
                (a[k] + b[k] + c[k] + d[k]) * 0.25
            };
            let at = cv.x.len();
            let all_sent = !self.one_sided || f0.iter().all(|&f| f);
            let mut dropped = 0.0f64;
            if all_finite && all_sent {
                for v in [&mut cv.x, &mut cv.y, &mut cv.z, &mut cv.area] {
                    v.resize(at + n, 0.0);
                }
                cv.front.extend_from_slice(f0);
                for (k, o) in cv.area[at..].iter_mut().enumerate() {
                    *o = area(k);
                }
                for (k, o) in cv.x[at..].iter_mut().enumerate() {
                    *o = mean(xa, xb, xc, xd, k);
                }
                for (k, o) in cv.y[at..].iter_mut().enumerate() {
                    *o = mean(ya, yb, yc, yd, k);
                }
                for (k, o) in cv.z[at..].iter_mut().enumerate() {
                    *o = mean(za, zb, zc, zd, k);
                }
                for (cs, px) in [
                    (&[xa, xb, xc, xd], &mut cv.poly_x),
                    (&[ya, yb, yc, yd], &mut cv.poly_y),
                ] {
                    // The quad a b c d, padded with d to the fixed vertex count.
                    let start = px.len();
                    px.resize(start + n * POLY_VERTICES, 0.0);
                    let quads = px[start..].chunks_exact_mut(POLY_VERTICES);
                    let corners = cs[0].iter().zip(cs[1]).zip(cs[2]).zip(cs[3]);
                    for (o, (((&a, &b), &c), &d)) in quads.zip(corners) {
                        o[0] = a;
                        o[1] = b;
                        o[2] = c;
                        o[3..].fill(d);
                    }
                }
            } else {
                for k in 0..n {
                    let c = [xa[k], xb[k], xc[k], xd[k], ya[k], yb[k], yc[k], yd[k]];
                    let d = [za[k], zb[k], zc[k], zd[k]];
                    if self.one_sided && !f0[k] {
                        // Sides 1: a back-facing cell is not sent; its area still counts.
                        dropped += f64::from(area(k));
                    } else if c.into_iter().chain(d).all(f32::is_finite) {
                        let (mx, my) = (mean(xa, xb, xc, xd, k), mean(ya, yb, yc, yd, k));
                        let poly = measure::quad_polygon(
                            [xa[k], ya[k]],
                            [xb[k], yb[k]],
                            [xc[k], yc[k]],
                            [xd[k], yd[k]],
                        );
                        let centre = [mx, my, mean(za, zb, zc, zd, k)];
                        cv.push(centre, area(k), f0[k], &poly);
                    }
                }
            }
            let (mut front_sum, mut back_sum) = (0.0f64, 0.0f64);
            for (&a, &f) in cv.area[at..].iter().zip(&cv.front[at..]) {
                let a = f64::from(a);
                if f {
                    front_sum += a;
                } else {
                    back_sum += a;
                }
            }
            st.coverage_samples += (cv.x.len() - at) as u64;
            st.front_area += front_sum;
            st.back_area += back_sum + dropped;
        }
    }
}

impl Dice {
    /// [`Dice::cover_shading_cells`] for the common case, 2 × 2 sampling cells per shading
    /// cell, every point finite and both faces sent: the same samples, written over
    /// contiguous slices a shading row at a time. Each cell's nine lattice points are a
    /// leaf's a … i, so its polygon is the octagon a h b g d i c e.
    fn cover_octagons(&self, lat: &Geo, b: &mut SentBatch, st: &mut Stats) {
        let (mu, mv) = self.d.shading();
        let (w, n) = (self.d.nu as usize + 1, mu as usize);
        let cv = &mut b.coverage;
        // Half the cross product of the diagonals: a quad's area (p in boundary order).
        let quad = |p: [[f32; 2]; 4]| {
            let (d1, d2) = (
                [p[2][0] - p[0][0], p[2][1] - p[0][1]],
                [p[3][0] - p[1][0], p[3][1] - p[1][1]],
            );
            0.5 * (d1[0] * d2[1] - d1[1] * d2[0]).abs()
        };
        for ll in 0..mv as usize {
            let r0 = self.lat + 2 * ll * w;
            let rows = [r0, r0 + w, r0 + 2 * w].map(|r| r..r + w);
            let [x0, x1, x2] = rows.clone().map(|r| &lat.x[r]);
            let [y0, y1, y2] = rows.clone().map(|r| &lat.y[r]);
            let [z0, _, z2] = rows.clone().map(|r| &lat.z[r]);
            let at = cv.x.len();
            for v in [&mut cv.x, &mut cv.y, &mut cv.z, &mut cv.area] {
                v.resize(at + n, 0.0);
            }
            cv.front
                .extend(lat.front[rows[0].clone()].iter().step_by(2).take(n));
            let (px, py) = (cv.poly_x.len(), cv.poly_y.len());
            cv.poly_x.resize(px + n * POLY_VERTICES, 0.0);
            cv.poly_y.resize(py + n * POLY_VERTICES, 0.0);
            let polys = cv.poly_x[px..]
                .chunks_exact_mut(POLY_VERTICES)
                .zip(cv.poly_y[py..].chunks_exact_mut(POLY_VERTICES));
            let outs = cv.x[at..]
                .iter_mut()
                .zip(&mut cv.y[at..])
                .zip(&mut cv.z[at..])
                .zip(&mut cv.area[at..]);
            for (c, ((((ox, oy), oz), oa), (qx, qy))) in outs.zip(polys).enumerate() {
                let k = 2 * c;
                let p = |xs: &[f32], ys: &[f32], j: usize| [xs[k + j], ys[k + j]];
                let (a, h, bb) = (p(x0, y0, 0), p(x0, y0, 1), p(x0, y0, 2));
                let (e, f, g) = (p(x1, y1, 0), p(x1, y1, 1), p(x1, y1, 2));
                let (cc, i, d) = (p(x2, y2, 0), p(x2, y2, 1), p(x2, y2, 2));
                *oa = quad([a, h, f, e])
                    + quad([h, bb, g, f])
                    + quad([e, f, i, cc])
                    + quad([f, g, d, i]);
                *ox = (a[0] + bb[0] + cc[0] + d[0]) * 0.25;
                *oy = (a[1] + bb[1] + cc[1] + d[1]) * 0.25;
                *oz = (z0[k] + z0[k + 2] + z2[k] + z2[k + 2]) * 0.25;
                for (o, v) in [a, h, bb, g, d, i, cc, e].into_iter().enumerate() {
                    qx[o] = v[0];
                    qy[o] = v[1];
                }
            }
            let (mut front_sum, mut back_sum) = (0.0f64, 0.0f64);
            for (&a, &f) in cv.area[at..].iter().zip(&cv.front[at..]) {
                if f {
                    front_sum += f64::from(a);
                } else {
                    back_sum += f64::from(a);
                }
            }
            st.coverage_samples += n as u64;
            st.front_area += front_sum;
            st.back_area += back_sum;
        }
    }

    /// Step 6, coverage, one sample per *shading* cell (for `ru, rv ≤ 2`): its polygon is
    /// the cell's boundary through its `2 (ru + rv) ≤ 8` sampling points (a h b g d i c e
    /// for a 2 × 2 cell, as a leaf's octagon), padded with its last vertex; its area the
    /// sum of its sampling sub-quads' unsigned areas; its centre the mean of its four
    /// corners; its facing its first corner's. The polygons tile the same region as the
    /// sampling cells' quads would (they share the lattice's vertices), with a quarter of
    /// the samples at PixelSamples 2: the object image clips and filters each sample over
    /// the pixels it touches, and that was the adaptive sampler's largest cost over the
    /// uniform one (whose cells are shading-sized).
    fn cover_shading_cells(&self, lat: &Geo, b: &mut SentBatch, st: &mut Stats) {
        let Dims { nu, ru, rv, .. } = self.d;
        let (mu, mv) = self.d.shading();
        let (w, ru, rv) = (nu as usize + 1, ru as usize, rv as usize);
        let at = |k: usize, l: usize| self.lat + l * w + k;
        let xy = |n: usize| [lat.x[n], lat.y[n]];
        let cv = &mut b.coverage;
        let mut boundary = [0usize; POLY_VERTICES];
        for ll in 0..mv as usize {
            for c in 0..mu as usize {
                let (k0, l0) = (c * ru, ll * rv);
                // The boundary, clockwise in u-v from the first corner.
                let mut nb = 0;
                for k in k0..k0 + ru {
                    boundary[nb] = at(k, l0);
                    nb += 1;
                }
                for l in l0..l0 + rv {
                    boundary[nb] = at(k0 + ru, l);
                    nb += 1;
                }
                for k in (k0 + 1..=k0 + ru).rev() {
                    boundary[nb] = at(k, l0 + rv);
                    nb += 1;
                }
                for l in (l0 + 1..=l0 + rv).rev() {
                    boundary[nb] = at(k0, l);
                    nb += 1;
                }
                let inner = (ru == 2 && rv == 2).then(|| at(k0 + 1, l0 + 1));
                if !boundary[..nb].iter().chain(&inner).all(|&n| lat.finite(n)) {
                    continue;
                }
                let mut area = 0.0f64;
                for l in l0..l0 + rv {
                    for k in k0..k0 + ru {
                        let (a, b, d, c) = (at(k, l), at(k + 1, l), at(k + 1, l + 1), at(k, l + 1));
                        area += measure::quad_area(xy(a), xy(b), xy(d), xy(c));
                    }
                }
                let corners = [
                    at(k0, l0),
                    at(k0 + ru, l0),
                    at(k0 + ru, l0 + rv),
                    at(k0, l0 + rv),
                ];
                let mean = |f: &[f32]| corners.iter().map(|&n| f[n]).sum::<f32>() * 0.25;
                let front = lat.front[corners[0]];
                if self.one_sided && !front {
                    st.back_area += area;
                    continue;
                }
                let poly: [[f32; 2]; POLY_VERTICES] =
                    std::array::from_fn(|v| xy(boundary[v.min(nb - 1)]));
                cv.push(
                    [mean(&lat.x), mean(&lat.y), mean(&lat.z)],
                    area as f32,
                    front,
                    &poly,
                );
                st.add_area(area, front);
            }
        }
    }
}

/// True when every value is finite (a branch-free fold the compiler vectorises).
fn finite_all(v: &[f32]) -> bool {
    v.iter()
        .fold(0u32, |bad, x| bad | u32::from(!x.is_finite()))
        == 0
}

/// Does the dice own lattice point (k, l)? Half-open, closed on the far edges.
fn owned(k: u32, l: u32, nu: u32, nv: u32, r: &crate::UvRect) -> bool {
    (k < nu || r.u1 == 1.0) && (l < nv || r.v1 == 1.0)
}

/// Is the colour of shading-lattice point (k, l) needed: sent, or used to interpolate an
/// owned point? An unowned right column is needed only when sampling points lie before it
/// (ru > 1) or its row is shaded sparsely (`sparse`: unpicked shading points lie before
/// it), an unowned bottom row only when sampling points lie above it (rv > 1).
fn needs_colour(k: u32, l: u32, d: &Dims, r: &crate::UvRect, sparse: bool) -> bool {
    owned(k, l, d.nu, d.nv, r)
        || (k == d.nu && l < d.nv && (d.ru > 1 || sparse))
        || (l == d.nv && k < d.nu && d.rv > 1)
}

/// Appends, for each point of a dice's shading lattice, whether its colour reaches a
/// front-facing point of the sampling lattice `front` (rows of `nu + 1`): whether any
/// shading cell it colours holds one. A picked point colours the cells of the rows above
/// and below it from its row's previous pick to its next (the unpicked points between are
/// filled from it); an unpicked point colours nothing itself.
fn push_live(front: &[bool], d: Dims, picked: &[bool], live: &mut Vec<bool>) {
    let (mu, mv) = d.shading();
    let (mu, mv, ru, rv) = (mu as usize, mv as usize, d.ru as usize, d.rv as usize);
    let w = d.nu as usize + 1;
    // Shading cell (c, r) holds a front-facing lattice point, edges included.
    let cell: Vec<bool> = (0..mv)
        .flat_map(|r| (0..mu).map(move |c| (c, r)))
        .map(|(c, r)| {
            (r * rv..=(r + 1) * rv)
                .any(|l| front[l * w + c * ru..=l * w + (c + 1) * ru].contains(&true))
        })
        .collect();
    for ll in 0..=mv {
        let pk = &picked[ll * (mu + 1)..(ll + 1) * (mu + 1)];
        let rows = ll.saturating_sub(1)..(ll + 1).min(mv);
        for kk in 0..=mu {
            if !pk[kk] {
                live.push(false);
                continue;
            }
            let lo = pk[..kk].iter().rposition(|&p| p).unwrap_or(kk);
            let hi = pk[kk + 1..]
                .iter()
                .position(|&p| p)
                .map_or(kk, |n| kk + 1 + n);
            let reaches = rows
                .clone()
                .any(|r| cell[r * mu + lo..r * mu + hi].contains(&true));
            live.push(reaches);
        }
    }
}

/// Rows of a dice's shading lattice (`mv + 1`); 0 for other kinds.
fn n_rows(kind: Kind) -> usize {
    match kind {
        Kind::Dice { nv, rv, .. } => (nv / rv) as usize + 1,
        _ => 0,
    }
}

/// The midpoints a split makes into corners of its children.
fn new_points(su: bool, sv: bool) -> &'static [usize] {
    match (su, sv) {
        (true, true) => &[E, F, G, H, I],
        (true, false) => &[H, I],
        _ => &[E, G],
    }
}

fn nine(corners: &[Point; 4], mids: &Geo, m: usize) -> [[f32; 2]; 9] {
    let mut p = [[0.0; 2]; 9];
    for n in 0..4 {
        p[n] = corners[n].xy();
    }
    for n in 0..5 {
        p[E + n] = [mids.x[m + n], mids.y[m + n]];
    }
    p
}

/// Pieces per parallel work item: a piece can dice into thousands of points.
const CHUNK: usize = 8;
/// Most parents per block.
const WINDOW: usize = 256;

/// Runs the optimised mode on one primitive.
pub(crate) fn run(
    surface: &impl PixelSpaceSurface,
    shader: &impl PointShader,
    sink: &mut impl PointSink,
    opts: &Options,
    sp: Spacings,
) -> Result<Stats, PapsError> {
    let mut stats = Stats {
        shading_rate: opts.shading_rate,
        ..Stats::default()
    };
    let Some((cells, _)) = root(surface, shader, opts, &mut stats) else {
        stats.pieces_per_loop = vec![1, 0];
        return Ok(stats);
    };
    let sizes = Sizes {
        window: opts.max_pieces.min(4 * WINDOW) / 4,
        chunk: CHUNK,
    };
    walk(cells, sizes, sink, &mut stats, |_, chunks, spares| {
        par_map(chunks, |c| chunk((c, spares), surface, shader, opts, sp))
    });
    Ok(stats)
}
