//! Where the learner puts its places with no map but its odometry: each stop dead-reckoned
//! from the tour's start by summing the odometry that reached it, and each learned place at the
//! mean of its stops. It drifts as the odometry does; it uses nothing the robot does not know
//! (the start and the measured displacements), unlike the drawings over the floor plan, which
//! use the true positions.

/// The dead-reckoned position of each learned place, metres (east, north): stop `i` stands at
/// `start` plus the sum of `odometry[1..=i]` (each the measured displacement from the previous
/// stop; the first stop's is not used), and place `p` at the mean over the stops stored under
/// it (`places[i]` is stop `i`'s place). One entry per place id up to the largest in `places`,
/// `None` for an id with no stop.
pub fn dead_reckoned_places(
    start: (f64, f64),
    places: &[usize],
    odometry: &[(f64, f64)],
) -> Vec<Option<(f64, f64)>> {
    let n = places.iter().map(|&p| p + 1).max().unwrap_or(0);
    let mut sums = vec![(0.0, 0.0, 0usize); n];
    let mut at = start;
    for (i, &place) in places.iter().enumerate() {
        if i > 0
            && let Some(&(dx, dy)) = odometry.get(i)
        {
            at = (at.0 + dx, at.1 + dy);
        }
        let s = &mut sums[place];
        *s = (s.0 + at.0, s.1 + at.1, s.2 + 1);
    }
    sums.into_iter()
        .map(|(x, y, k)| (k > 0).then(|| (x / k as f64, y / k as f64)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stops_are_summed_from_the_start_and_places_averaged() {
        // Stops at (1, 1), (3, 1), (3, 4), (1, 1): places 0, 1, 2, 0. Place 3 has no stop.
        let odometry = [(9.0, 9.0), (2.0, 0.0), (0.0, 3.0), (-2.0, -3.0)];
        let p = dead_reckoned_places((1.0, 1.0), &[0, 1, 2, 0], &odometry);
        assert_eq!(
            p,
            vec![Some((1.0, 1.0)), Some((3.0, 1.0)), Some((3.0, 4.0))]
        );
        let p = dead_reckoned_places(
            (0.0, 0.0),
            &[0, 0, 3],
            &[(0.0, 0.0), (1.0, 0.0), (1.0, 0.0)],
        );
        assert_eq!(p, vec![Some((0.5, 0.0)), None, None, Some((2.0, 0.0))]);
        assert!(dead_reckoned_places((0.0, 0.0), &[], &[]).is_empty());
    }
}
