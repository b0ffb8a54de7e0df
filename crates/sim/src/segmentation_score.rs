//! A room segmentation scored against true rooms, as in the room-segmentation literature
//! (Bormann et al., ICRA 2016): a found room and a true room *match* when their
//! intersection-over-union of pixels is at least [`MATCH_IOU`]; recall is the share of true
//! rooms matched, precision the share of found rooms matched.
//!
//! Matching is greedy and one-to-one: pairs in decreasing IoU (ties by the true, then the found
//! label), each room used at most once. Above an IoU of 0.5 this is the optimal (Hungarian)
//! matching too: a room can overlap at most one other room by more than half their union, so
//! no pair competes with another; only exact ties at 0.5 can differ, and those go by label.
//! Label 0 is no room in either image; every pixel counts towards the unions.

use crate::error::SimError;
use crate::place_labels::LabelImage;
use std::collections::BTreeMap;

/// The least intersection-over-union of a matched pair.
pub const MATCH_IOU: f64 = 0.5;

/// How well found rooms match true rooms.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentationScore {
    /// True rooms (distinct non-zero labels of the truth).
    pub truth_rooms: usize,
    /// Found rooms (distinct non-zero labels of the segmentation).
    pub found_rooms: usize,
    /// Matched pairs `(true label, found label, IoU)`, in decreasing IoU.
    pub matches: Vec<(u32, u32, f64)>,
}

impl SegmentationScore {
    /// Matched true rooms over true rooms.
    pub fn recall(&self) -> f64 {
        self.matches.len() as f64 / self.truth_rooms as f64
    }

    /// Matched found rooms over found rooms (0 when nothing was found).
    pub fn precision(&self) -> f64 {
        if self.found_rooms == 0 {
            0.0
        } else {
            self.matches.len() as f64 / self.found_rooms as f64
        }
    }

    /// Mean IoU of the matched pairs (`None` without a match).
    pub fn mean_iou(&self) -> Option<f64> {
        (!self.matches.is_empty())
            .then(|| self.matches.iter().map(|m| m.2).sum::<f64>() / self.matches.len() as f64)
    }
}

/// Pixels per non-zero label.
fn label_sizes(labels: &[u32]) -> BTreeMap<u32, usize> {
    let mut sizes = BTreeMap::new();
    for &k in labels.iter().filter(|&&k| k != 0) {
        *sizes.entry(k).or_default() += 1;
    }
    sizes
}

/// Errors unless the true label image `truth` is `width × height` pixels, the size of the map
/// (and of the segmentation) it scores.
pub fn check_truth_size(truth: &LabelImage, width: usize, height: usize) -> Result<(), SimError> {
    if (truth.width, truth.height) != (width, height) {
        return Err(SimError::SizeMismatch {
            what: "the true label image".into(),
            width: truth.width,
            height: truth.height,
            expected_width: width,
            expected_height: height,
        });
    }
    Ok(())
}

/// Scores `found` against `truth` (see the module docs). Errors: images of different sizes, a
/// label vector that does not fill its image, or a truth without any room.
pub fn score_segmentation(
    found: &LabelImage,
    truth: &LabelImage,
) -> Result<SegmentationScore, SimError> {
    check_truth_size(truth, found.width, found.height)?;
    for (what, image) in [("true", truth), ("found", found)] {
        if image.labels.len() != image.width * image.height {
            return Err(crate::error::env_error(
                format!("the {what} label image"),
                format!(
                    "{} labels for {} × {} pixels",
                    image.labels.len(),
                    image.width,
                    image.height
                ),
            ));
        }
    }
    let (truth_sizes, found_sizes) = (label_sizes(&truth.labels), label_sizes(&found.labels));
    if truth_sizes.is_empty() {
        return Err(crate::error::env_error(
            "the true label image",
            "has no room: every pixel is 0",
        ));
    }
    let mut overlap: BTreeMap<(u32, u32), usize> = BTreeMap::new();
    for (&t, &f) in truth.labels.iter().zip(&found.labels) {
        if t != 0 && f != 0 {
            *overlap.entry((t, f)).or_default() += 1;
        }
    }
    let mut pairs: Vec<(u32, u32, f64)> = overlap
        .into_iter()
        .map(|((t, f), inter)| {
            let union = truth_sizes[&t] + found_sizes[&f] - inter;
            (t, f, inter as f64 / union as f64)
        })
        .filter(|p| p.2 >= MATCH_IOU)
        .collect();
    pairs.sort_by(|a, b| b.2.total_cmp(&a.2).then(a.0.cmp(&b.0)).then(a.1.cmp(&b.1)));
    let (mut used_t, mut used_f) = (Vec::new(), Vec::new());
    let mut matches = Vec::new();
    for (t, f, iou) in pairs {
        if !used_t.contains(&t) && !used_f.contains(&f) {
            used_t.push(t);
            used_f.push(f);
            matches.push((t, f, iou));
        }
    }
    Ok(SegmentationScore {
        truth_rooms: truth_sizes.len(),
        found_rooms: found_sizes.len(),
        matches,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(width: usize, labels: Vec<u32>) -> LabelImage {
        LabelImage {
            width,
            height: labels.len() / width,
            labels,
        }
    }

    #[test]
    fn identical_images_match_every_room() {
        let a = image(4, vec![1, 1, 2, 2, 1, 1, 2, 0, 3, 3, 3, 0]);
        let s = score_segmentation(&a, &a).unwrap();
        assert_eq!((s.truth_rooms, s.found_rooms, s.matches.len()), (3, 3, 3));
        assert_eq!(
            (s.recall(), s.precision(), s.mean_iou()),
            (1.0, 1.0, Some(1.0))
        );
    }

    #[test]
    fn a_merged_room_matches_at_most_one_true_room() {
        // Truth: rooms 1 (6 px) and 2 (2 px); found: one room over both (IoU 0.75 and 0.25).
        let truth = image(4, vec![1, 1, 1, 2, 1, 1, 1, 2]);
        let found = image(4, vec![5; 8]);
        let s = score_segmentation(&found, &truth).unwrap();
        assert_eq!(s.matches, vec![(1, 5, 0.75)]);
        assert_eq!((s.recall(), s.precision()), (0.5, 1.0));
        // Room 1 split in thirds, room 2 found: no third reaches IoU 0.5 with room 1.
        let found = image(4, vec![1, 1, 2, 3, 4, 4, 2, 3]);
        let s = score_segmentation(&found, &truth).unwrap();
        assert_eq!(s.matches, vec![(2, 3, 1.0)]);
        assert_eq!((s.recall(), s.precision()), (0.5, 0.25));
        // A half of room 1 (IoU exactly 0.5) matches.
        let found = image(4, vec![1, 1, 2, 3, 1, 2, 2, 3]);
        let s = score_segmentation(&found, &truth).unwrap();
        assert_eq!(s.matches, vec![(2, 3, 1.0), (1, 1, 0.5)]);
    }

    #[test]
    fn images_of_other_sizes_and_empty_truths_are_refused() {
        let a = image(4, vec![1; 8]);
        let b = image(2, vec![1; 8]);
        let e = score_segmentation(&a, &b).unwrap_err().to_string();
        assert!(e.contains("2 × 4") && e.contains("4 × 2"), "{e}");
        let e = score_segmentation(&a, &image(4, vec![0; 8]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("no room"), "{e}");
    }
}
