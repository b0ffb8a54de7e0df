//! `placelearn recognize --method KIND --train-readings TRAIN.csv --readings TEST.csv`: any
//! place-recognition method of the baseline study (issue 16) on recorded readings, learned in
//! memory from labelled recorded cases (only the evidence-grid library has a library file).

use anyhow::{Context, Result, anyhow, bail};
use placelearn_harness::files::readings_csv::{RecordedCase, read_readings};
use placelearn_harness::{
    experiment::method_of_kind, settings::SimulationSettings, simulate::recorded_sensed_case,
};
use placelearn_learner::{PlaceRecognizer, SensedCase};
use std::path::Path;

/// A recorded case as a case of the methods, its errors naming the file and line.
fn sensed(csv: &Path, settings: &SimulationSettings, case: &RecordedCase) -> Result<SensedCase> {
    recorded_sensed_case(settings, case)
        .with_context(|| format!("{}:{}: case_id {}", csv.display(), case.line, case.case_id))
}

/// Learns method `kind` (default parameters) from the labelled cases of `train`, then recognises
/// every case of `test`, printing one line each and, when the cases are labelled, the count
/// recognised.
pub fn run(kind: &str, train: &Path, test: &Path, settings: &SimulationSettings) -> Result<()> {
    let spec = method_of_kind(kind).map_err(|e| anyhow!("--method: {e}"))?;
    let mut method: Box<dyn PlaceRecognizer> = spec.build(settings.window())?;
    for case in read_readings(train, settings.robot(), settings.sonar())? {
        let Some(place) = &case.place else {
            bail!(
                "{}:{}: case_id {} has no place label; training needs the place column",
                train.display(),
                case.line,
                case.case_id
            );
        };
        method
            .store(place, &sensed(train, settings, &case)?)
            .with_context(|| format!("{}: case_id {}", train.display(), case.case_id))?;
    }
    let (mut right, mut labelled) = (0, 0);
    for case in read_readings(test, settings.robot(), settings.sonar())? {
        let guess = method
            .recognize(&sensed(test, settings, &case)?)
            .with_context(|| format!("{}: case_id {}", test.display(), case.case_id))?;
        let position = guess.estimated_position.map_or(String::new(), |p| {
            format!("  position ({:.3}, {:.3}) m", p.x, p.y)
        });
        let truth = match &case.place {
            Some(p) => {
                labelled += 1;
                right += usize::from(*p == guess.place);
                format!("  truth {p}")
            }
            None => String::new(),
        };
        println!(
            "case_id {}  place {}  score {:.3}{position}{truth}",
            case.case_id, guess.place, guess.score
        );
    }
    println!(
        "method {}: {} cases stored",
        method.label(),
        method.stored_cases()
    );
    if labelled > 0 {
        println!("recognised {right} of {labelled} labelled cases");
    }
    Ok(())
}
