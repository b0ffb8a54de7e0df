//! Joining the pieces of one corridor: the last step of the `two-scale` segmentation
//! (`two_scale_segmentation.rs`, [`crate::SegmentationMethod::TwoScale`]). A corridor cut at a
//! ragged wall or beside clutter falls into pieces whose shared border spans the corridor, while
//! a room meets its neighbour through a door or an opening narrower than the room. So two
//! adjacent pieces are joined when their shared border is at least [`CORRIDOR_CUT`] times the
//! width of the wider piece (twice its peak clearance), the pair of largest ratio first, until
//! no pair qualifies.

use std::collections::BTreeMap;

/// Two adjacent pieces join when their shared border (4-neighbour pixel pairs) is at least this
/// multiple of the wider piece's width (twice its peak clearance). Chosen on generated buildings
/// of seeds 101–105: 0.75–0.9 gave recall 1.000 and 0.981–0.987, precision 1.000 and
/// 0.987–1.000 (12 and 30 rooms), 0.65 joined rooms with wide doors to the corridor (recall
/// 0.908 and 0.929); the quality test uses seeds 1–5.
pub const CORRIDOR_CUT: f64 = 0.8;

/// Union–find root of `x`.
fn root(parent: &[u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        x = parent[x as usize];
    }
    x
}

/// The labels `1..=rooms` of `label` (0 = none) with corridor pieces joined (see the module
/// docs); a joined piece takes the smaller label, so labels may skip numbers. `d2` holds the
/// squared distance of each pixel to the nearest solid pixel.
pub(crate) fn corridor_merged(
    w: usize,
    h: usize,
    d2: &[f64],
    mut label: Vec<u32>,
    rooms: u32,
) -> Vec<u32> {
    let n = rooms as usize + 1;
    let mut peak = vec![0.0f64; n];
    let mut border: BTreeMap<(u32, u32), usize> = BTreeMap::new();
    for i in 0..w * h {
        let a = label[i];
        if a == 0 {
            continue;
        }
        peak[a as usize] = peak[a as usize].max(d2[i]);
        let right = (i % w + 1 < w).then_some(i + 1);
        let below = (i / w + 1 < h).then_some(i + w);
        for j in [right, below].into_iter().flatten() {
            let b = label[j];
            if b != 0 && b != a {
                *border.entry((a.min(b), a.max(b))).or_default() += 1;
            }
        }
    }
    let width = |d: f64| 2.0 * (d.sqrt() - 0.5).max(0.5);
    let mut parent: Vec<u32> = (0..n as u32).collect();
    loop {
        let best = border
            .iter()
            .map(|(&(a, b), &len)| {
                let ratio = len as f64 / width(peak[a as usize].max(peak[b as usize]));
                (ratio, a, b)
            })
            .filter(|&(ratio, _, _)| ratio >= CORRIDOR_CUT)
            .max_by(|x, y| x.0.total_cmp(&y.0).then(y.1.cmp(&x.1)).then(y.2.cmp(&x.2)));
        let Some((_, a, b)) = best else { break };
        parent[b as usize] = a;
        peak[a as usize] = peak[a as usize].max(peak[b as usize]);
        let moved: Vec<((u32, u32), usize)> = border
            .iter()
            .filter(|(k, _)| k.0 == b || k.1 == b)
            .map(|(&k, &v)| (k, v))
            .collect();
        for (k, v) in moved {
            border.remove(&k);
            let other = if k.0 == b { k.1 } else { k.0 };
            if other != a {
                *border.entry((a.min(other), a.max(other))).or_default() += v;
            }
        }
    }
    for l in &mut label {
        *l = root(&parent, *l);
    }
    label
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cut_across_a_corridor_joins_and_a_door_does_not() {
        // A corridor 10 pixels wide cut in two at column 20 (border 10 = its width), and a room
        // 21 × 21 below the right piece, joined to it through a 5-pixel border.
        let (w, h) = (40, 31);
        let mut label = vec![0u32; w * h];
        let mut d2 = vec![0.0f64; w * h];
        for r in 0..h {
            for c in 0..w {
                let i = r * w + c;
                if r < 10 {
                    label[i] = if c < 20 { 1 } else { 2 };
                    let e = (r.min(9 - r) + 1) as f64;
                    d2[i] = e * e;
                } else if (19..40).contains(&c) && (r > 10 || (28..33).contains(&c)) {
                    label[i] = 3;
                    let e = ((r - 10).min(30 - r).min(c - 19).min(39 - c) + 1) as f64;
                    d2[i] = e * e;
                }
            }
        }
        let merged = corridor_merged(w, h, &d2, label, 3);
        assert_eq!(merged[5 * w + 5], merged[5 * w + 30]);
        assert_ne!(merged[5 * w + 30], merged[20 * w + 30]);
    }
}
