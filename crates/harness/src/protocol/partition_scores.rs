//! How well a learned partition of stops into places matches the true one: purity and the
//! adjusted Rand index (Hubert & Arabie 1985), and the majority mapping of learned places to
//! true places.

use std::collections::BTreeMap;

/// The contingency table of two labelings of the same items: counts per (learned, true) pair.
fn contingency(learned: &[usize], truth: &[usize]) -> BTreeMap<(usize, usize), u64> {
    assert_eq!(learned.len(), truth.len(), "labelings of different lengths");
    let mut t = BTreeMap::new();
    for (&a, &b) in learned.iter().zip(truth) {
        *t.entry((a, b)).or_insert(0) += 1;
    }
    t
}

/// Number of pairs among `n`.
fn pairs(n: u64) -> f64 {
    (n * n.saturating_sub(1)) as f64 / 2.0
}

/// Purity: the fraction of items whose learned place's majority true place is their own.
/// 1 for an empty labeling.
pub fn purity(learned: &[usize], truth: &[usize]) -> f64 {
    if learned.is_empty() {
        return 1.0;
    }
    let mut best: BTreeMap<usize, u64> = BTreeMap::new();
    for ((a, _), n) in contingency(learned, truth) {
        let b = best.entry(a).or_insert(0);
        *b = (*b).max(n);
    }
    best.values().sum::<u64>() as f64 / learned.len() as f64
}

/// The adjusted Rand index of two labelings: `(index − expected) / (max − expected)` with
/// `index = Σ C(n_ij, 2)`, `expected = Σ C(a_i, 2) · Σ C(b_j, 2) / C(n, 2)` and
/// `max = (Σ C(a_i, 2) + Σ C(b_j, 2)) / 2`. When `max = expected` (both labelings put every
/// item alone, or both put all in one group) it is 1.
pub fn adjusted_rand_index(learned: &[usize], truth: &[usize]) -> f64 {
    let table = contingency(learned, truth);
    let mut rows: BTreeMap<usize, u64> = BTreeMap::new();
    let mut cols: BTreeMap<usize, u64> = BTreeMap::new();
    let mut index = 0.0;
    for (&(a, b), &n) in &table {
        *rows.entry(a).or_insert(0) += n;
        *cols.entry(b).or_insert(0) += n;
        index += pairs(n);
    }
    let sum_a: f64 = rows.values().map(|&n| pairs(n)).sum();
    let sum_b: f64 = cols.values().map(|&n| pairs(n)).sum();
    let total = pairs(learned.len() as u64);
    let expected = if total > 0.0 {
        sum_a * sum_b / total
    } else {
        0.0
    };
    let max = (sum_a + sum_b) / 2.0;
    if max == expected {
        return 1.0;
    }
    (index - expected) / (max - expected)
}

/// For each learned place `0..places`, the true place most of its items have (ties to the
/// smaller true place); `None` for a learned place without items.
pub fn majority_places(learned: &[usize], truth: &[usize], places: usize) -> Vec<Option<usize>> {
    let mut best: Vec<Option<(u64, usize)>> = vec![None; places];
    for ((a, b), n) in contingency(learned, truth) {
        // Ascending true places: a strictly larger count replaces, a tie keeps the smaller.
        if best[a].is_none_or(|(m, _)| n > m) {
            best[a] = Some((n, b));
        }
    }
    best.into_iter().map(|x| x.map(|(_, b)| b)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_partitions_score_one_whatever_the_labels() {
        let t = [0, 0, 1, 1, 2, 2, 0];
        let relabelled = [5, 5, 3, 3, 9, 9, 5];
        assert_eq!(adjusted_rand_index(&relabelled, &t), 1.0);
        assert_eq!(purity(&relabelled, &t), 1.0);
    }

    #[test]
    fn a_known_small_example() {
        // scikit-learn: adjusted_rand_score([0, 0, 1, 1], [0, 0, 1, 2]) = 4/7.
        let ari = adjusted_rand_index(&[0, 0, 1, 2], &[0, 0, 1, 1]);
        assert!((ari - 4.0 / 7.0).abs() < 1e-12, "{ari}");
        // Symmetric.
        assert_eq!(ari, adjusted_rand_index(&[0, 0, 1, 1], &[0, 0, 1, 2]));
        // A partition against its opposite: [0, 0, 1, 1] vs [0, 1, 0, 1] is −1/2.
        let opposite = adjusted_rand_index(&[0, 0, 1, 1], &[0, 1, 0, 1]);
        assert!((opposite + 0.5).abs() < 1e-12, "{opposite}");
        // One learned place for two true ones: purity 1/2 (4 items, 2 of the majority).
        assert_eq!(purity(&[0, 0, 0, 0], &[0, 0, 1, 1]), 0.5);
        assert_eq!(purity(&[0, 1, 2, 3], &[0, 0, 1, 1]), 1.0);
    }

    #[test]
    fn majority_mapping_breaks_ties_to_the_smaller_place() {
        let m = majority_places(&[0, 0, 0, 1, 1], &[2, 1, 1, 3, 0], 3);
        assert_eq!(m, vec![Some(1), Some(0), None]);
    }
}
