//! Two levels of evidence grid (docs/DECISIONS.md §14): the individual cases of each place and
//! its [generalised grid](crate::generalised_grid), and the three ways recognition can use the latter
//! (`learner.two_level`). Each is a rule over registered scores that ends in the one
//! recognition rule, [`NearestCase`]:
//!
//! - [`TwoLevelMode::ExtraCase`]: each place's generalised grid competes as one more case of
//!   its place, offered after every stored case (so a tie goes to the case), the places' grids
//!   in the order their places were first stored.
//! - [`TwoLevelMode::Prior`]: the places are ranked by the registered score of their
//!   generalised grids (ties to the place stored first) and only the cases of the best
//!   `prior_places` places compete.
//! - [`TwoLevelMode::GeneralisedOnly`]: only the generalised grids compete, one per place (in
//!   the order their places were first stored); the cases serve only to make them.
//! - [`TwoLevelMode::Attention`]: every case competes, each registered as
//!   [`attended_case`](crate::attended_case) (its cells weighted by its place's generalised
//!   grid's certainty); the rule is then nearest case over those scores.
//!
//! [`TwoLevelMode::Off`] is the paper's learner: nearest case over the cases' own scores.

use crate::nearest_case::NearestCase;
use crate::registration::Registration;
use serde::{Deserialize, Serialize};

/// Places whose cases compete under [`TwoLevelMode::Prior`] unless a study says otherwise
/// (`learner.prior_places`).
pub const DEFAULT_PRIOR_PLACES: usize = 2;

/// How recognition uses the places' generalised grids (`learner.two_level`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TwoLevelMode {
    /// Cases only: the paper's learner.
    #[default]
    Off,
    /// The generalised grid is one more case of its place.
    ExtraCase,
    /// The generalised grids rank the places; only the best few places' cases compete.
    Prior,
    /// Each case's cells are weighted by its place's generalised grid's certainty.
    Attention,
    /// Only the generalised grids compete (the upper level alone).
    GeneralisedOnly,
}

impl TwoLevelMode {
    /// Every mode, the paper's learner first (the order studies and benches list them in).
    pub const ALL: [TwoLevelMode; 5] = [
        TwoLevelMode::Off,
        TwoLevelMode::ExtraCase,
        TwoLevelMode::Prior,
        TwoLevelMode::Attention,
        TwoLevelMode::GeneralisedOnly,
    ];

    /// True for the paper's learner (serde's test for leaving the key out).
    pub fn is_off(&self) -> bool {
        *self == TwoLevelMode::Off
    }

    /// The mode's name in files.
    pub fn name(self) -> &'static str {
        match self {
            TwoLevelMode::Off => "off",
            TwoLevelMode::ExtraCase => "extra-case",
            TwoLevelMode::Prior => "prior",
            TwoLevelMode::Attention => "attention",
            TwoLevelMode::GeneralisedOnly => "generalised-only",
        }
    }

    /// Whether recognition registers the test grid against the stored cases (every mode but
    /// the generalised grids alone).
    pub fn registers_cases(self) -> bool {
        self != TwoLevelMode::GeneralisedOnly
    }

    /// Whether recognition registers the test grid against the generalised grids themselves.
    pub fn registers_generalised(self) -> bool {
        matches!(
            self,
            TwoLevelMode::ExtraCase | TwoLevelMode::Prior | TwoLevelMode::GeneralisedOnly
        )
    }
}

/// A stored case offered to a two-level recognition: an identifier, its place and its
/// registration against the grid being recognised (under [`TwoLevelMode::Attention`], the
/// registration of the attended case).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseOffer {
    /// Any identifier of the case (a dataset index).
    pub case: usize,
    /// Its place (any identifier).
    pub place: usize,
    /// Its registration.
    pub registration: Registration,
}

/// A place's generalised grid offered to a two-level recognition, with its registration
/// against the grid being recognised.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaceOffer {
    /// The place.
    pub place: usize,
    /// The generalised grid's registration.
    pub registration: Registration,
}

/// Which grid decided a two-level recognition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Decider {
    /// A stored case (its identifier).
    Case(usize),
    /// A place's generalised grid (the place).
    Generalised(usize),
}

/// The winner of a two-level recognition under `mode` (see the module docs), with its
/// registration: `cases` in storage order, `generalised` in the order their places were first
/// stored (ignored by [`TwoLevelMode::Off`] and [`TwoLevelMode::Attention`]; the cases are
/// ignored by [`TwoLevelMode::GeneralisedOnly`]). `None` when nothing competes. [`TwoLevelMode::Prior`] keeps at least one place.
pub fn two_level_winner(
    mode: TwoLevelMode,
    prior_places: usize,
    cases: &[CaseOffer],
    generalised: &[PlaceOffer],
) -> Option<(Decider, Registration)> {
    let mut nearest = NearestCase::default();
    let as_case = |(i, r): (usize, &Registration)| (Decider::Case(cases[i].case), *r);
    match mode {
        TwoLevelMode::Off | TwoLevelMode::Attention => {
            for (i, c) in cases.iter().enumerate() {
                nearest.offer(i, c.registration);
            }
            nearest.best().map(as_case)
        }
        TwoLevelMode::ExtraCase => {
            for (i, c) in cases.iter().enumerate() {
                nearest.offer(i, c.registration);
            }
            for (k, g) in generalised.iter().enumerate() {
                nearest.offer(cases.len() + k, g.registration);
            }
            nearest
                .best()
                .map(|(i, r)| match i.checked_sub(cases.len()) {
                    Some(k) => (Decider::Generalised(generalised[k].place), *r),
                    None => as_case((i, r)),
                })
        }
        TwoLevelMode::GeneralisedOnly => {
            for (k, g) in generalised.iter().enumerate() {
                nearest.offer(k, g.registration);
            }
            nearest
                .best()
                .map(|(k, r)| (Decider::Generalised(generalised[k].place), *r))
        }
        TwoLevelMode::Prior => {
            let mut ranked: Vec<&PlaceOffer> = generalised.iter().collect();
            // A stable sort: equal scores keep the order the places were first stored in.
            ranked.sort_by(|a, b| b.registration.score.total_cmp(&a.registration.score));
            let kept: Vec<usize> = ranked
                .iter()
                .take(prior_places.max(1))
                .map(|g| g.place)
                .collect();
            for (i, c) in cases.iter().enumerate() {
                if kept.contains(&c.place) {
                    nearest.offer(i, c.registration);
                }
            }
            nearest.best().map(as_case)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reg(score: f64) -> Registration {
        Registration {
            score,
            shift_rows: 0,
            shift_cols: 0,
            overlap_cells: 1,
        }
    }

    fn case(case: usize, place: usize, score: f64) -> CaseOffer {
        CaseOffer {
            case,
            place,
            registration: reg(score),
        }
    }

    fn place(place: usize, score: f64) -> PlaceOffer {
        PlaceOffer {
            place,
            registration: reg(score),
        }
    }

    #[test]
    fn off_and_attention_are_nearest_case() {
        let cases = [case(4, 0, 3.0), case(9, 1, 5.0), case(2, 1, 5.0)];
        let generalised = [place(1, 1.0), place(0, 99.0)];
        for mode in [TwoLevelMode::Off, TwoLevelMode::Attention] {
            let (d, r) = two_level_winner(mode, 2, &cases, &generalised).unwrap();
            assert_eq!((d, r.score), (Decider::Case(9), 5.0));
        }
        assert_eq!(two_level_winner(TwoLevelMode::Off, 2, &[], &[]), None);
    }

    #[test]
    fn generalised_only_ignores_the_cases() {
        let cases = [case(4, 0, 30.0), case(9, 1, 50.0)];
        let generalised = [place(1, 2.0), place(0, 3.0), place(2, 3.0)];
        let (d, r) =
            two_level_winner(TwoLevelMode::GeneralisedOnly, 2, &cases, &generalised).unwrap();
        assert_eq!(
            (d, r.score),
            (Decider::Generalised(0), 3.0),
            "the best generalised grid, a tie to the place stored first"
        );
        assert_eq!(
            two_level_winner(TwoLevelMode::GeneralisedOnly, 2, &cases, &[]),
            None,
            "no generalised grid, no answer"
        );
    }

    #[test]
    fn an_extra_case_wins_only_when_strictly_better() {
        let cases = [case(4, 0, 3.0), case(9, 1, 5.0)];
        let (d, _) =
            two_level_winner(TwoLevelMode::ExtraCase, 2, &cases, &[place(0, 5.0)]).unwrap();
        assert_eq!(d, Decider::Case(9), "a tie goes to the case");
        let (d, r) = two_level_winner(
            TwoLevelMode::ExtraCase,
            2,
            &cases,
            &[place(1, 5.0), place(0, 6.0)],
        )
        .unwrap();
        assert_eq!((d, r.score), (Decider::Generalised(0), 6.0));
    }

    #[test]
    fn the_prior_keeps_the_best_places_cases() {
        let cases = [
            case(1, 0, 9.0),
            case(2, 1, 5.0),
            case(3, 2, 4.0),
            case(4, 2, 6.0),
        ];
        let generalised = [place(0, 1.0), place(1, 3.0), place(2, 3.0)];
        // Places 1 and 2 rank first (equal scores in storage order); place 0's case, the best
        // case overall, is not offered.
        let (d, _) = two_level_winner(TwoLevelMode::Prior, 2, &cases, &generalised).unwrap();
        assert_eq!(d, Decider::Case(4));
        let (d, _) = two_level_winner(TwoLevelMode::Prior, 1, &cases, &generalised).unwrap();
        assert_eq!(
            d,
            Decider::Case(2),
            "the tie between places 1 and 2 goes to place 1"
        );
        let (d, _) = two_level_winner(TwoLevelMode::Prior, 0, &cases, &generalised).unwrap();
        assert_eq!(d, Decider::Case(2), "at least one place is kept");
        // Keeping every place is nearest case.
        let all = two_level_winner(TwoLevelMode::Prior, 3, &cases, &generalised);
        assert_eq!(
            all,
            two_level_winner(TwoLevelMode::Off, 3, &cases, &generalised)
        );
    }

    #[test]
    fn names_are_the_files_names() {
        for mode in [
            TwoLevelMode::Off,
            TwoLevelMode::ExtraCase,
            TwoLevelMode::Prior,
            TwoLevelMode::Attention,
        ] {
            #[derive(Serialize, Deserialize)]
            struct Table {
                two_level: TwoLevelMode,
            }
            let text = toml::to_string(&Table { two_level: mode }).unwrap();
            assert_eq!(text.trim(), format!("two_level = \"{}\"", mode.name()));
            let back: Table = toml::from_str(&text).unwrap();
            assert_eq!(back.two_level, mode);
        }
        assert!(TwoLevelMode::default().is_off());
    }
}
