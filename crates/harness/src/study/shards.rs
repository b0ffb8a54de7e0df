//! A study split into shards for machines that run one process each (a Slurm job array, GNU
//! parallel): shard `I/N` computes a deterministic slice of the study's units (one dataset of one
//! condition each) into its own part file; [`merge_parts`] combines the `N` parts into the CSV an
//! unsharded run writes, byte for byte. Parts carry the study's fingerprint, so a part of an
//! edited experiment file, of the other scale, or of another split is refused.

use crate::error::{HarnessError, Result};
use crate::experiment::file::Experiment;
use crate::files::atomic::write_atomic;
use crate::progress::Progress;
use crate::protocol::rows::{CurveRow, StudyTable};
use crate::study::cache_keys::hex;
use crate::study::results::StudyResults;
use crate::study::runner::{
    RunOptions, StudyRunner, condition_fingerprints, partial_dir, read_saved_rows, remove_partial,
    with_pooled_rows,
};
use crate::study::units::{Unit, study_units, units_table};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::time::{Duration, Instant};

/// Shard `index` of `count` (1-based, as typed: `--shard 2/3`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which shard, 1 ..= `count`.
    pub index: usize,
    /// How many shards the study is split into.
    pub count: usize,
}

impl FromStr for Shard {
    type Err = String;

    /// Parses `I/N` with 1 ≤ I ≤ N.
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("{s:?}: expected I/N, e.g. 2/3 (shard 2 of 3)"))?;
        let number = |t: &str, what: &str| {
            t.trim()
                .parse::<usize>()
                .map_err(|_| format!("{s:?}: {what} {t:?} is not a whole number"))
        };
        let (index, count) = (number(i, "shard")?, number(n, "count")?);
        if count == 0 {
            return Err(format!("{s:?}: the number of shards must be at least 1"));
        }
        if index == 0 || index > count {
            return Err(format!(
                "{s:?}: the shard must be 1 to {count} (I/N with 1 ≤ I ≤ N)"
            ));
        }
        Ok(Shard { index, count })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// This shard's slice of `units`: the `index`-th of `count` contiguous blocks of (nearly)
    /// equal length. Empty when there are more shards than units.
    pub fn slice<'a>(&self, units: &'a [Unit]) -> &'a [Unit] {
        let n = units.len();
        let (from, to) = (
            (self.index - 1) * n / self.count,
            self.index * n / self.count,
        );
        &units[from..to]
    }

    /// The part's file stem: `<study>.part-I-of-N`.
    fn stem(&self, study: &str) -> String {
        format!("{study}.part-{}-of-{}", self.index, self.count)
    }
}

/// The two files of a part: its rows (`<study>.part-I-of-N.csv`, the study CSV's format with the
/// per-dataset rows only) and its manifest (`….toml`).
pub fn part_files(dir: &Path, study: &str, shard: Shard) -> (PathBuf, PathBuf) {
    let stem = shard.stem(study);
    (
        dir.join(format!("{stem}.csv")),
        dir.join(format!("{stem}.toml")),
    )
}

/// What a part holds and what it was computed from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PartManifest {
    study: String,
    shard: usize,
    of: usize,
    /// [`study_fingerprint`] of the experiment as loaded (file, scale, code version).
    fingerprint: String,
    /// SHA-256 of the part's CSV, so a damaged or swapped CSV is refused.
    csv_sha256: String,
    units: Vec<Unit>,
}

/// One hash over every condition's fingerprint and the experiment's units: parts agree on it
/// exactly when they were computed from the same study at the same scale by the same code.
pub fn study_fingerprint(exp: &Experiment) -> Result<String> {
    Ok(fingerprint_over(exp, &condition_fingerprints(exp)?))
}

/// [`study_fingerprint`] from the conditions' fingerprints, already computed.
fn fingerprint_over(exp: &Experiment, condition_fingerprints: &[String]) -> String {
    let mut h = Sha256::new();
    for f in condition_fingerprints {
        h.update(f.as_bytes());
        h.update(b"\n");
    }
    for u in study_units(exp) {
        h.update(format!("{}:{}\n", u.condition, u.dataset).as_bytes());
    }
    hex(&h.finalize()[..8])
}

/// How a shard went.
#[derive(Debug, Clone)]
pub struct ShardOutcome {
    /// The part's CSV and manifest.
    pub files: (PathBuf, PathBuf),
    /// Units computed (or resumed) by this shard.
    pub units: usize,
    /// Units taken from an interrupted earlier run of this shard.
    pub resumed: usize,
    /// Wall time.
    pub elapsed: Duration,
}

impl StudyRunner {
    /// Computes shard `shard` of a study into its part files in `out_dir`. Each finished unit
    /// is saved under `<out_dir>/.partial/<study>.part-I-of-N/` at once, so an interrupted shard
    /// resumes (unless `options.force`). Returns `Ok(None)` when stopped by `options.stop_after`.
    pub fn run_shard(
        &mut self,
        exp: &Experiment,
        shard: Shard,
        out_dir: &Path,
        options: RunOptions,
        progress: &dyn Progress,
    ) -> Result<Option<ShardOutcome>> {
        let start = Instant::now();
        self.check_places(exp)?;
        let units = study_units(exp);
        let mine = shard.slice(&units);
        let fingerprints = condition_fingerprints(exp)?;
        let partial = partial_dir(out_dir, &shard.stem(exp.name()));
        if options.force && partial.exists() {
            std::fs::remove_dir_all(&partial).map_err(|e| HarnessError::io(&partial, e))?;
        }
        progress.begin(
            &format!("{} shard {shard} ({} units)", exp.name(), mine.len()),
            mine.len() as u64,
        );
        let (mut rows, mut resumed, mut computed) = (Vec::new(), 0, 0);
        for u in mine {
            let c = &exp.conditions[u.condition];
            let file = partial.join(format!(
                "{:03}-{}-{}.csv",
                u.condition, u.dataset, fingerprints[u.condition]
            ));
            let unit_rows = if file.exists() {
                resumed += 1;
                read_saved_rows(&file)?
            } else {
                if options.stop_after == Some(computed) {
                    progress.end();
                    return Ok(None);
                }
                let r = self.dataset_rows(exp, c, u.dataset)?;
                let one = units_table(exp, &[(*u, r.clone())]);
                write_atomic(&file, one.to_csv().as_bytes())?;
                computed += 1;
                r
            };
            rows.push((*u, unit_rows));
            progress.advance(1);
        }
        progress.end();
        let csv = units_table(exp, &rows).to_csv();
        let manifest = PartManifest {
            study: exp.name().to_string(),
            shard: shard.index,
            of: shard.count,
            fingerprint: fingerprint_over(exp, &fingerprints),
            csv_sha256: hex(&Sha256::digest(csv.as_bytes())),
            units: mine.to_vec(),
        };
        let files = part_files(out_dir, exp.name(), shard);
        write_atomic(&files.0, csv.as_bytes())?;
        let text = toml::to_string(&manifest).expect("a manifest serialises");
        write_atomic(&files.1, text.as_bytes())?;
        if partial.exists() {
            remove_partial(&partial)?;
        }
        Ok(Some(ShardOutcome {
            files,
            units: mine.len(),
            resumed,
            elapsed: start.elapsed(),
        }))
    }
}

/// Reads and checks part `shard` of the study in `dir`: present, of this study and split, with
/// the study's fingerprint, its CSV unchanged and holding the rows of exactly its units.
fn read_part(
    exp: &Experiment,
    dir: &Path,
    shard: Shard,
    fingerprint: &str,
) -> Result<Vec<(Unit, Vec<CurveRow>)>> {
    let (csv_path, manifest_path) = part_files(dir, exp.name(), shard);
    if !manifest_path.exists() {
        return Err(HarnessError::config(
            &manifest_path,
            format!(
                "shard {shard} is missing (run `placelearn run {} --shard {shard}` into {})",
                exp.path.display(),
                dir.display()
            ),
        ));
    }
    let manifest: PartManifest = crate::files::toml_file::load_toml(&manifest_path)?;
    let refuse = |message: String| HarnessError::config(&manifest_path, message);
    if manifest.study != exp.name() || manifest.shard != shard.index || manifest.of != shard.count {
        return Err(refuse(format!(
            "names study {:?} shard {}/{}, expected {:?} shard {shard}",
            manifest.study,
            manifest.shard,
            manifest.of,
            exp.name()
        )));
    }
    if manifest.fingerprint != fingerprint {
        return Err(refuse(format!(
            "fingerprint {} differs from {}'s {fingerprint}: the part was computed from another version of the experiment file, at the other scale (--quick) or by another version of placelearn; rerun shard {shard}",
            manifest.fingerprint,
            exp.path.display()
        )));
    }
    let expected = shard.slice(&study_units(exp)).to_vec();
    if manifest.units != expected {
        return Err(refuse(format!(
            "lists {} units, not the {} of shard {shard}",
            manifest.units.len(),
            expected.len()
        )));
    }
    let text = std::fs::read_to_string(&csv_path).map_err(|e| HarnessError::io(&csv_path, e))?;
    if hex(&Sha256::digest(text.as_bytes())) != manifest.csv_sha256 {
        return Err(HarnessError::config(
            &csv_path,
            format!(
                "its content differs from what {} recorded (the file was changed or replaced); rerun shard {shard}",
                manifest_path.display()
            ),
        ));
    }
    let table = StudyTable::parse(&csv_path, &text)?;
    let mut units = Vec::with_capacity(expected.len());
    for u in expected {
        let values = &exp.conditions[u.condition].values;
        let rows: Vec<CurveRow> = table
            .conditions
            .iter()
            .filter(|c| c.values.iter().eq(values.iter().map(|(_, v)| v)))
            .flat_map(|c| c.rows.iter())
            .filter(|r| r.dataset == Some(u.dataset))
            .cloned()
            .collect();
        if rows.is_empty() {
            return Err(HarnessError::config(
                &csv_path,
                format!(
                    "has no rows of dataset {} of condition [{}]",
                    u.dataset,
                    exp.conditions[u.condition].label()
                ),
            ));
        }
        units.push((u, rows));
    }
    Ok(units)
}

/// Merges the `count` parts of a study in `dir` into the study's results: the per-dataset rows
/// of every condition in dataset order, then the pooled rows, exactly as an unsharded run
/// computes them. Refuses a missing part, naming it, and parts whose fingerprints differ.
pub fn merge_parts(exp: &Experiment, dir: &Path, count: usize) -> Result<StudyResults> {
    let fingerprint = study_fingerprint(exp)?;
    let mut per_condition: Vec<Vec<(usize, Vec<CurveRow>)>> =
        vec![Vec::new(); exp.conditions.len()];
    for index in 1..=count {
        for (u, rows) in read_part(exp, dir, Shard { index, count }, &fingerprint)? {
            per_condition[u.condition].push((u.dataset, rows));
        }
    }
    let conditions = exp
        .conditions
        .iter()
        .zip(per_condition)
        .map(|(c, mut by_dataset)| {
            by_dataset.sort_by_key(|(d, _)| *d);
            let rows = by_dataset.into_iter().flat_map(|(_, r)| r).collect();
            (c.clone(), with_pooled_rows(rows))
        })
        .collect();
    Ok(StudyResults {
        name: exp.name().to_string(),
        keys: exp.sweep_keys(),
        seed: exp.file.seed,
        conditions,
    })
}

/// The number of shards the parts in `dir` were split into, read from the first manifest of the
/// study found there (`<study>.part-I-of-N.toml`). Several splits at once are refused.
pub fn part_count(exp: &Experiment, dir: &Path) -> Result<usize> {
    let prefix = format!("{}.part-", exp.name());
    let mut counts: Vec<usize> = std::fs::read_dir(dir)
        .map_err(|e| HarnessError::io(dir, e))?
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let rest = name.strip_prefix(&prefix)?.strip_suffix(".toml")?;
            rest.split_once("-of-")?.1.parse::<usize>().ok()
        })
        .collect();
    counts.sort_unstable();
    counts.dedup();
    match counts.as_slice() {
        [] => Err(HarnessError::config(
            dir,
            format!(
                "no parts of study {:?} ({prefix}I-of-N.toml); run `placelearn run {} --shard I/N -o {}` first",
                exp.name(),
                exp.path.display(),
                dir.display()
            ),
        )),
        [n] => Ok(*n),
        many => Err(HarnessError::config(
            dir,
            format!(
                "parts of study {:?} from {} different splits ({}); keep one split's parts",
                exp.name(),
                many.len(),
                many.iter()
                    .map(|n| format!("of {n}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_parsing_accepts_i_of_n_and_refuses_the_rest() {
        assert_eq!("2/3".parse::<Shard>(), Ok(Shard { index: 2, count: 3 }));
        assert_eq!("1/1".parse::<Shard>(), Ok(Shard { index: 1, count: 1 }));
        for (bad, says) in [
            ("3/2", "1 to 2"),
            ("0/2", "1 to 2"),
            ("1/0", "at least 1"),
            ("2", "expected I/N"),
            ("a/2", "not a whole number"),
            ("1/-2", "not a whole number"),
        ] {
            let e = bad.parse::<Shard>().unwrap_err();
            assert!(e.contains(says), "{bad}: {e}");
        }
    }

    #[test]
    fn slices_cover_every_unit_once_in_order() {
        let units: Vec<Unit> = (0..10)
            .map(|i| Unit {
                condition: i % 3,
                dataset: i / 3,
            })
            .collect();
        for count in 1..=12 {
            let joined: Vec<Unit> = (1..=count)
                .flat_map(|index| Shard { index, count }.slice(&units).to_vec())
                .collect();
            assert_eq!(joined, units, "{count} shards");
            let sizes: Vec<usize> = (1..=count)
                .map(|index| Shard { index, count }.slice(&units).len())
                .collect();
            let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
            assert!(hi - lo <= 1, "{count} shards: sizes {sizes:?}");
        }
    }
}
