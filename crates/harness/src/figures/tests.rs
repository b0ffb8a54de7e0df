//! Tests of the figures: files of the expected size and content from small synthetic results.

use super::*;
use crate::experiment::Experiment;
use crate::experiment::file::{Condition, ExperimentFile};
use crate::protocol::measure::Measure;
use crate::protocol::rows::CurveRow;
use crate::settings::raw::Settings;
use crate::simulate::dataset::{Dataset, LabelledGrid};
use crate::study::StudyResults;
use placelearn_grid::{EvidenceGrid, GridGeometry, Point2};
use std::path::Path;
use std::path::PathBuf;

/// A fresh scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("placelearn-figures-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Width and height from a PNG's IHDR chunk.
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[1..4], b"PNG", "{} is not a PNG", path.display());
    let be = |s: &[u8]| u32::from_be_bytes([s[0], s[1], s[2], s[3]]);
    (be(&b[16..20]), be(&b[20..24]))
}

/// Rows of a curve with accuracy `acc[k]` after `k + 1` cases and a falling position error.
fn rows(acc: &[f64]) -> Vec<CurveRow> {
    let mut out = Vec::new();
    for (k, &a) in acc.iter().enumerate() {
        out.push(CurveRow {
            n_train: k + 1,
            measure: Measure::Accuracy,
            dataset: None,
            n: 20,
            mean: a,
            ci95: 0.05,
        });
        out.push(CurveRow {
            n_train: k + 1,
            measure: Measure::PositionErrorM,
            dataset: None,
            n: 20,
            mean: 1.0 / (k + 1) as f64,
            ci95: 0.1,
        });
    }
    out
}

/// A condition with the given sweep values and the default settings (with `subset_size`).
fn condition_with(values: &[(&str, &str)], subset_size: Option<usize>) -> Condition {
    let mut settings = Settings::default();
    settings.protocol.subset_size = subset_size;
    (settings.protocol.n_train, settings.protocol.n_test) = (4, 1);
    let places: Vec<&str> = settings
        .protocol
        .places
        .iter()
        .map(String::as_str)
        .collect();
    Condition {
        values: values
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect(),
        settings: settings.check(&places).unwrap(),
        method: None,
    }
}

fn condition(values: &[(&str, &str)]) -> Condition {
    condition_with(values, None)
}

/// A two-axis study (`strategy.positions` × `protocol.subset_size`) with its figures.
fn study(figures: &str) -> (Experiment, StudyResults) {
    let text = format!(
        "name = \"syn\"\ntitle = \"t\"\nenvironment = \"e.toml\"\nseed = 1\n\
         [[sweep]]\nkey = \"strategy.positions\"\nvalues = [1, 2]\n\
         [[sweep]]\nkey = \"protocol.subset_size\"\nvalues = [2, 3]\n{figures}"
    );
    let file: ExperimentFile = toml::from_str(&text).unwrap();
    let curves = [
        ("1", "2", vec![0.5, 0.7, 0.8, 0.95]),
        ("1", "3", vec![0.3, 0.5, 0.6, 0.7]),
        ("2", "2", vec![0.8, 0.9, 1.0, 1.0]),
        ("2", "3", vec![0.6, 0.8, 0.85, 0.95]),
    ];
    let conditions: Vec<(Condition, Vec<CurveRow>)> = curves
        .iter()
        .map(|(p, k, acc)| {
            let c = condition_with(
                &[("strategy.positions", p), ("protocol.subset_size", k)],
                k.parse().ok(),
            );
            (c, rows(acc))
        })
        .collect();
    let exp = Experiment {
        path: PathBuf::from("syn.toml"),
        file,
        environment: crate::experiment::EnvironmentSource::File(PathBuf::from("e.toml")),
        conditions: conditions.iter().map(|(c, _)| c.clone()).collect(),
    };
    let results = StudyResults {
        name: "syn".into(),
        keys: vec!["strategy.positions".into(), "protocol.subset_size".into()],
        seed: 1,
        conditions,
    };
    (exp, results)
}

const FIGURES: &str = "[[figures]]\nfile = \"a\"\ntitle = \"Accuracy\"\n\
    series = \"protocol.subset_size\"\nfilter = { \"strategy.positions\" = 1 }\n\
    [[figures]]\nfile = \"b\"\ntitle = \"Position\"\nmeasure = \"position_error_m\"\n\
    series = \"protocol.subset_size\"\nfilter = { \"strategy.positions\" = 2 }\n\
    [[figures]]\nfile = \"c\"\ntitle = \"Scaling\"\nkind = \"crossover\"\n\
    x = \"protocol.subset_size\"\nseries = \"strategy.positions\"\nthreshold = 0.9\n";

#[test]
fn study_figures_are_pngs_and_svgs_of_the_expected_size() {
    let dir = scratch("study");
    let (exp, results) = study(FIGURES);
    draw_study_figures(&exp, &results, &dir).unwrap();
    for f in ["a", "b", "c"] {
        assert_eq!(png_size(&dir.join(format!("{f}.png"))), curves::CURVE_SIZE);
        let svg = std::fs::read_to_string(dir.join(format!("{f}.svg"))).unwrap();
        assert!(svg.starts_with("<svg"), "{f}.svg");
    }
    let a = std::fs::read_to_string(dir.join("a.svg")).unwrap();
    assert!(a.contains("Number of training cases"));
    assert!(a.contains("Recognition accuracy"));
    assert!(a.contains("3 places"), "legends in words");
    assert!(a.contains("chance level 1/k"));
    let b = std::fs::read_to_string(dir.join("b.svg")).unwrap();
    assert!(b.contains("Error in estimated position (m)"));
    let c = std::fs::read_to_string(dir.join("c.svg")).unwrap();
    assert!(c.contains("Not reached") && c.contains("3 places"));
    assert!(c.contains("one position (45 scans)"), "legend in words");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn crossover_csv_has_the_interpolated_counts() {
    let dir = scratch("crossover");
    let (exp, results) = study(FIGURES);
    draw_study_figures(&exp, &results, &dir).unwrap();
    let csv = std::fs::read_to_string(dir.join("c.csv")).unwrap();
    // positions 1, k = 2: 0.8 at 3, 0.95 at 4 → 3 + 0.1 / 0.15; k = 3 never reaches 0.9.
    // positions 2, k = 2: 0.9 at 2 exactly; k = 3: 0.85 at 3, 0.95 at 4 → 3.5.
    let expected = "strategy.positions,protocol.subset_size,threshold,cases_to_threshold\n\
         1,2,0.9,3.667\n1,3,0.9,\n2,2,0.9,2.000\n2,3,0.9,3.500\n";
    assert_eq!(csv, expected);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn filter_values_match_numerically() {
    let c = condition(&[("sonar.error", "0.3")]);
    let mut f = toml::Table::new();
    f.insert("sonar.error".into(), toml::Value::Float(0.30));
    assert!(c.matches(&f));
    f.insert("sonar.error".into(), toml::Value::Float(0.45));
    assert!(!c.matches(&f));
}

#[test]
fn office_map_is_drawn_with_equal_aspect() {
    let dir = scratch("office");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/office.toml");
    let env = crate::files::environment::load_environment(&path).unwrap();
    draw_office(&env, &["upper-left-room".into()], &dir).unwrap();
    let (w, h) = png_size(&dir.join("fig1.png"));
    assert_eq!(w, 900);
    assert!(h > 500 && h < 800, "height {h}");
    let plot_h = h - 40 - 18 - 8 - 48 - 8;
    let plot_w = 900 - 10 - 24 - 58;
    assert!(
        (plot_h as f64 / plot_w as f64 - 12.8 / 16.8).abs() < 0.01,
        "{plot_w}×{plot_h}"
    );
    let svg = std::fs::read_to_string(dir.join("fig1.svg")).unwrap();
    assert!(svg.contains("octagonal") && svg.contains("upper-left-"));
    let poses = [(Point2::new(2.5, 10.0), 0.3)];
    render_environment(&env, &poses, Some((0.22, 6.5, 16)), &dir.join("scan.svg")).unwrap();
    assert!(std::fs::metadata(dir.join("scan.svg")).unwrap().len() > 1000);
    let err = render_environment(&env, &poses, None, &dir.join("map.gif")).unwrap_err();
    assert!(
        matches!(err, crate::error::HarnessError::Plot { .. }),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A grid with a dark "wall" along its top row.
fn walled_grid(centre: Point2) -> EvidenceGrid {
    let g = GridGeometry {
        rows: 16,
        cols: 16,
        cell_m: 0.25,
    };
    let l = (0..256).map(|i| if i < 16 { 3.0 } else { -1.0 }).collect();
    EvidenceGrid::from_log_odds(g, centre, 4.0, l).unwrap()
}

#[test]
fn grid_images_and_figure_2_are_written() {
    let dir = scratch("grids");
    let grid = walled_grid(Point2::new(1.0, 1.0));
    render_grid_png(&grid, &dir.join("g.png"), 4).unwrap();
    assert_eq!(png_size(&dir.join("g.png")), (64, 64));
    assert!(render_grid_png(&grid, &dir.join("g0.png"), 0).is_err());
    let lg = |place, x: f64| LabelledGrid {
        place,
        position: Point2::new(x, 1.0),
        scan_positions: vec![Point2::new(x, 1.0)],
        grid: walled_grid(Point2::new(x, 1.0)),
        compass_error_deg: 0.0,
    };
    let dataset = Dataset {
        places: vec!["lower-left-room".into(), "upper-left-room".into()],
        grids: vec![lg(0, 1.0), lg(1, 2.0)],
    };
    draw_example_grids(&dataset, &dir).unwrap();
    let (w, h) = png_size(&dir.join("fig2.png"));
    assert!(w > h && w > 800, "{w}×{h}");
    let pgm = std::fs::read(dir.join("fig2-upper-left-room.pgm")).unwrap();
    assert!(pgm.starts_with(b"P5\n16 16\n255\n"));
    let yaml = std::fs::read_to_string(dir.join("fig2-lower-left-room.yaml")).unwrap();
    assert!(yaml.contains("image: fig2-lower-left-room.pgm"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_study_csv_plots_as_learning_curves() {
    let dir = scratch("csv");
    let (_, results) = study("");
    let csv = dir.join("syn.csv");
    std::fs::write(&csv, results.to_csv()).unwrap();
    let table = crate::protocol::rows::StudyTable::parse(&csv, &results.to_csv()).unwrap();
    let plot = csv_plot::curves_from_table(&csv, &table, Measure::Accuracy);
    assert_eq!(plot.lines.len(), 4);
    assert_eq!(plot.lines[0].points.len(), 4);
    assert_eq!(
        plot.lines[3].label.as_deref(),
        Some("two positions, 3 places")
    );
    plot_csv(&csv, &dir.join("syn.png"), Measure::PositionErrorM).unwrap();
    assert_eq!(png_size(&dir.join("syn.png")), curves::CURVE_SIZE);
    std::fs::write(&csv, "a,b\n1,2\n").unwrap();
    let err = plot_csv(&csv, &dir.join("bad.png"), Measure::Accuracy).unwrap_err();
    assert!(err.to_string().contains("expected header"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn distinctiveness_points_pair_each_place_of_each_dataset() {
    let (exp, mut results) = study(
        "[[figures]]\nfile = \"d\"\ntitle = \"Per place\"\nkind = \"by-distinctiveness\"\n\
         series = \"protocol.subset_size\"\nfilter = { \"strategy.positions\" = 1 }\n",
    );
    let per_place = |dataset, measure, mean| CurveRow {
        n_train: 4,
        measure,
        dataset: Some(dataset),
        n: 12,
        mean,
        ci95: 0.1,
    };
    // Condition 0: two datasets of two places; dataset 1 lacks place 1's accuracy.
    results.conditions[0].1.extend([
        per_place(0, Measure::LooAccuracyPlace(0), 0.9),
        per_place(0, Measure::AccuracyPlace(0), 0.8),
        per_place(0, Measure::LooAccuracyPlace(1), 0.4),
        per_place(0, Measure::AccuracyPlace(1), 0.5),
        per_place(1, Measure::LooAccuracyPlace(0), 0.6),
        per_place(1, Measure::AccuracyPlace(0), 0.7),
        per_place(1, Measure::LooAccuracyPlace(1), 0.3),
    ]);
    let plot = crate::figures::sweep::by_distinctiveness_plot(&exp.file.figures[0], &results);
    let xy: Vec<(f64, f64)> = plot.lines[0].points.iter().map(|p| (p.x, p.mean)).collect();
    assert_eq!(xy, [(0.4, 0.5), (0.6, 0.7), (0.9, 0.8)]);
    assert!(plot.scatter && plot.lines[1].points.is_empty());
    let dir = scratch("distinct");
    draw_study_figures(&exp, &results, &dir).unwrap();
    let svg = std::fs::read_to_string(dir.join("d.svg")).unwrap();
    assert!(svg.contains("Leave-one-out accuracy of the place"));
    std::fs::remove_dir_all(&dir).unwrap();
}
