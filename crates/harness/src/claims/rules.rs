//! One pure rule per claim. Inputs are per-dataset values (index `d` of every slice is dataset
//! `d`, so slices pair datasets that share their poses and partitions) and pooled curves; the
//! output is a verdict with the numbers and the rule in words.

use super::{Judgement, Verdict};
use crate::protocol::rows::{CurvePoint, cases_to};
use crate::protocol::statistics::{Estimate, PairedDifference};

/// `x` as a percentage with one decimal.
pub(crate) fn pct(x: f64) -> String {
    format!("{:.1}%", 100.0 * x)
}

/// An estimate of a fraction: `85.2% ± 2.0%`.
pub(crate) fn pct_ci(e: &Estimate) -> String {
    format!("{} ± {}", pct(e.mean), pct(e.ci95))
}

/// How the datasets of a paired difference split: `higher in 18 of 20`, or with ties
/// `higher in 15, lower in 4 of 20`.
fn split(d: &PairedDifference, higher: &str, lower: &str) -> String {
    if d.positive + d.negative == d.estimate.n {
        format!("{higher} in {} of {}", d.positive, d.estimate.n)
    } else {
        format!(
            "{higher} in {}, {lower} in {} of {}",
            d.positive, d.negative, d.estimate.n
        )
    }
}

/// A paired difference of fractions in percentage points, with how the datasets split:
/// `+3.1 ± 1.2 points, higher in 15 of 20`.
pub(crate) fn points(d: &PairedDifference) -> String {
    format!(
        "{} points, {}",
        points_short(d),
        split(d, "higher", "lower")
    )
}

/// A paired difference of fractions in percentage points alone: `+3.1 ± 1.2`.
pub(crate) fn points_short(d: &PairedDifference) -> String {
    format!(
        "{:+.1} ± {:.1}",
        100.0 * d.estimate.mean,
        100.0 * d.estimate.ci95
    )
}

/// A paired difference in metres.
fn metres(d: &PairedDifference) -> String {
    format!(
        "{:+.2} ± {:.2} m, {}",
        d.estimate.mean,
        d.estimate.ci95,
        split(d, "larger", "smaller")
    )
}

/// Reproduced when the rule holds in all `of` cases, not reproduced in none, partly otherwise.
fn all_some_none(holds: usize, of: usize) -> Verdict {
    match holds {
        n if n == of => Verdict::Reproduced,
        0 => Verdict::NotReproduced,
        _ => Verdict::Partly,
    }
}

pub(crate) fn fmt_cases(x: Option<f64>) -> String {
    x.map_or("not reached".into(), |v| format!("{v:.1}"))
}

/// Claim 1: the accuracy after the last stored case is clearly above the accuracy after the
/// first (paired by dataset), and the pooled curve reaches 70% only after more cases than there
/// are places (several per place). Partly: it rises, but 70% comes sooner or never.
pub fn accuracy_rises(
    first: &[f64],
    last: &[f64],
    pooled: &[CurvePoint],
    places: usize,
) -> Judgement {
    let gain = PairedDifference::of(last, first);
    let to70 = cases_to(pooled, 0.7);
    let rises = gain.clearly_positive();
    let several = to70.is_some_and(|c| c > places as f64);
    let verdict = match (rises, several) {
        (true, true) => Verdict::Reproduced,
        (true, false) => Verdict::Partly,
        _ => Verdict::NotReproduced,
    };
    Judgement {
        verdict,
        ours: format!(
            "{} → {} ({} cases); 70% at {}",
            pct(Estimate::of(first).mean),
            pct_ci(&Estimate::of(last)),
            pooled.last().map_or(0, |p| p.n_train),
            fmt_cases(to70)
        ),
        evidence: format!(
            "accuracy {} after 1 case, {} after {}: {}; 70% first reached after {} cases ({places} places). Rule: the paired gain is clearly positive, and 70% is reached but only after more cases than places.",
            pct_ci(&Estimate::of(first)),
            pct_ci(&Estimate::of(last)),
            pooled.last().map_or(0, |p| p.n_train),
            points(&gain),
            fmt_cases(to70)
        ),
    }
}

/// The accuracy claim 2's words set: the paper says the simulated robot "generally assigns the
/// correct place name to the test cases" although "a few errors still occur". "A few errors"
/// out of the test cases is read as at most one in ten, so "generally correct" is an accuracy of
/// at least 90%. The threshold comes from the words, fixed before the numbers were looked at.
pub const GENERALLY_CORRECT: f64 = 0.9;

/// Claim 2, from the paper's words (see [`GENERALLY_CORRECT`]): reproduced when the mean
/// accuracy over datasets after the last stored case reaches the threshold and its 95% CI stays
/// below 100% (errors remain); not reproduced when the mean is below the threshold (or no error
/// remains). There is no "partly": the words give one number. The evidence says whether the CI
/// still reaches the threshold.
pub fn errors_remain(last: &[f64], n_train: usize) -> Judgement {
    let e = Estimate::of(last);
    let verdict = if e.mean >= GENERALLY_CORRECT && e.high() < 1.0 {
        Verdict::Reproduced
    } else {
        Verdict::NotReproduced
    };
    let reach = if e.mean < GENERALLY_CORRECT && e.high() >= GENERALLY_CORRECT {
        format!(" (the CI reaches {})", pct(e.high()))
    } else {
        String::new()
    };
    Judgement {
        verdict,
        ours: format!("{} after {n_train} cases", pct_ci(&e)),
        evidence: format!(
            "accuracy after {n_train} cases {} over {} datasets (from {} to {}){reach}. Rule: \"generally assigns the correct place\" with \"a few errors\" is read as at least {} correct; reproduced when the mean reaches it and the CI stays below 100%.",
            pct_ci(&e),
            e.n,
            pct(last.iter().copied().fold(f64::INFINITY, f64::min)),
            pct(last.iter().copied().fold(f64::NEG_INFINITY, f64::max)),
            pct(GENERALLY_CORRECT)
        ),
    }
}

/// Claim 3: the position error after the last stored case is clearly below the error after the
/// first (paired by dataset). `split` adds the error of correctly and wrongly recognised test
/// grids and of registration against the true place only, after the last case.
pub fn position_error_falls(
    first: &[f64],
    last: &[f64],
    n_train: usize,
    split: &[(&str, Estimate)],
) -> Judgement {
    let fall = PairedDifference::of(first, last);
    let verdict = if fall.clearly_positive() {
        Verdict::Reproduced
    } else {
        Verdict::NotReproduced
    };
    let m = |e: &Estimate| format!("{:.2} ± {:.2} m", e.mean, e.ci95);
    let split: Vec<String> = split
        .iter()
        .map(|(what, e)| format!("{what} {}", m(e)))
        .collect();
    Judgement {
        verdict,
        ours: format!(
            "{:.2} → {:.2} ± {:.2} m",
            Estimate::of(first).mean,
            Estimate::of(last).mean,
            Estimate::of(last).ci95
        ),
        evidence: format!(
            "position error {} after 1 case, {} after {n_train} (fall {}); after {n_train} cases: {}. Rule: the paired fall is clearly positive.",
            m(&Estimate::of(first)),
            m(&Estimate::of(last)),
            metres(&fall),
            split.join(", ")
        ),
    }
}

/// Per-dataset values of one noise level: `(error, one-position, two-position)`.
pub type NoiseLevel<'a> = (f64, &'a [f64], &'a [f64]);

/// Claim 4a: at every noise level two-position grids' mean accuracy over the curve is clearly
/// above one-position grids' (paired by dataset: the two share their first positions). Partly:
/// at some levels.
pub fn two_position_faster(levels: &[NoiseLevel]) -> Judgement {
    if levels.is_empty() {
        return Judgement::not_run("no noise level has both strategies");
    }
    let mut faster = 0;
    let mut smallest: Option<PairedDifference> = None;
    let lines: Vec<String> = levels
        .iter()
        .map(|(error, one, two)| {
            let d = PairedDifference::of(two, one);
            faster += usize::from(d.clearly_positive());
            if smallest
                .as_ref()
                .is_none_or(|s| d.estimate.mean < s.estimate.mean)
            {
                smallest = Some(d);
            }
            format!(
                "error {error}: {} (one) vs {} (two), {}",
                pct_ci(&Estimate::of(one)),
                pct_ci(&Estimate::of(two)),
                points(&d)
            )
        })
        .collect();
    let verdict = all_some_none(faster, levels.len());
    Judgement {
        verdict,
        ours: format!(
            "two − one ≥ {} points at {faster} of {} levels",
            smallest.as_ref().map_or("—".into(), points_short),
            levels.len()
        ),
        evidence: format!(
            "mean accuracy over the curve, {}. Rule: the paired difference (two − one) is clearly positive at all {} noise levels (it is at {faster}).",
            lines.join("; "),
            levels.len()
        ),
    }
}

/// One strategy's evidence on noise: `(positions, lowest error, highest error, per-dataset
/// values at the lowest, at the highest)`.
pub type NoiseContrast<'a> = (usize, f64, f64, &'a [f64], &'a [f64]);

/// The paired change from the lowest to the highest noise, in words, with its direction.
fn contrast_line((positions, lo, hi, at_lo, at_hi): &NoiseContrast) -> (PairedDifference, String) {
    let d = PairedDifference::of(at_lo, at_hi);
    let direction = if d.clearly_positive() {
        "lower with noise"
    } else if d.clearly_negative() {
        "HIGHER with noise"
    } else {
        "no clear difference"
    };
    (
        d,
        format!(
            "{positions}-position: {} at error {lo}, {} at error {hi}; {} ({direction})",
            pct_ci(&Estimate::of(at_lo)),
            pct_ci(&Estimate::of(at_hi)),
            points(&d)
        ),
    )
}

/// One strategy's per-dataset values at each noise level, `error` increasing: `(positions,
/// [(error, values)])`.
pub type NoiseSeries<'a> = (usize, Vec<(f64, &'a [f64])>);

/// Claim 4b: for both strategies the mean accuracy over the curve is clearly lower at the
/// highest noise than at the lowest (paired by dataset: noise levels share poses). Partly: for
/// one strategy. The evidence also names a noise level between them that clearly beats the
/// lowest (noise that helps: a non-monotonic effect).
pub fn noise_slows_learning(strategies: &[NoiseSeries]) -> Judgement {
    let usable: Vec<&NoiseSeries> = strategies.iter().filter(|(_, s)| s.len() >= 2).collect();
    if usable.is_empty() {
        return Judgement::not_run("no strategy has two noise levels");
    }
    let mut slowed = 0;
    let mut ours = Vec::new();
    let lines: Vec<String> = usable
        .iter()
        .map(|(positions, series)| {
            let (lo, at_lo) = series[0];
            let (hi, at_hi) = series[series.len() - 1];
            let (d, line) = contrast_line(&(*positions, lo, hi, at_lo, at_hi));
            slowed += usize::from(d.clearly_positive());
            if ours.is_empty() {
                ours.push(format!(
                    "{} points (error {lo} − {hi}, {positions} pos.)",
                    points_short(&d)
                ));
            }
            let helps = series[1..series.len() - 1]
                .iter()
                .map(|(e, v)| (*e, PairedDifference::of(v, at_lo)))
                .filter(|(_, d)| d.clearly_positive())
                .max_by(|a, b| a.1.estimate.mean.total_cmp(&b.1.estimate.mean));
            match helps {
                Some((e, better)) => format!(
                    "{line}; non-monotonic: error {e} beats error {lo} by {}",
                    points(&better)
                ),
                None => line,
            }
        })
        .collect();
    let verdict = all_some_none(slowed, usable.len());
    Judgement {
        verdict,
        ours: ours.concat(),
        evidence: format!(
            "mean accuracy over the curve: {}. Rule: the paired difference (lowest − highest noise) is clearly positive for every strategy (it is for {slowed} of {}).",
            lines.join("; "),
            usable.len()
        ),
    }
}

/// The last points of a curve over which claim 4c asks whether it is flat.
pub const FLAT_WINDOW: usize = 5;

/// The rise per case below which a curve counts as flat (at its asymptote): 0.1 points per
/// case, a fifth of what the curves of Figure 4 still gain at 33 cases.
pub const FLAT_TOLERANCE: f64 = 0.001;

/// The slope per case of the least-squares line through a curve's last [`FLAT_WINDOW`] points.
pub fn final_slope(curve: &[CurvePoint]) -> Option<f64> {
    let tail = &curve[curve.len().saturating_sub(FLAT_WINDOW)..];
    (tail.len() >= 2).then(|| {
        let xy: Vec<(f64, f64)> = tail.iter().map(|p| (p.n_train as f64, p.mean)).collect();
        linear_fit(&xy).1
    })
}

/// Claim 4c: for one-position grids the asymptotic accuracy is clearly lower at the highest
/// noise than at the lowest. The asymptote is the final accuracy only when both pooled curves
/// are flat (the slope of their last [`FLAT_WINDOW`] points is at most [`FLAT_TOLERANCE`] per
/// case); while either still rises the test cannot decide: inconclusive. Otherwise reproduced
/// when the paired difference of the final accuracies (lowest − highest noise) is clearly
/// positive.
pub fn noise_lowers_asymptote(
    one_position: &NoiseContrast,
    (lo_curve, hi_curve): (&[CurvePoint], &[CurvePoint]),
    n_train: usize,
) -> Judgement {
    let (d, line) = contrast_line(one_position);
    let slopes = [final_slope(lo_curve), final_slope(hi_curve)];
    let rising = slopes.iter().any(|s| s.is_none_or(|s| s > FLAT_TOLERANCE));
    let slope_words = |s: Option<f64>| s.map_or("—".into(), |s| format!("{:+.2}", 100.0 * s));
    let verdict = if rising {
        Verdict::Inconclusive
    } else if d.clearly_positive() {
        Verdict::Reproduced
    } else {
        Verdict::NotReproduced
    };
    let decide = if rising {
        " The curves still rise, so the final accuracy is not an asymptote; what would decide it: run the curves until their slope is flat, or fit a saturating curve to each dataset and compare the asymptotes."
    } else {
        ""
    };
    Judgement {
        verdict,
        ours: format!(
            "{} points; still {} and {} points per case",
            points_short(&d),
            slope_words(slopes[0]),
            slope_words(slopes[1])
        ),
        evidence: format!(
            "accuracy after {n_train} cases, {line}; the curves' slope over their last {FLAT_WINDOW} points {} (error {}) and {} (error {}) points per case.{decide} Rule: both curves flat (slope ≤ {:.1} points per case), then the paired difference (lowest − highest noise) clearly positive.",
            slope_words(slopes[0]),
            one_position.1,
            slope_words(slopes[1]),
            one_position.2,
            100.0 * FLAT_TOLERANCE
        ),
    }
}

/// One strategy's mean accuracy over the curve per number of places: `(positions, [(k,
/// per-dataset values)])`, `k` increasing.
pub type PlacesSeries<'a> = (usize, Vec<(usize, &'a [f64])>);

/// Claim 5a: for every strategy the mean accuracy over the curve falls clearly with every added
/// place (paired by dataset). Partly: it falls clearly from the fewest to the most places but
/// not at every step.
pub fn more_places_slower(strategies: &[PlacesSeries]) -> Judgement {
    let usable: Vec<&PlacesSeries> = strategies.iter().filter(|(_, s)| s.len() >= 2).collect();
    if usable.is_empty() {
        return Judgement::not_run("no strategy has two numbers of places");
    }
    let (mut every_step, mut overall) = (true, true);
    let mut ours = String::new();
    let lines: Vec<String> = usable
        .iter()
        .map(|(positions, series)| {
            let steps = series
                .windows(2)
                .filter(|w| PairedDifference::of(w[0].1, w[1].1).clearly_positive())
                .count();
            every_step &= steps == series.len() - 1;
            let (first, last) = (&series[0], &series[series.len() - 1]);
            let span = PairedDifference::of(first.1, last.1);
            overall &= span.clearly_positive();
            if ours.is_empty() {
                ours = format!(
                    "{} → {} places: −{} points",
                    first.0,
                    last.0,
                    points_short(&span).trim_start_matches('+')
                );
            }
            format!(
                "{positions}-position, k = {}: {}; {} to {} places {}; clear at {steps} of {} steps",
                series
                    .iter()
                    .map(|(k, _)| k.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                series
                    .iter()
                    .map(|(_, v)| pct_ci(&Estimate::of(v)))
                    .collect::<Vec<_>>()
                    .join(", "),
                first.0,
                last.0,
                points(&span),
                series.len() - 1
            )
        })
        .collect();
    let verdict = if every_step {
        Verdict::Reproduced
    } else if overall {
        Verdict::Partly
    } else {
        Verdict::NotReproduced
    };
    Judgement {
        verdict,
        ours,
        evidence: format!(
            "mean accuracy over the curve, {}. Rule: the paired difference between k and k + 1 places is clearly positive at every step for every strategy (partly: only from the fewest to the most places).",
            lines.join("; ")
        ),
    }
}

/// Least-squares line `y = a + b·x`; returns `(a, b, R²)`.
pub fn linear_fit(xy: &[(f64, f64)]) -> (f64, f64, f64) {
    let n = xy.len() as f64;
    let (mx, my) = (
        xy.iter().map(|p| p.0).sum::<f64>() / n,
        xy.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = xy.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = xy.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let syy: f64 = xy.iter().map(|p| (p.1 - my).powi(2)).sum();
    let b = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let r2 = if syy > 0.0 && sxx > 0.0 {
        (sxy * sxy) / (sxx * syy)
    } else {
        1.0
    };
    (my - b * mx, b, r2)
}

/// One strategy's crossovers: `(positions, [(k, cases to 90% of the pooled curve)])`.
pub type Crossovers = (usize, Vec<(usize, Option<f64>)>);

/// Claim 5b: for every strategy every k's pooled curve reaches 90%, and a line through the
/// crossovers against k has a positive slope and R² ≥ 0.9 (at least three k). Partly: for some
/// strategies.
pub fn crossovers_linear(strategies: &[Crossovers]) -> Judgement {
    if strategies.is_empty() {
        return Judgement::not_run("no crossovers");
    }
    let mut linear = 0;
    let mut ours = Vec::new();
    let lines: Vec<String> = strategies
        .iter()
        .map(|(positions, cross)| {
            let reached: Vec<(f64, f64)> = cross
                .iter()
                .filter_map(|(k, c)| c.map(|c| (*k as f64, c)))
                .collect();
            let fit = (reached.len() >= 2).then(|| linear_fit(&reached));
            if let Some((_, b, r2)) = fit
                && reached.len() == cross.len()
                && reached.len() >= 3
                && b > 0.0
                && r2 >= 0.9
            {
                linear += 1;
            }
            if let Some((a, b, r2)) = fit {
                ours.push(format!("{positions} pos.: {b:.1}·k {a:+.1}, R² {r2:.3}"));
            }
            // Cases per place at the fewest and the most places reached: a negative intercept
            // makes them grow with k, which is claim 5c's question inside the paper's range.
            let per_place = match (reached.first(), reached.last()) {
                (Some(&(k0, c0)), Some(&(k1, c1))) if k1 > k0 => format!(
                    "; cases per place {:.1} at k={k0} and {:.1} at k={k1}{}",
                    c0 / k0,
                    c1 / k1,
                    if c1 / k1 > c0 / k0 {
                        " (they grow with k: the question of claim 5c, already within 2–6 places)"
                    } else {
                        ""
                    }
                ),
                _ => String::new(),
            };
            format!(
                "{positions}-position cases to 90%: {}{}{per_place}",
                cross
                    .iter()
                    .map(|(k, c)| format!("k={k}: {}", fmt_cases(*c)))
                    .collect::<Vec<_>>()
                    .join(", "),
                fit.map_or(String::new(), |(a, b, r2)| format!(
                    " (line {a:.1} + {b:.1}·k, R² = {r2:.3})"
                ))
            )
        })
        .collect();
    let verdict = all_some_none(linear, strategies.len());
    Judgement {
        verdict,
        ours: ours.last().cloned().unwrap_or_else(|| "no line".into()),
        evidence: format!(
            "{}. Rule: every k reaches 90% on the curve pooled over datasets, and a line through the crossovers has positive slope and R² ≥ 0.9 (for {linear} of {} strategies).",
            lines.join("; "),
            strategies.len()
        ),
    }
}

/// One strategy's crossovers per number of places: `(positions, [(k, cases to the level on
/// each dataset's own curve, None where not reached)])`, `k` increasing.
pub type ScalingSeries = (usize, Vec<(usize, Vec<Option<f64>>)>);

/// Claim 5c, the paper's prediction: the training cases needed per place to reach `level` do
/// not change with the number of places k. On each dataset the cases per place at the crossover
/// are fitted against log₂ k; the slope (change per doubling of the places) is estimated over
/// datasets. Reproduced when every dataset reaches the level at every k and the slope's 95% CI
/// lies within ±25% of the mean cases per place (equivalence); partly when the CI includes 0
/// but is wider; not reproduced when the slope is clearly non-zero or the level is not reached.
pub fn cases_per_place_constant(strategies: &[ScalingSeries], level: f64) -> Judgement {
    if strategies.iter().all(|(_, s)| s.len() < 3) {
        return Judgement::not_run("fewer than three numbers of places");
    }
    let mut verdicts = Vec::new();
    let mut ours = Vec::new();
    let lines: Vec<String> = strategies
        .iter()
        .filter(|(_, s)| s.len() >= 3)
        .map(|(positions, series)| {
            let datasets = series.first().map_or(0, |(_, v)| v.len());
            let unreached = series
                .iter()
                .flat_map(|(_, v)| v)
                .filter(|c| c.is_none())
                .count();
            let per_place = |k: usize, c: f64| c / k as f64;
            let slopes: Vec<f64> = (0..datasets)
                .filter_map(|d| {
                    let xy: Vec<(f64, f64)> = series
                        .iter()
                        .filter_map(|(k, v)| v[d].map(|c| ((*k as f64).log2(), per_place(*k, c))))
                        .collect();
                    (xy.len() >= 3).then(|| linear_fit(&xy).1)
                })
                .collect();
            let q: Vec<f64> = series
                .iter()
                .flat_map(|(k, v)| v.iter().filter_map(move |c| c.map(|c| per_place(*k, c))))
                .collect();
            let (slope, mean_q) = (Estimate::of(&slopes), Estimate::of(&q));
            let slope_clearly_nonzero = slope.low() > 0.0 || slope.high() < 0.0;
            let verdict = if unreached > 0 || slope.n < 2 || slope_clearly_nonzero {
                Verdict::NotReproduced
            } else if slope.low().abs().max(slope.high().abs()) <= 0.25 * mean_q.mean {
                Verdict::Reproduced
            } else {
                Verdict::Partly
            };
            verdicts.push(verdict);
            let by_k: Vec<String> = series
                .iter()
                .map(|(k, v)| {
                    let reached: Vec<f64> = v.iter().flatten().map(|c| per_place(*k, *c)).collect();
                    let missing = v.iter().filter(|c| c.is_none()).count();
                    if reached.is_empty() {
                        return format!("k={k}: not reached on any of {} datasets", v.len());
                    }
                    format!(
                        "k={k}: {:.2} ± {:.2}{}",
                        Estimate::of(&reached).mean,
                        Estimate::of(&reached).ci95,
                        match missing {
                            0 => String::new(),
                            n => format!(" ({n} of {} datasets not reached)", v.len()),
                        }
                    )
                })
                .collect();
            ours.push(if slope.n == 0 {
                format!("{positions} pos.: 90% not reached at 3 k")
            } else {
                format!(
                    "{positions} pos.: {:+.2} ± {:.2} per doubling",
                    slope.mean, slope.ci95
                )
            });
            let fit = if slope.n == 0 {
                "no slope: no dataset reaches the level at three or more k".to_string()
            } else {
                format!(
                    "slope per doubling of the places {:+.2} ± {:.2} over {} datasets (mean {:.2} cases per place)",
                    slope.mean, slope.ci95, slope.n, mean_q.mean
                )
            };
            format!(
                "{positions}-position cases per place to {}: {}; {fit}",
                pct(level),
                by_k.join(", "),
            )
        })
        .collect();
    let verdict = if verdicts.iter().all(|v| *v == Verdict::Reproduced) {
        Verdict::Reproduced
    } else if verdicts.iter().any(|v| *v != Verdict::NotReproduced) {
        Verdict::Partly
    } else {
        Verdict::NotReproduced
    };
    Judgement {
        verdict,
        ours: ours.last().cloned().unwrap_or_default(),
        evidence: format!(
            "{}. Rule: every dataset reaches {} at every k, and the slope of cases per place against log₂ k has a 95% CI within ±25% of the mean cases per place (partly: the CI includes 0 but is wider).",
            lines.join("; "),
            pct(level)
        ),
    }
}

/// One setting of claim 6's test: the setting in words (`log-odds clamp ±4, log base 2`) and
/// each dataset's mean accuracy over the curve with F and with Moravec/Blackwell.
pub type MetricCell<'a> = (String, &'a [f64], &'a [f64]);

/// Claim 6: F against Moravec/Blackwell on the same grids and partitions (paired by dataset),
/// at the study's main setting (`main`, whose final accuracies are `finals`) and at every other
/// setting the studies ran (`others`: the clamp, the log base of M/B, …). Reproduced when F's
/// mean accuracy over the curve is clearly above M/B's at every setting and its final accuracy
/// is too at the main one (partly: the curve only); depends on settings when F is clearly
/// better at some settings and not at others, naming both sides; not reproduced when it is
/// clearly better at none.
pub fn ternary_beats_mb(
    main: &MetricCell,
    (f_final, mb_final): (&[f64], &[f64]),
    others: &[MetricCell],
    n_train: usize,
) -> Judgement {
    let area = PairedDifference::of(main.1, main.2);
    let last = PairedDifference::of(f_final, mb_final);
    let cells: Vec<(&str, PairedDifference)> = std::iter::once(main)
        .chain(others)
        .map(|(setting, f, mb)| (setting.as_str(), PairedDifference::of(f, mb)))
        .collect();
    let side = |keep: &dyn Fn(&PairedDifference) -> bool| -> Vec<String> {
        cells
            .iter()
            .filter(|(_, d)| keep(d))
            .map(|(setting, d)| format!("{setting} ({})", points_short(d)))
            .collect()
    };
    let f_wins = side(&|d| d.clearly_positive());
    let mb_wins = side(&|d| d.clearly_negative());
    let neither = side(&|d| !d.clearly_positive() && !d.clearly_negative());
    let verdict = match (f_wins.len(), f_wins.len() == cells.len()) {
        (0, _) => Verdict::NotReproduced,
        (_, true) if last.clearly_positive() => Verdict::Reproduced,
        (_, true) => Verdict::Partly,
        _ => Verdict::DependsOnSettings,
    };
    let list = |v: &[String]| {
        if v.is_empty() {
            "none".into()
        } else {
            v.join("; ")
        }
    };
    let sides = if cells.len() > 1 {
        format!(
            " F − M/B by setting: F clearly better at {}; M/B clearly better at {}; no clear difference at {}.",
            list(&f_wins),
            list(&mb_wins),
            list(&neither)
        )
    } else {
        String::new()
    };
    Judgement {
        verdict,
        ours: format!(
            "F − M/B {} points ({}){}",
            points_short(&area),
            main.0,
            if cells.len() > 1 {
                format!("; F better at {} of {} settings", f_wins.len(), cells.len())
            } else {
                String::new()
            }
        ),
        evidence: format!(
            "at {}: mean accuracy over the curve {} (F) vs {} (M/B), {}; after {n_train} cases {} vs {}, {}.{sides} Rule: F − M/B clearly positive at every setting (and after the last case at the main one); depends on settings when it is at some and not at others.",
            main.0,
            pct_ci(&Estimate::of(main.1)),
            pct_ci(&Estimate::of(main.2)),
            points(&area),
            pct_ci(&Estimate::of(f_final)),
            pct_ci(&Estimate::of(mb_final)),
            points(&last)
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Twenty datasets of a condition: a spread of worlds around `mean`.
    fn worlds(mean: f64) -> Vec<f64> {
        (0..20)
            .map(|d| mean + 0.06 * ((d * 7 % 20) as f64 / 19.0 - 0.5))
            .collect()
    }

    fn curve(values: &[f64]) -> Vec<CurvePoint> {
        values
            .iter()
            .enumerate()
            .map(|(k, &mean)| CurvePoint {
                n_train: k + 1,
                mean,
                ci95: 0.01,
            })
            .collect()
    }

    #[test]
    fn claim_1_outcomes() {
        let rising: Vec<f64> = (0..12).map(|k| 0.15 + 0.07 * k as f64).collect();
        let j = accuracy_rises(&worlds(0.15), &worlds(0.9), &curve(&rising), 6);
        assert_eq!(j.verdict, Verdict::Reproduced, "{}", j.evidence);
        // 70% after 2 cases with 6 places: it rises, but not "several per place".
        let fast = [0.5, 0.8, 0.9];
        let j = accuracy_rises(&worlds(0.5), &worlds(0.9), &curve(&fast), 6);
        assert_eq!(j.verdict, Verdict::Partly);
        let j = accuracy_rises(&worlds(0.5), &worlds(0.5), &curve(&[0.5, 0.5]), 6);
        assert_eq!(j.verdict, Verdict::NotReproduced);
    }

    #[test]
    fn claim_2_outcomes() {
        assert_eq!(
            errors_remain(&worlds(0.95), 33).verdict,
            Verdict::Reproduced
        );
        // Below the threshold the words give: not reproduced, even when the CI reaches it.
        let j = errors_remain(&worlds(0.88), 33);
        assert_eq!(j.verdict, Verdict::NotReproduced);
        let wide: Vec<f64> = (0..4).map(|d| 0.78 + 0.06 * d as f64).collect();
        let j = errors_remain(&wide, 33);
        assert_eq!(j.verdict, Verdict::NotReproduced);
        assert!(j.evidence.contains("the CI reaches"), "{}", j.evidence);
        assert_eq!(
            errors_remain(&worlds(GENERALLY_CORRECT + 0.001), 33).verdict,
            Verdict::Reproduced
        );
        assert_eq!(
            errors_remain(&[1.0; 20], 33).verdict,
            Verdict::NotReproduced
        );
        assert_eq!(
            errors_remain(&worlds(0.5), 33).verdict,
            Verdict::NotReproduced
        );
    }

    #[test]
    fn claim_3_outcomes() {
        let e = Estimate::of(&[1.0, 1.2]);
        let j = position_error_falls(&worlds(6.0), &worlds(1.2), 33, &[("correct", e)]);
        assert_eq!(j.verdict, Verdict::Reproduced);
        assert!(j.evidence.contains("correct 1.10"), "{}", j.evidence);
        let j = position_error_falls(&worlds(1.0), &worlds(1.0), 33, &[]);
        assert_eq!(j.verdict, Verdict::NotReproduced);
    }

    #[test]
    fn claim_4a_outcomes() {
        let (one, two, same) = (worlds(0.6), worlds(0.7), worlds(0.6));
        let all = [(0.0, &one[..], &two[..]), (0.45, &one[..], &two[..])];
        assert_eq!(two_position_faster(&all).verdict, Verdict::Reproduced);
        let some = [(0.0, &one[..], &two[..]), (0.45, &one[..], &same[..])];
        assert_eq!(two_position_faster(&some).verdict, Verdict::Partly);
        let none = [(0.0, &one[..], &same[..])];
        assert_eq!(two_position_faster(&none).verdict, Verdict::NotReproduced);
        assert_eq!(two_position_faster(&[]).verdict, Verdict::NotRun);
    }

    /// The case the statistics are for: one dataset alone shows a large effect, the paired test
    /// over twenty does not.
    #[test]
    fn one_dataset_would_say_reproduced_and_twenty_paired_do_not() {
        let low = worlds(0.65);
        // Noise changes each world's accuracy by ±4 points, in both directions.
        let high: Vec<f64> = low
            .iter()
            .enumerate()
            .map(|(d, v)| v + if d % 2 == 0 { -0.04 } else { 0.04 })
            .collect();
        let strategies = [(1, vec![(0.0, &low[..]), (0.45, &high[..])])];
        let paired = noise_slows_learning(&strategies);
        assert_eq!(
            paired.verdict,
            Verdict::NotReproduced,
            "{}",
            paired.evidence
        );
        // Dataset 0 alone: lower with noise by 4 points, far beyond its runs' own CI.
        assert!(low[0] - high[0] > 0.03);
        assert!(paired.evidence.contains("higher in 10 of 20"));
        // With a consistent 2-point loss in every world the paired test finds it.
        let consistent: Vec<f64> = low.iter().map(|v| v - 0.02).collect();
        let strategies = [(1, vec![(0.0, &low[..]), (0.45, &consistent[..])])];
        assert_eq!(
            noise_slows_learning(&strategies).verdict,
            Verdict::Reproduced
        );
    }

    #[test]
    fn claim_4b_outcomes() {
        let (lo, hi) = (worlds(0.7), worlds(0.6));
        let both = [
            (1, vec![(0.0, &lo[..]), (0.45, &hi[..])]),
            (2, vec![(0.0, &lo[..]), (0.45, &hi[..])]),
        ];
        assert_eq!(noise_slows_learning(&both).verdict, Verdict::Reproduced);
        let one = [
            (1, vec![(0.0, &lo[..]), (0.45, &hi[..])]),
            (2, vec![(0.0, &hi[..]), (0.45, &lo[..])]),
        ];
        let j = noise_slows_learning(&one);
        assert_eq!(j.verdict, Verdict::Partly);
        assert!(j.evidence.contains("HIGHER with noise"), "{}", j.evidence);
        assert_eq!(noise_slows_learning(&[]).verdict, Verdict::NotRun);
    }

    /// Moderate noise that clearly beats no noise is named, whatever the ends say.
    #[test]
    fn claim_4b_names_a_non_monotonic_effect() {
        let (zero, best, high) = (worlds(0.64), worlds(0.67), worlds(0.64));
        let series = [(
            1,
            vec![(0.0, &zero[..]), (0.15, &best[..]), (0.45, &high[..])],
        )];
        let j = noise_slows_learning(&series);
        assert_eq!(j.verdict, Verdict::NotReproduced);
        assert!(
            j.evidence.contains(
                "non-monotonic: error 0.15 beats error 0 by +3.0 ± 0.0 points, higher in 20 of 20"
            ),
            "{}",
            j.evidence
        );
        let flat = [(
            1,
            vec![(0.0, &zero[..]), (0.15, &high[..]), (0.45, &high[..])],
        )];
        assert!(
            !noise_slows_learning(&flat)
                .evidence
                .contains("non-monotonic")
        );
    }

    #[test]
    fn claim_4c_is_inconclusive_while_the_curves_rise() {
        let (lo, hi) = (worlds(0.7), worlds(0.6));
        let flat = curve(&[0.5, 0.6, 0.7, 0.7, 0.7, 0.7, 0.7]);
        // 0.5 points per case over the last five: still rising.
        let rising = curve(&[0.5, 0.6, 0.68, 0.685, 0.69, 0.695, 0.70]);
        let j = noise_lowers_asymptote(&(1, 0.0, 0.45, &lo[..], &hi[..]), (&flat, &rising), 33);
        assert_eq!(j.verdict, Verdict::Inconclusive, "{}", j.evidence);
        assert!(
            j.evidence
                .contains("run the curves until their slope is flat")
        );
        assert!(j.ours.contains("+0.50"), "{}", j.ours);
        let j = noise_lowers_asymptote(&(1, 0.0, 0.45, &lo[..], &hi[..]), (&flat, &flat), 33);
        assert_eq!(j.verdict, Verdict::Reproduced);
        let j = noise_lowers_asymptote(&(1, 0.0, 0.45, &lo[..], &lo[..]), (&flat, &flat), 33);
        assert_eq!(j.verdict, Verdict::NotReproduced);
        // Just above the tolerance is rising; at it, flat.
        let tol = curve(&[0.7, 0.7 + FLAT_TOLERANCE, 0.7 + 2.0 * FLAT_TOLERANCE]);
        assert!(final_slope(&tol).unwrap() <= FLAT_TOLERANCE + 1e-12);
        assert_eq!(final_slope(&curve(&[0.7])), None);
    }

    #[test]
    fn claim_5a_outcomes() {
        let v: Vec<Vec<f64>> = [0.9, 0.8, 0.7].iter().map(|&m| worlds(m)).collect();
        let falling = [(1, vec![(2, &v[0][..]), (3, &v[1][..]), (4, &v[2][..])])];
        assert_eq!(more_places_slower(&falling).verdict, Verdict::Reproduced);
        let flat_step = [(1, vec![(2, &v[0][..]), (3, &v[0][..]), (4, &v[2][..])])];
        assert_eq!(more_places_slower(&flat_step).verdict, Verdict::Partly);
        let rising = [(1, vec![(2, &v[2][..]), (3, &v[0][..])])];
        assert_eq!(more_places_slower(&rising).verdict, Verdict::NotReproduced);
        assert_eq!(more_places_slower(&[]).verdict, Verdict::NotRun);
    }

    #[test]
    fn claim_5b_outcomes() {
        let line = |b: f64| (2..=6).map(|k| (k, Some(b * k as f64 - 5.0))).collect();
        let j = crossovers_linear(&[(1, line(6.0)), (2, line(5.0))]);
        assert_eq!(j.verdict, Verdict::Reproduced, "{}", j.evidence);
        let mut missing: Vec<(usize, Option<f64>)> = line(6.0);
        missing[4].1 = None;
        assert_eq!(
            crossovers_linear(&[(1, missing), (2, line(5.0))]).verdict,
            Verdict::Partly
        );
        let flat = (2..=6)
            .map(|k| (k, Some([3.0, 9.0, 2.0, 8.0, 1.0][k - 2])))
            .collect();
        assert_eq!(
            crossovers_linear(&[(1, flat)]).verdict,
            Verdict::NotReproduced
        );
        let (a, b, r2) = linear_fit(&[(1.0, 3.0), (2.0, 5.0), (3.0, 7.0)]);
        assert!((a - 1.0).abs() < 1e-12 && (b - 2.0).abs() < 1e-12 && (r2 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn claim_5c_outcomes() {
        // Cases per place constant at 3 (crossover 3k) with small noise: reproduced.
        let series = |f: &dyn Fn(usize, usize) -> Option<f64>| -> Vec<(usize, Vec<Option<f64>>)> {
            [2, 4, 8, 16]
                .iter()
                .map(|&k| (k, (0..10).map(|d| f(k, d)).collect()))
                .collect()
        };
        let wobble = |d: usize| 0.1 * ((d * 7 % 10) as f64 / 9.0 - 0.5);
        let flat = series(&|k, d| Some(k as f64 * (3.0 + wobble(d))));
        let j = cases_per_place_constant(&[(1, flat.clone())], 0.9);
        assert_eq!(j.verdict, Verdict::Reproduced, "{}", j.evidence);
        // Growing by one case per place per doubling: not reproduced.
        let growing = series(&|k, d| Some(k as f64 * (3.0 + (k as f64).log2() + wobble(d))));
        assert_eq!(
            cases_per_place_constant(&[(1, growing)], 0.9).verdict,
            Verdict::NotReproduced
        );
        // A level not reached at the largest k: not reproduced.
        let unreached = series(&|k, d| (k < 16).then(|| k as f64 * (3.0 + wobble(d))));
        assert_eq!(
            cases_per_place_constant(&[(1, unreached)], 0.9).verdict,
            Verdict::NotReproduced
        );
        // Noisy worlds: the slope's CI includes 0 but is too wide to call it constant.
        let noisy = series(&|k, d| {
            let s = [-1.5, 1.5, 0.8, -0.8, 1.2, -1.2, 0.3, -0.3, 1.9, -1.9][d];
            Some(k as f64 * (3.0 + s * ((k as f64).log2() - 2.5)))
        });
        assert_eq!(
            cases_per_place_constant(&[(1, noisy), (2, flat)], 0.9).verdict,
            Verdict::Partly
        );
        assert_eq!(cases_per_place_constant(&[], 0.9).verdict, Verdict::NotRun);
    }

    #[test]
    fn claim_5b_connects_cases_per_place_to_5c() {
        // Crossovers 5.1 at k=2 and 30.8 at k=6: 2.6 and 5.1 cases per place.
        let cross: Vec<(usize, Option<f64>)> =
            [(2, 5.1), (3, 10.5), (4, 16.7), (5, 23.3), (6, 30.8)]
                .into_iter()
                .map(|(k, c)| (k, Some(c)))
                .collect();
        let j = crossovers_linear(&[(2, cross)]);
        assert_eq!(j.verdict, Verdict::Reproduced);
        assert!(
            j.evidence
                .contains("cases per place 2.5 at k=2 and 5.1 at k=6 (they grow with k"),
            "{}",
            j.evidence
        );
    }

    #[test]
    fn claim_6_outcomes() {
        let (f, mb) = (worlds(0.7), worlds(0.6));
        let main =
            |a: &[f64], b: &[f64]| ("clamp ±4, log base 2".to_string(), a.to_vec(), b.to_vec());
        let cell = |(s, a, b): &(String, Vec<f64>, Vec<f64>)| -> (String, Vec<f64>, Vec<f64>) {
            (s.clone(), a.clone(), b.clone())
        };
        let judge = |m: &(String, Vec<f64>, Vec<f64>),
                     finals: (&[f64], &[f64]),
                     others: &[(String, Vec<f64>, Vec<f64>)]| {
            let others: Vec<MetricCell> = others
                .iter()
                .map(|(s, a, b)| (s.clone(), &a[..], &b[..]))
                .collect();
            ternary_beats_mb(&(m.0.clone(), &m.1, &m.2), finals, &others, 33)
        };
        let wins = main(&f, &mb);
        assert_eq!(judge(&wins, (&f, &mb), &[]).verdict, Verdict::Reproduced);
        assert_eq!(judge(&wins, (&f, &f), &[]).verdict, Verdict::Partly);
        let loses = main(&mb, &f);
        let j = judge(&loses, (&mb, &f), &[]);
        assert_eq!(j.verdict, Verdict::NotReproduced);
        // F loses at the main setting and wins at another: depends on settings, naming both.
        let elsewhere = ("clamp ±20, log base 2".to_string(), f.clone(), mb.clone());
        let j = judge(&loses, (&mb, &f), &[cell(&elsewhere)]);
        assert_eq!(j.verdict, Verdict::DependsOnSettings, "{}", j.evidence);
        assert!(
            j.evidence
                .contains("F clearly better at clamp ±20, log base 2 (+10.0 ± 0.0)")
                && j.evidence
                    .contains("M/B clearly better at clamp ±4, log base 2 (-10.0 ± 0.0)"),
            "{}",
            j.evidence
        );
        // Winning everywhere but tying somewhere is settings-dependent too.
        let tie = ("clamp ±9, log base 2".to_string(), f.clone(), f.clone());
        assert_eq!(
            judge(&wins, (&f, &mb), &[tie]).verdict,
            Verdict::DependsOnSettings
        );
    }
}
