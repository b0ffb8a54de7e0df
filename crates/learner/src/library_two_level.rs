//! A [`PlaceLibrary`] with two levels (docs/DECISIONS.md §14, issue 25 part 5): each place's
//! generalised grid built from its cases, and recognition that uses it by a [`TwoLevelMode`]
//! through [`two_level_winner`], the rule the studies use.

use crate::error::LearnerError;
use crate::generalised_grid::{FramedCase, attended_case, generalised_grid};
use crate::library::{GeneralisedPlace, PlaceLibrary, Recognition};
use crate::metric::Metric;
use crate::ternary::DEFAULT_TAU;
use crate::two_level::{CaseOffer, Decider, PlaceOffer, TwoLevelMode, two_level_winner};
use placelearn_grid::EvidenceGrid;

/// A case by index and its shift `(rows, cols)` into its place's frame.
type FramedIndex = (usize, (i32, i32));

/// A two-level recognition: the recognition and which level decided it.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoLevelRecognition {
    /// The recognised place, with the position estimate of the deciding grid (a generalised
    /// grid stands at its frame case's position).
    pub recognition: Recognition,
    /// A case (its index) or a place's generalised grid (the place's index among
    /// [`PlaceLibrary::generalised`]).
    pub decider: Decider,
}

impl PlaceLibrary {
    /// The places' generalised grids, in the order the places were first stored; empty when
    /// the library holds cases only.
    pub fn generalised(&self) -> &[GeneralisedPlace] {
        &self.generalised
    }

    /// Whether the library holds each place's generalised grid as well as its cases.
    pub fn has_two_levels(&self) -> bool {
        !self.generalised.is_empty()
    }

    /// The cases of each place, by index, places in the order first stored.
    fn cases_by_place(&self) -> Vec<(String, Vec<usize>)> {
        self.place_names()
            .into_iter()
            .map(|name| {
                let cases = (0..self.len())
                    .filter(|&i| self.cases()[i].place == name)
                    .collect();
                (name.to_string(), cases)
            })
            .collect()
    }

    /// Each case of a place placed in the place's frame (its first case) by its registration
    /// against it, the case as the short-term grid.
    fn framed(&self, cases: &[usize]) -> Result<Vec<FramedIndex>, LearnerError> {
        let frame = &self.prepared()[cases[0]];
        cases
            .iter()
            .map(|&i| {
                if i == cases[0] {
                    return Ok((i, (0, 0)));
                }
                let r = self
                    .metric()
                    .register(&self.prepared()[i], frame, self.window())?;
                Ok((i, (r.shift_rows, r.shift_cols)))
            })
            .collect()
    }

    /// Builds every place's generalised grid from its stored cases (replacing any): the
    /// library then has two levels.
    pub fn build_generalised(&mut self) -> Result<(), LearnerError> {
        if self.is_empty() {
            return Err(LearnerError::EmptyLibrary);
        }
        let mut built = Vec::new();
        for (place, cases) in self.cases_by_place() {
            let framed = self.framed(&cases)?;
            let framed: Vec<FramedCase<'_>> = framed
                .iter()
                .map(|&(i, shift)| FramedCase::new(&self.cases()[i].grid, shift))
                .collect();
            built.push(GeneralisedPlace {
                place,
                grid: generalised_grid(&framed)?,
            });
        }
        self.generalised = built;
        Ok(())
    }

    /// Sets the generalised grids read from a file (checked against the cases: one per place,
    /// in the order first stored, of the cases' geometry).
    pub(crate) fn set_generalised(
        &mut self,
        generalised: Vec<GeneralisedPlace>,
    ) -> Result<(), String> {
        let names = self.place_names();
        if generalised.len() != names.len() {
            return Err(format!(
                "{} generalised grids for {} places",
                generalised.len(),
                names.len()
            ));
        }
        for (g, name) in generalised.iter().zip(&names) {
            if g.place != *name {
                return Err(format!(
                    "generalised grid of {:?} where the places' order has {name:?}",
                    g.place
                ));
            }
            if Some(*g.grid.geometry()) != self.geometry() {
                return Err(format!(
                    "generalised grid of {:?}: geometry differs from the cases'",
                    g.place
                ));
            }
        }
        self.generalised = generalised;
        Ok(())
    }

    /// Recognises `grid` using the generalised grids by `mode` (`prior_places` for
    /// [`TwoLevelMode::Prior`]; attention weights by the ternary certainty at the metric's
    /// `tau`, or the default `tau` under Moravec/Blackwell), the rule of the studies
    /// ([`two_level_winner`]). [`TwoLevelMode::Off`] is [`recognize`](Self::recognize).
    ///
    /// Errors when the library has no generalised grids
    /// ([`LearnerError::NoGeneralisedGrids`]), is empty, or the geometry differs.
    pub fn recognize_two_level(
        &self,
        grid: &EvidenceGrid,
        mode: TwoLevelMode,
        prior_places: usize,
    ) -> Result<TwoLevelRecognition, LearnerError> {
        if self.is_empty() {
            return Err(LearnerError::EmptyLibrary);
        }
        if !mode.is_off() && !self.has_two_levels() {
            return Err(LearnerError::NoGeneralisedGrids);
        }
        let (metric, window) = (self.metric(), self.window());
        let short = metric.prepare(grid);
        let by_place = self.cases_by_place();
        let mut offers = Vec::with_capacity(self.len());
        let places_to_register = if mode.registers_cases() {
            &by_place[..]
        } else {
            &[]
        };
        for (p, (_, cases)) in places_to_register.iter().enumerate() {
            let framed = match mode {
                TwoLevelMode::Attention => self.framed(cases)?,
                _ => cases.iter().map(|&i| (i, (0, 0))).collect(),
            };
            for (i, shift) in framed {
                let registration = match mode {
                    TwoLevelMode::Attention => {
                        let tau = match metric {
                            Metric::Ternary { tau } => tau,
                            _ => DEFAULT_TAU,
                        };
                        let case = FramedCase::new(&self.cases()[i].grid, shift);
                        let attended = attended_case(&case, &self.generalised[p].grid, tau)?;
                        metric.register(&short, &metric.prepare(&attended), window)?
                    }
                    _ => metric.register(&short, &self.prepared()[i], window)?,
                };
                offers.push(CaseOffer {
                    case: i,
                    place: p,
                    registration,
                });
            }
        }
        // The winner rule takes the cases in storage order.
        offers.sort_by_key(|o| o.case);
        let generalised = match mode.registers_generalised() {
            true => self
                .generalised
                .iter()
                .enumerate()
                .map(|(p, g)| {
                    let stored = metric.prepare(&g.grid);
                    Ok(PlaceOffer {
                        place: p,
                        registration: metric.register(&short, &stored, window)?,
                    })
                })
                .collect::<Result<Vec<_>, LearnerError>>()?,
            false => Vec::new(),
        };
        let (decider, registration) = two_level_winner(mode, prior_places, &offers, &generalised)
            .ok_or(LearnerError::EmptyLibrary)?;
        let recognition = match decider {
            Decider::Case(i) => self.recognition(i, registration),
            Decider::Generalised(p) => self.recognition(by_place[p].1[0], registration),
        };
        Ok(TwoLevelRecognition {
            recognition,
            decider,
        })
    }
}
