//! Summaries of repeated wall-time measurements, shared by the benches' timing helpers.

use std::time::Duration;

/// The median of `times` (the upper middle one of an even count); zero when empty.
pub fn median_duration(times: &[Duration]) -> Duration {
    let mut sorted = times.to_vec();
    sorted.sort();
    sorted.get(sorted.len() / 2).copied().unwrap_or_default()
}

/// The mean of `times`; zero when empty.
pub fn mean_duration(times: &[Duration]) -> Duration {
    if times.is_empty() {
        return Duration::ZERO;
    }
    times.iter().sum::<Duration>() / times.len() as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_and_mean_of_durations() {
        let ms = |v: u64| Duration::from_millis(v);
        assert_eq!(median_duration(&[ms(5), ms(1), ms(3)]), ms(3));
        assert_eq!(median_duration(&[ms(4), ms(1), ms(3), ms(2)]), ms(3));
        assert_eq!(median_duration(&[]), Duration::ZERO);
        assert_eq!(mean_duration(&[ms(1), ms(2), ms(6)]), ms(3));
        assert_eq!(mean_duration(&[]), Duration::ZERO);
    }
}
