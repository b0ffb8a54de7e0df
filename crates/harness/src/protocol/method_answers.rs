//! How a place-recognition method of a baselines study answers the test cases of one run of the
//! protocol ([`run_protocol_answers`](crate::protocol::run_protocol_answers)): after each training case is stored, in storage
//! order, what it says of each test case.
//!
//! A method whose score of a stored case depends on that pair alone
//! ([`PlaceRecognizer::pair_scores`]) is scored once per dataset, every ordered pair, and each
//! run replays its storage order over those scores: after `k` stored cases the answer is the
//! first highest score among them, which is what the method's `recognize` answers (the trait's
//! contract; tested against storing and recognising for every such method). The other methods
//! (ELDEN-style means, Scan Context with its ring-key prefilter) are run as a learner is: a
//! fresh recogniser per run, the cases stored one by one, the test cases recognised after each.

use crate::error::{HarnessError, Result};
use crate::protocol::learning_curve::{Answer, TestAnswers};
use crate::simulate::dataset::Dataset;
use crate::simulate::sensed_dataset::SensedDataset;
use placelearn_learner::baselines::PairScore;
use placelearn_learner::{PlaceRecognizer, RecognizerSpec, RegistrationWindow};
use rayon::prelude::*;
use std::sync::Arc;

/// How the answers of a run are found.
#[derive(Debug)]
enum Scoring {
    /// `scores[t][s]`: case `t` against stored case `s`, every ordered pair of the dataset.
    Pairs(Vec<Vec<PairScore>>),
    /// A fresh recogniser per run.
    Incremental,
}

/// One method on one dataset, ready to answer any run.
#[derive(Debug)]
pub struct MethodAnswers {
    spec: RecognizerSpec,
    window: RegistrationWindow,
    cases: Arc<SensedDataset>,
    scoring: Scoring,
}

/// A learner's error as a harness error, naming the method.
fn method_error(spec: &RecognizerSpec, e: impl std::fmt::Display) -> HarnessError {
    HarnessError::Method {
        method: spec.kind().to_string(),
        message: e.to_string(),
    }
}

impl MethodAnswers {
    /// Prepares `spec` (with registration window `window`) on `cases`: scores every ordered pair
    /// when the method allows it, in parallel.
    ///
    /// Errors when the method's parameters are invalid or a case is unusable for it.
    pub fn new(
        spec: &RecognizerSpec,
        window: RegistrationWindow,
        cases: Arc<SensedDataset>,
    ) -> Result<Self> {
        let all = Self::incremental(spec, window, cases)?;
        let library = all.library(0..all.cases.cases.len())?;
        let scoring = match library.pair_scores(&all.cases.cases[0].case) {
            None => Scoring::Incremental,
            Some(_) => Scoring::Pairs(
                all.cases
                    .cases
                    .par_iter()
                    .map(|c| {
                        library
                            .pair_scores(&c.case)
                            .expect("a method with pair scores has them for every case")
                            .map_err(|e| method_error(spec, e))
                    })
                    .collect::<Result<Vec<_>>>()?,
            ),
        };
        Ok(Self { scoring, ..all })
    }

    /// Prepares `spec` to answer every run by storing and recognising (no pair scores), even
    /// when the method has them: the reference the pair replay is tested against.
    pub fn incremental(
        spec: &RecognizerSpec,
        window: RegistrationWindow,
        cases: Arc<SensedDataset>,
    ) -> Result<Self> {
        spec.build(window).map_err(|e| method_error(spec, e))?;
        if cases.cases.is_empty() {
            return Err(method_error(spec, "the dataset has no cases"));
        }
        Ok(Self {
            spec: *spec,
            window,
            cases,
            scoring: Scoring::Incremental,
        })
    }

    /// Whether runs replay pair scores (otherwise each run stores and recognises).
    pub fn replays_pairs(&self) -> bool {
        matches!(self.scoring, Scoring::Pairs(_))
    }

    /// Checks that `dataset` (the grid dataset a run's partitions index) holds these cases, in
    /// this order: the same places and case positions.
    pub fn check_aligned(&self, dataset: &Dataset) -> Result<()> {
        let same = dataset.places == self.cases.places
            && dataset.grids.len() == self.cases.cases.len()
            && dataset
                .grids
                .iter()
                .zip(&self.cases.cases)
                .all(|(g, c)| g.place == c.place && g.position == c.case.position());
        match same {
            true => Ok(()),
            false => Err(method_error(
                &self.spec,
                "the sensed dataset differs from the grid dataset it is paired with",
            )),
        }
    }

    /// A recogniser with the cases `stored` stored, in that order.
    fn library(&self, stored: impl IntoIterator<Item = usize>) -> Result<Box<dyn PlaceRecognizer>> {
        let mut library = self
            .spec
            .build(self.window)
            .map_err(|e| method_error(&self.spec, e))?;
        for j in stored {
            self.store(library.as_mut(), j)?;
        }
        Ok(library)
    }

    fn store(&self, library: &mut dyn PlaceRecognizer, j: usize) -> Result<()> {
        let case = &self.cases.cases[j];
        library
            .store(&self.cases.places[case.place], &case.case)
            .map_err(|e| method_error(&self.spec, e))
    }

    /// What the method answers about each case of `test` after each case of `train` is stored,
    /// in that order.
    pub fn answers(&self, test: &[usize], train: &[usize]) -> Result<Vec<TestAnswers>> {
        match &self.scoring {
            Scoring::Pairs(scores) => Ok(test
                .iter()
                .map(|&t| self.replay(&scores[t], t, train))
                .collect()),
            Scoring::Incremental => self.store_and_recognize(test, train),
        }
    }

    /// The first highest score among the stored cases so far (`NaN` never wins), after each
    /// stored case; and the same among the test case's own place's stored cases.
    fn replay(&self, scores: &[PairScore], t: usize, train: &[usize]) -> TestAnswers {
        let truth = self.cases.cases[t].place;
        let mut best: Option<usize> = None;
        let mut own: Option<usize> = None;
        let better = |j: usize, than: Option<usize>| {
            !scores[j].score.is_nan() && than.is_none_or(|b| scores[j].score > scores[b].score)
        };
        let mut answers = Vec::with_capacity(train.len());
        let mut true_place = Vec::with_capacity(train.len());
        for &j in train {
            if better(j, best) {
                best = Some(j);
            }
            if self.cases.cases[j].place == truth && better(j, own) {
                own = Some(j);
            }
            answers.push(Answer {
                place: best.map(|b| self.cases.cases[b].place),
                position: best.and_then(|b| scores[b].estimated_position),
            });
            true_place.push(own.and_then(|o| scores[o].estimated_position));
        }
        TestAnswers {
            answers,
            true_place,
            heading_error: Vec::new(),
            margin: Vec::new(),
        }
    }

    /// A fresh recogniser, the training cases stored one by one, every test case recognised
    /// after each.
    fn store_and_recognize(&self, test: &[usize], train: &[usize]) -> Result<Vec<TestAnswers>> {
        let mut library = self.library([])?;
        let mut answered: Vec<TestAnswers> = vec![TestAnswers::default(); test.len()];
        for &j in train {
            self.store(library.as_mut(), j)?;
            for (&t, out) in test.iter().zip(answered.iter_mut()) {
                let guess = library
                    .recognize(&self.cases.cases[t].case)
                    .map_err(|e| method_error(&self.spec, e))?;
                out.answers.push(Answer {
                    place: self.cases.places.iter().position(|p| *p == guess.place),
                    position: guess.estimated_position,
                });
            }
        }
        Ok(answered)
    }
}
