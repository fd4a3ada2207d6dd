//! Uneven rows: which points of a dice's shading lattice are shaded.
//!
//! ## Why
//! A dice's shading lattice has `mu` shading intervals along u, sized by its *longest*
//! u-line. Quadrics are parameterised with u the sweep angle, so their rows of constant v
//! are very uneven: a sphere's row at a pole, a disk's or a cone's row at the apex maps to a
//! single point, and rows near it are short. Shading every row at `mu` intervals then spends
//! most of a small primitive's points where the screen has no room for them (a sphere 3.5
//! pixels across shaded 18 of its 45 points at its two poles).
//!
//! ## What
//! Each shading row picks its own shaded columns, greedily from its left end: the next
//! shaded column is the last one whose screen distance from the previous shaded column,
//! measured along the row's mapped shading points (a chain of chords), is at most the
//! shading spacing. Both ends are always picked. The shading points between two picked
//! columns take their colour linearly (by column index, so linearly in u) from the two,
//! before the sampling lattice is interpolated as before. So every shaded point is still
//! within one shading spacing, along its row, of the next, which is what the shading rate
//! asks; rows of constant v stay on the dice's lattice, so coverage, positions and the
//! don't-send ownership are untouched. Rows, not columns: every RenderMan quadric
//! degenerates along rows (constant v), none along columns.
//!
//! A non-finite chord counts as too long, so a row with a non-finite point is shaded in
//! full (the non-finite point itself is dropped later, as before).
//!
//! ## Sides 1
//! Under RiSides 1 nothing back-facing reaches the image, so a picked point is shaded only
//! when its colour reaches a front-facing point of the sampling lattice ([`push_live`]):
//! through a shading cell above or below it that holds one, between its row's previous
//! and next picks (the unpicked points between take their colour from it).

use crate::lattice::Dims;

/// Appends, for one shading row of `xs.len()` mapped points, whether each is picked: both
/// ends, and greedily the farthest point within `spacing` (chain length) of the last pick.
/// Returns how many were picked.
pub(crate) fn pick_row(xs: &[f32], ys: &[f32], spacing: f32, picked: &mut Vec<bool>) -> usize {
    let n = xs.len();
    if n == 0 {
        return 0;
    }
    let start = picked.len();
    picked.resize(start + n, false);
    let row = &mut picked[start..];
    row[0] = true;
    row[n - 1] = true;
    let mut count = 1 + usize::from(n > 1);
    // Chain length from the last pick to point k − 1.
    let mut chain = 0.0f32;
    for k in 1..n {
        let chord = ((xs[k] - xs[k - 1]).powi(2) + (ys[k] - ys[k - 1]).powi(2)).sqrt();
        // Written so that a NaN chord counts as too long.
        if chain + chord <= spacing {
            chain += chord;
            continue;
        }
        // Point k is too far from the last pick: pick k − 1.
        if !row[k - 1] {
            row[k - 1] = true;
            count += 1;
        }
        chain = chord;
        if chord.is_nan() || chord > spacing {
            // Too far even from k − 1: pick k as well.
            if !row[k] {
                row[k] = true;
                count += 1;
            }
            chain = 0.0;
        }
    }
    count
}

/// Fills the values of the points not picked by linear interpolation (by index) between
/// the picked points on either side. The ends must be picked.
pub(crate) fn fill_row(values: &mut [f32], picked: &[bool]) {
    let mut last = 0;
    for k in 1..values.len() {
        if picked[k] {
            if k > last + 1 {
                let (a, z) = (values[last], values[k]);
                let span = (k - last) as f32;
                for (n, v) in values[last + 1..k].iter_mut().enumerate() {
                    *v = a + (z - a) * ((n + 1) as f32 / span);
                }
            }
            last = k;
        }
    }
}

/// The distance, in columns, from picked column `k` to the next picked one (to the
/// previous one for the last column): the span of the shading cell(s) its colour reaches.
pub(crate) fn picked_span(picked: &[bool], k: usize) -> usize {
    if let Some(next) = picked[k + 1..].iter().position(|&p| p) {
        return next + 1;
    }
    picked[..k]
        .iter()
        .rposition(|&p| p)
        .map_or(1, |prev| k - prev)
}

/// Appends, for each point of a dice's shading lattice, whether its colour reaches a
/// front-facing point of the sampling lattice `front` (rows of `nu + 1`): whether any
/// shading cell it colours holds one. A picked point colours the cells of the rows above
/// and below it from its row's previous pick to its next (the unpicked points between are
/// filled from it); an unpicked point colours nothing itself.
pub(crate) fn push_live(front: &[bool], d: Dims, picked: &[bool], live: &mut Vec<bool>) {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn pick(xs: &[f32], spacing: f32) -> Vec<bool> {
        let ys = vec![0.0; xs.len()];
        let mut p = Vec::new();
        let n = pick_row(xs, &ys, spacing, &mut p);
        assert_eq!(n, p.iter().filter(|&&b| b).count());
        p
    }

    /// Every gap between consecutive picks is at most the spacing (or one chord).
    fn gaps_ok(xs: &[f32], p: &[bool], spacing: f32) {
        let picks: Vec<usize> = (0..p.len()).filter(|&k| p[k]).collect();
        for w in picks.windows(2) {
            let chain = xs[w[1]] - xs[w[0]];
            assert!(
                chain <= spacing + 1e-6 || w[1] == w[0] + 1,
                "{w:?}: {chain}"
            );
        }
    }

    #[test]
    fn a_degenerate_row_is_picked_at_its_ends_only() {
        let p = pick(&[3.0; 9], 1.0);
        assert_eq!(
            p,
            [true, false, false, false, false, false, false, false, true]
        );
    }

    #[test]
    fn a_full_row_is_picked_everywhere() {
        let xs: Vec<f32> = (0..9).map(|k| 0.9 * k as f32).collect();
        assert!(pick(&xs, 1.0).iter().all(|&b| b));
        // Chords longer than the spacing too.
        let xs: Vec<f32> = (0..5).map(|k| 3.0 * k as f32).collect();
        assert!(pick(&xs, 1.0).iter().all(|&b| b));
    }

    #[test]
    fn a_short_row_is_picked_every_other_column() {
        // Chords of 0.45: two make 0.9 ≤ 1, three 1.35 > 1.
        let xs: Vec<f32> = (0..9).map(|k| 0.45 * k as f32).collect();
        let p = pick(&xs, 1.0);
        let want: Vec<bool> = (0..9).map(|k| k % 2 == 0).collect();
        assert_eq!(p, want);
        gaps_ok(&xs, &p, 1.0);
    }

    #[test]
    fn uneven_chords_keep_every_gap_within_the_spacing() {
        let chords = [0.1, 0.2, 2.0, 0.3, 0.3, 0.3, 0.05, 0.9, 0.0, 0.0, 0.4];
        let mut xs = vec![0.0f32];
        for c in chords {
            xs.push(xs.last().unwrap() + c);
        }
        let p = pick(&xs, 1.0);
        gaps_ok(&xs, &p, 1.0);
        assert!(p[0] && p[xs.len() - 1]);
        // The 2-pixel chord has both ends picked.
        assert!(p[2] && p[3]);
    }

    #[test]
    fn a_nan_chord_forces_picks() {
        let mut xs: Vec<f32> = vec![0.0; 7];
        xs[3] = f32::NAN;
        let p = pick(&xs, 1.0);
        assert!(p[2] && p[3] && p[4], "{p:?}");
    }

    #[test]
    fn fill_is_linear_between_picks_and_spans_are_gaps() {
        let picked = [true, false, false, true, true, false, true];
        let mut v = [0.0, 9.0, 9.0, 3.0, 5.0, 9.0, 1.0];
        fill_row(&mut v, &picked);
        assert_eq!(v, [0.0, 1.0, 2.0, 3.0, 5.0, 3.0, 1.0]);
        assert_eq!(picked_span(&picked, 0), 3);
        assert_eq!(picked_span(&picked, 3), 1);
        assert_eq!(picked_span(&picked, 4), 2);
        assert_eq!(picked_span(&picked, 6), 2);
        assert_eq!(picked_span(&[true], 0), 1);
    }
}
