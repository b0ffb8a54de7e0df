//! Every validation rule of experiment and environment files, with the message it gives: the
//! file, the line or key, and the allowed range. Random bytes never panic a loader.

mod common;

use placelearn_harness::experiment::{Experiment, Scale};
use placelearn_harness::files::load_environment;
use proptest::prelude::*;

fn load_err(body: &str) -> String {
    let dir = common::scratch("config-validation");
    let path = common::write_experiment(&dir, "bad", body);
    let e = Experiment::load(&path, Scale::Full)
        .unwrap_err()
        .to_string();
    let _ = std::fs::remove_dir_all(dir);
    assert!(e.contains("bad.toml"), "error does not name the file: {e}");
    e
}

fn expect(body: &str, needles: &[&str]) {
    let e = load_err(body);
    for n in needles {
        assert!(e.contains(n), "{n:?} not in {e:?}");
    }
}

#[test]
fn unknown_key_names_line_and_key() {
    // Line 6: the header takes 4 lines, then the table header.
    expect("[settings.sonar]\nerorr = 0.1\n", &["bad.toml:6:", "erorr"]);
}

#[test]
fn wrong_type_names_line() {
    expect("[settings.protocol]\nruns = \"many\"\n", &["bad.toml:6:"]);
}

#[test]
fn negative_error_gives_allowed_range() {
    expect(
        "[settings.sonar]\nerror = -0.1\n",
        &["sonar.error", "0 ≤ error < 1"],
    );
}

#[test]
fn place_radius_out_of_range_or_with_a_place_scale_is_rejected() {
    expect(
        "[settings.protocol]\nplace_radius_m = -1.0\n",
        &["protocol.place_radius_m", "0 < place_radius_m ≤ 50"],
    );
    expect(
        "[settings.protocol]\nplace_radius_m = 1.0\nplace_scale = 0.5\n",
        &["protocol.place_radius_m", "place_scale"],
    );
}

#[test]
fn halfcone_of_90_degrees_is_rejected() {
    expect(
        "[settings.sonar]\nhalfcone_deg = 90.0\n",
        &["sonar.halfcone_deg", "0 < halfcone_deg < 90"],
    );
}

#[test]
fn critical_angle_out_of_range_is_rejected() {
    expect(
        "[settings.sonar]\ncritical_grazing_deg = 95.0\n",
        &["critical_grazing_deg", "0 ≤ critical_grazing_deg < 90"],
    );
}

#[test]
fn zero_sized_grid_is_rejected() {
    expect("[settings.grid]\nrows = 0\n", &["grid.rows", "1 or more"]);
}

#[test]
fn absurd_grid_is_refused_with_the_memory_estimate() {
    expect(
        "[settings.grid]\nrows = 1000000\ncols = 1000000\n",
        &["MiB", "at most"],
    );
}

#[test]
fn non_positive_cell_size_is_rejected() {
    expect("[settings.grid]\ncell_m = 0.0\n", &["grid.cell_m"]);
}

#[test]
fn empty_place_list_is_rejected() {
    expect(
        "[settings.protocol]\nplaces = []\n",
        &["protocol.places is empty"],
    );
}

#[test]
fn unknown_place_lists_known_ones() {
    expect(
        "[settings.protocol]\nplaces = [\"kitchen\"]\n",
        &["kitchen", "lower-left-room"],
    );
}

#[test]
fn too_few_grids_for_the_protocol() {
    expect(
        "[settings.protocol]\ngrids_per_place = 2\nn_train = 20\nn_test = 3\n",
        &["exceeds the pool"],
    );
}

#[test]
fn tau_out_of_range() {
    expect("[settings.learner]\ntau = 1.5\n", &["tau"]);
}

#[test]
fn unknown_log_base_names_line_key_and_the_allowed_bases() {
    expect(
        "[settings.learner]\nmb_log_base = \"3\"\n",
        &["bad.toml:6:", "mb_log_base", "`2`, `e`", "`10`"],
    );
    expect(
        "[[sweep]]\nkey = \"learner.mb_log_base\"\nvalues = [\"e\", \"ln\"]\n",
        &["learner.mb_log_base", "ln", "`e`"],
    );
}

#[test]
fn a_rotation_step_of_zero_or_less_names_file_line_and_key() {
    // Line 7: the header takes 4 lines, then the table header and the window.
    for step in ["0.0", "-1.0"] {
        expect(
            &format!(
                "[settings.learner]\nrotation_window_deg = 10.0\nrotation_step_deg = {step}\n"
            ),
            &["bad.toml:7:", "learner.rotation_step_deg", "> 0"],
        );
    }
}

#[test]
fn a_rotation_window_beyond_half_a_turn_is_refused() {
    expect(
        "[settings.learner]\nrotation_window_deg = 180.5\n",
        &[
            "bad.toml:6:",
            "learner.rotation_window_deg = 180.5",
            "≤ 180",
        ],
    );
}

#[test]
fn a_rotation_step_larger_than_the_window_is_refused() {
    expect(
        "[settings.learner]\nrotation_window_deg = 2.0\nrotation_step_deg = 5.0\n",
        &[
            "bad.toml:7:",
            "learner.rotation_step_deg",
            "rotation_window_deg = 2",
            "at most rotation_window_deg",
        ],
    );
}

#[test]
fn a_compass_error_out_of_range_names_the_key() {
    expect(
        "[settings.robot]\ncompass_error_deg = -2.0\n",
        &["bad.toml:6:", "robot.compass_error_deg = -2", "≤ 180"],
    );
    expect(
        "[settings.robot]\ncompass_error_model = \"triangular\"\n",
        &["bad.toml:6:", "triangular"],
    );
}

#[test]
fn a_swept_rotation_step_names_the_condition_and_the_sweep_line() {
    expect(
        "[[sweep]]\nkey = \"learner.rotation_window_deg\"\nvalues = [0.0, 10.0]\n\
         with = { \"learner.rotation_step_deg\" = [1.0, 20.0] }\n",
        &[
            "bad.toml:8:",
            "learner.rotation_window_deg=10",
            "learner.rotation_step_deg",
        ],
    );
    expect(
        "[[sweep]]\nkey = \"learner.rotation_window_deg\"\nvalues = [0.0, 10.0]\n\
         with = { \"learner.rotation_step_deg\" = [1.0] }\n",
        &["one per value"],
    );
}

#[test]
fn sweep_over_an_unknown_key() {
    expect(
        "[[sweep]]\nkey = \"sonar.erorr\"\nvalues = [0.1]\n",
        &["sonar.erorr = 0.1", "erorr"],
    );
}

#[test]
fn sweep_value_out_of_range_names_the_condition() {
    expect(
        "[[sweep]]\nkey = \"sonar.error\"\nvalues = [0.1, 2.0]\n",
        &["sonar.error=2", "0 ≤ error < 1"],
    );
}

#[test]
fn sweep_without_values() {
    expect(
        "[[sweep]]\nkey = \"sonar.error\"\nvalues = []\n",
        &["no values"],
    );
}

#[test]
fn figure_naming_a_key_that_is_not_swept() {
    expect(
        "[[sweep]]\nkey = \"sonar.error\"\nvalues = [0.1]\n[[figures]]\nfile = \"f\"\ntitle = \"t\"\nseries = \"strategy.positions\"\n",
        &["figures[0]", "not a sweep key"],
    );
}

#[test]
fn a_log_scale_needs_a_sweep_figure_over_positive_values() {
    expect(
        "[[sweep]]\nkey = \"sonar.error\"\nvalues = [0.0, 0.1]\n[[figures]]\nfile = \"f\"\ntitle = \"t\"\nkind = \"sweep\"\nx = \"sonar.error\"\nlog2_x = true\n",
        &["figures[0] (f)", "log2_x = true", "above 0"],
    );
    expect(
        "[[sweep]]\nkey = \"sonar.error\"\nvalues = [0.1, 0.2]\n[[figures]]\nfile = \"f\"\ntitle = \"t\"\nseries = \"sonar.error\"\nlog2_x = true\n",
        &["figures[0] (f)", "kind = \"sweep\""],
    );
}

#[test]
fn subset_size_larger_than_places() {
    expect(
        "[settings.protocol]\nsubset_size = 9\n",
        &["protocol.subset_size", "1 to 6"],
    );
}

#[test]
fn missing_environment_file_is_named() {
    let dir = common::scratch("missing-env");
    let path = dir.join("e.toml");
    std::fs::write(
        &path,
        "name = \"e\"\ntitle = \"t\"\nenvironment = \"nowhere.toml\"\nseed = 1\n",
    )
    .unwrap();
    let e = Experiment::load(&path, Scale::Full)
        .unwrap_err()
        .to_string();
    // The key, the path as resolved, and where relative paths resolve.
    let resolved = dir.join("nowhere.toml").display().to_string();
    for needle in [
        "e.toml: environment = \"nowhere.toml\"",
        &format!("no such file {resolved}"),
        "resolves against the experiment file's folder",
        &dir.display().to_string(),
    ] {
        assert!(e.contains(needle), "{needle:?} not in {e}");
    }
    // An absolute path is not said to resolve against anything.
    let absolute = dir.join("elsewhere.toml").display().to_string();
    std::fs::write(
        &path,
        format!("name = \"e\"\ntitle = \"t\"\nenvironment = {absolute:?}\nseed = 1\n"),
    )
    .unwrap();
    let e = Experiment::load(&path, Scale::Full)
        .unwrap_err()
        .to_string();
    assert!(e.contains(&format!("no such file {absolute}")), "{e}");
    assert!(!e.contains("resolves against"), "{e}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn malformed_environment_names_file_and_entry() {
    let dir = common::scratch("bad-env");
    let path = dir.join("env.toml");
    std::fs::write(&path, "name = \"x\"\n[[walls]]\npoints = [[0.0, 0.0], [4.0, 0.0]]\n[[obstacles]]\npolygon = [[1.0, 1.0], [2.0, 2.0]]\n").unwrap();
    let e = load_environment(&path).unwrap_err().to_string();
    assert!(
        e.contains("env.toml") && e.contains("obstacles[0]") && e.contains("at least 3 points"),
        "{e}"
    );
    std::fs::write(&path, "name = \"x\"\ncolour = \"red\"\n").unwrap();
    let e = load_environment(&path).unwrap_err().to_string();
    assert!(e.contains("env.toml:2:") && e.contains("colour"), "{e}");
    let _ = std::fs::remove_dir_all(dir);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn random_bytes_never_panic_the_loaders(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let dir = std::env::temp_dir().join(format!("placelearn-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("fuzz.toml");
        std::fs::write(&path, &bytes).unwrap();
        let _ = load_environment(&path);
        let _ = Experiment::load(&path, Scale::Full);
    }

    #[test]
    fn truncated_experiment_files_never_panic(cut in 0usize..2000) {
        // The environment as an absolute path, so that truncations after it reach the checks.
        let text = std::fs::read_to_string(common::root().join("experiments/fig4.toml"))
            .unwrap()
            .replace("\"../configs/office.toml\"", &format!("{:?}", common::office().display().to_string()));
        let cut = cut.min(text.len());
        let cut = (0..=cut).rev().find(|&i| text.is_char_boundary(i)).unwrap();
        let dir = common::scratch(&format!("trunc-{cut}"));
        let path = dir.join("fig4.toml");
        std::fs::write(&path, &text[..cut]).unwrap();
        let _ = Experiment::load(&path, Scale::Full);
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn huge_and_odd_numbers_in_settings_never_panic(v in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-1e300), Just(1e300), any::<f64>()], key in 0usize..6) {
        let keys = ["sonar.error", "sonar.halfcone_deg", "grid.cell_m", "strategy.nearby_radius_m", "sensor_model.k_empty", "robot.radius_m"];
        let (table, field) = keys[key].split_once('.').unwrap();
        let value = if v.is_nan() { "nan".to_string() } else if v.is_infinite() { if v > 0.0 { "inf".into() } else { "-inf".into() } } else { format!("{v:e}") };
        let dir = common::scratch(&format!("odd-{key}"));
        let path = common::write_experiment(&dir, "odd", &format!("[settings.{table}]\n{field} = {value}\n"));
        let _ = Experiment::load(&path, Scale::Full);
        let _ = std::fs::remove_dir_all(dir);
    }
}

#[test]
fn place_without_room_for_the_robot_is_refused_before_any_work() {
    use placelearn_harness::progress::Silent;
    use placelearn_harness::study::{RunOptions, StudyRunner};
    let dir = common::scratch("full-place");
    let env = dir.join("cupboard.toml");
    std::fs::write(
        &env,
        "name = \"c\"\n[[walls]]\npoints = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]\nclosed = true\n\
         [[obstacles]]\nrect = { min = [0.2, 0.2], max = [1.8, 1.8] }\n\
         [[places]]\nname = \"open\"\nrect = { min = [2.2, 2.2], max = [3.8, 3.8] }\n\
         [[places]]\nname = \"cupboard\"\nrect = { min = [0.5, 0.5], max = [1.5, 1.5] }\n",
    )
    .unwrap();
    let path = dir.join("e.toml");
    std::fs::write(
        &path,
        "name = \"e\"\ntitle = \"t\"\nenvironment = \"cupboard.toml\"\nseed = 1\n\
         [settings.protocol]\nplaces = [\"open\", \"cupboard\"]\ngrids_per_place = 2\nruns = 1\nn_train = 2\nn_test = 1\n",
    )
    .unwrap();
    let exp = Experiment::load(&path, Scale::Full).unwrap();
    let out = dir.join("out");
    let e = StudyRunner::new()
        .run_study(&exp, &out, RunOptions::default(), &Silent)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("e.toml") && e.contains("cupboard") && e.contains("no collision-free"),
        "{e}"
    );
    assert!(!out.exists(), "nothing was written before the check");
    let _ = std::fs::remove_dir_all(dir);
}

/// A baselines study's `[[methods]]` tables: the header takes 4 lines, `kind` line 5, then a
/// good method on lines 7–8 and the body's method from line 10.
fn baselines(method: &str) -> String {
    format!("kind = \"baselines\"\n\n[[methods]]\nkind = \"evidence-grid\"\n\n{method}")
}

#[test]
fn unknown_method_names_line_and_the_allowed_kinds() {
    expect(
        &baselines("[[methods]]\nkind = \"sift\"\n"),
        &[
            "bad.toml:10:",
            "methods[1]",
            "sift",
            "scan-context",
            "elden",
        ],
    );
}

#[test]
fn invalid_descriptor_sizes_name_line_key_and_range() {
    expect(
        &baselines("[[methods]]\nkind = \"scan-context\"\nsectors = 30\n"),
        &[
            "bad.toml:10:",
            "methods[1].sectors = 30",
            "4 to 720, a multiple of 4",
        ],
    );
    expect(
        &baselines("[[methods]]\nkind = \"scan-context\"\nrings = 0\n"),
        &["bad.toml:10:", "methods[1].rings = 0", "1 to 256"],
    );
    expect(
        &baselines("[[methods]]\nkind = \"elden\"\nbearing_bins = 0\n"),
        &["bad.toml:10:", "methods[1].bearing_bins = 0"],
    );
}

#[test]
fn methods_belong_to_a_baselines_study_and_method_is_not_a_sweep_key() {
    expect(
        "[[methods]]\nkind = \"elden\"\n",
        &["[[methods]]", "baselines"],
    );
    expect("kind = \"baselines\"\n", &["no [[methods]] table"]);
    expect(
        &baselines("[[sweep]]\nkey = \"method\"\nvalues = [\"F\"]\n"),
        &["\"method\"", "[[methods]]"],
    );
    expect(
        &baselines("[[figures]]\nfile = \"f\"\ntitle = \"t\"\nseries = \"methd\"\n"),
        &["\"methd\"", "not a sweep key"],
    );
}
