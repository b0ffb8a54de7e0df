//! Runs the built `placelearn` binary on real files: every subcommand's outputs exist and make
//! sense, and bad input gives a one-line error and a non-zero exit code, never a panic.

#[macro_use]
mod common;

use common::{TempDir, fails, office, ok, placelearn, png_size, workspace};

const OFFICE_PLACES: [&str; 8] = [
    "lower-left-room",
    "lower-right-room",
    "middle-right-room",
    "upper-left-room",
    "left-of-table",
    "right-of-table",
    "middle-left-room",
    "upper-right-room",
];

/// The place names of `recognize` output lines (`... place <name>  score ...`).
fn recognised_places(stdout: &str) -> Vec<String> {
    stdout
        .lines()
        .filter_map(|l| l.split("place ").nth(1)?.split_whitespace().next())
        .map(String::from)
        .collect()
}

#[test]
fn render_draws_the_office_with_poses_and_cones() {
    let dir = TempDir::new("render");
    let png = dir.file("office.png");
    ok(args!(
        "render {} -o {} --pose 2.5,2,90 --place left-of-table --cones",
        office(),
        png
    ));
    let (w, h) = png_size(&png);
    assert!(
        (300..=5000).contains(&w) && (200..=5000).contains(&h),
        "{w} × {h}"
    );
    let svg = dir.file("office.svg");
    ok(args!("render {} -o {}", office(), svg));
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
}

#[test]
fn scan_prints_one_reading_per_sonar() {
    let out = ok(args!("scan {} --x 2.5 --y 2 --heading-deg 90", office()));
    let mut lines = out.lines();
    let header = "case_id,scan_id,x_m,y_m,heading_deg,sensor,range_m,place";
    assert_eq!(lines.next(), Some(header));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 16);
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row[5], i.to_string());
        let range: f64 = row[6].parse().unwrap();
        assert!((0.15..=6.477).contains(&range), "{range}");
    }
}

#[test]
fn grid_writes_pgm_yaml_and_png() {
    let dir = TempDir::new("grid");
    let out = ok(args!(
        "grid {} --place lower-left-room -o {}",
        office(),
        dir.file("g.pgm")
    ));
    assert!(out.contains("64 × 64 cells"), "{out}");
    let bytes = std::fs::read(dir.file("g.pgm")).unwrap();
    let header = b"P5\n64 64\n255\n";
    assert_eq!(&bytes[..header.len()], header);
    assert_eq!(bytes.len(), header.len() + 64 * 64);
    let yaml = std::fs::read_to_string(dir.file("g.yaml")).unwrap();
    assert!(
        yaml.contains("image: g.pgm") && yaml.contains("resolution: 0.15"),
        "{yaml}"
    );
    assert_eq!(png_size(&dir.file("g.png")), (256, 256));
}

#[test]
fn train_on_simulated_cases_then_recognise_new_grids() {
    let dir = TempDir::new("train");
    let (lib, places) = (dir.file("lib.bin"), ["lower-left-room", "right-of-table"]);
    let train = "train {} --places lower-left-room,right-of-table --cases-per-place 2 -o {}";
    let out = ok(args!(train, office(), lib));
    assert!(out.starts_with("stored 4 cases of 2 places"), "{out}");
    // A new grid (another seed) in a trained place.
    let recognise = "recognize {} --environment {} --place right-of-table --seed 2";
    let out = ok(args!(recognise, lib, office()));
    assert!(
        places.contains(&recognised_places(&out)[0].as_str()),
        "{out}"
    );
    assert!(out.lines().next().unwrap().contains(" m  case "), "{out}");
    // A grid image written by `grid`.
    let pgm = dir.file("g.pgm");
    ok(args!("grid {} --x 2.5 --y 2 --seed 3 -o {}", office(), pgm));
    let out = ok(args!("recognize {} --pgm {}", lib, pgm));
    assert!(
        places.contains(&recognised_places(&out)[0].as_str()),
        "{out}"
    );
}

#[test]
fn recognize_warns_when_the_true_place_is_not_in_the_library() {
    let dir = TempDir::new("truth-absent");
    let lib = dir.file("lib.bin");
    let train = "train {} --places lower-left-room,right-of-table --cases-per-place 2 -o {}";
    ok(args!(train, office(), lib));
    let recognise = "recognize {} --environment {} --place {} --seed 2";
    let (code, stdout, stderr) = placelearn(&args!(recognise, lib, office(), "upper-right-room"));
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("truth upper-right-room"), "{stdout}");
    assert!(
        stderr.contains(
            "warning: the true place upper-right-room is not in the library (its 2 place(s): lower-left-room, right-of-table): no answer can be right"
        ),
        "{stderr}"
    );
    // A place of the library: no warning.
    let (_, _, stderr) = placelearn(&args!(recognise, lib, office(), "right-of-table"));
    assert!(!stderr.contains("warning"), "{stderr}");
    // Recorded readings: the labels the library lacks, once each.
    let readings = workspace().join("configs/example-readings.csv");
    let (code, _, stderr) = placelearn(&args!(
        "recognize {} --readings {}",
        lib,
        readings.display()
    ));
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("warning: 1 labelled place(s) of")
            && stderr.contains(
                "are not in the library (upper-left-room; it holds lower-left-room, right-of-table)"
            ),
        "{stderr}"
    );
}

#[test]
fn train_and_recognise_from_recorded_readings() {
    let dir = TempDir::new("readings");
    let text = std::fs::read_to_string(workspace().join("configs/example-readings.csv")).unwrap();
    let (head, body) = text.split_once('\n').unwrap();
    // Cases 2, 5, 8 (one of each place) are the test set.
    let split = |test: bool| {
        let case = |l: &str| l.split(',').next().unwrap().parse::<u64>().unwrap();
        let rows = body.lines().filter(|l| (case(l) % 3 == 2) == test);
        std::iter::once(head)
            .chain(rows)
            .collect::<Vec<_>>()
            .join("\n")
    };
    let (train, test, lib) = (
        dir.file("train.csv"),
        dir.file("test.csv"),
        dir.file("lib.bin"),
    );
    std::fs::write(&train, split(false)).unwrap();
    std::fs::write(&test, split(true)).unwrap();
    let out = ok(args!("train --readings {} -o {}", train, lib));
    assert!(out.starts_with("stored 6 cases of 3 places"), "{out}");
    let out = ok(args!("recognize {} --readings {}", lib, test));
    let found = recognised_places(&out);
    assert_eq!(found.len(), 3, "{out}");
    assert!(
        found.iter().all(|p| OFFICE_PLACES.contains(&p.as_str())),
        "{out}"
    );
    assert!(
        out.contains("recognised ") && out.contains(" of 3 labelled cases"),
        "{out}"
    );
    // Unlabelled readings recorded with `scan --csv` are recognised too.
    let csv = dir.file("new.csv");
    ok(args!(
        "scan {} --x 9.5 --y 6 --scans 45 --csv {}",
        office(),
        csv
    ));
    let out = ok(args!("recognize {} --readings {}", lib, csv));
    assert_eq!(recognised_places(&out).len(), 1, "{out}");
}

#[test]
fn every_method_learns_from_recorded_readings() {
    let dir = TempDir::new("methods");
    let text = std::fs::read_to_string(workspace().join("configs/example-readings.csv")).unwrap();
    let (head, body) = text.split_once('\n').unwrap();
    let split = |test: bool| {
        let case = |l: &str| l.split(',').next().unwrap().parse::<u64>().unwrap();
        let rows = body.lines().filter(|l| (case(l) % 3 == 2) == test);
        std::iter::once(head)
            .chain(rows)
            .collect::<Vec<_>>()
            .join("\n")
    };
    let (train, test, lib) = (
        dir.file("train.csv"),
        dir.file("test.csv"),
        dir.file("lib.bin"),
    );
    std::fs::write(&train, split(false)).unwrap();
    std::fs::write(&test, split(true)).unwrap();
    let kinds = [
        "evidence-grid",
        "elden",
        "elden-nearest",
        "scan-context",
        "fft-correlation",
    ];
    let mut outputs = Vec::new();
    for kind in kinds {
        let out = ok(args!(
            "recognize --method {} --train-readings {} --readings {}",
            kind,
            train,
            test
        ));
        let found = recognised_places(&out);
        assert_eq!(found.len(), 3, "{kind}: {out}");
        assert!(
            found.iter().all(|p| OFFICE_PLACES.contains(&p.as_str())),
            "{out}"
        );
        assert!(
            out.contains("6 cases stored") && out.contains(" of 3 labelled cases"),
            "{out}"
        );
        assert_eq!(out.contains("position ("), kind != "elden", "{kind}: {out}");
        outputs.push(found);
    }
    // The evidence-grid method answers as the saved library does, and F by FFT as both.
    ok(args!("train --readings {} -o {}", train, lib));
    let saved = recognised_places(&ok(args!("recognize {} --readings {}", lib, test)));
    assert_eq!(outputs[0], saved);
    assert_eq!(outputs[4], saved);
    // An unknown method names the allowed kinds; a method needs its training readings.
    let e = fails(args!(
        "recognize --method sift --train-readings {} --readings {}",
        train,
        test
    ));
    assert!(
        e.contains("\"sift\"") && e.contains("elden-nearest, scan-context"),
        "{e}"
    );
    let e = fails(args!("recognize --method elden --readings {}", test));
    assert!(e.contains("--train-readings"), "{e}");
}

#[test]
fn run_a_tiny_experiment_then_plot_it() {
    let dir = TempDir::new("run");
    let exp = dir.file("tiny.toml");
    let env = office().replace('\\', "/");
    let text = format!(
        "name = \"tiny\"\ntitle = \"Tiny\"\nenvironment = \"{env}\"\nseed = 7\n\
         [settings.protocol]\nplaces = [\"lower-left-room\", \"right-of-table\"]\n\
         datasets = 2\ngrids_per_place = 3\nruns = 5\nn_train = 4\nn_test = 1\n\
         [[figures]]\nfile = \"tiny-accuracy\"\ntitle = \"Tiny accuracy\"\n"
    );
    std::fs::write(&exp, text).unwrap();
    let results = dir.file("results");
    ok(args!("run {} -o {}", exp, results));
    let csv = std::fs::read_to_string(dir.file("results/tiny.csv")).unwrap();
    assert!(
        csv.starts_with("study,dataset,n_train,measure,n,mean,ci95,seed\n"),
        "{csv}"
    );
    // Each dataset's rows average its 5 runs; the pooled rows average the 2 datasets.
    for dataset in ["0", "1"] {
        assert!(
            csv.contains(&format!("tiny,{dataset},4,accuracy,5,")),
            "{csv}"
        );
    }
    assert!(csv.contains("tiny,all,4,accuracy,2,"), "{csv}");
    assert!(csv.contains("tiny,all,4,accuracy_area,2,"), "{csv}");
    assert!(png_size(&dir.file("results/tiny-accuracy.png")).0 > 100);
    let plot = dir.file("plot.png");
    let csv_path = dir.file("results/tiny.csv");
    ok(args!(
        "plot {} -o {} --measure position_error_m",
        csv_path,
        plot
    ));
    assert!(png_size(&plot).0 > 100);
    // Every measure the CSV has can be drawn; one it lacks is named with those it has.
    ok(args!(
        "plot {} -o {} --measure accuracy_area",
        csv_path,
        plot
    ));
    let e = fails(args!("plot {} -o {} --measure ari", csv_path, plot));
    assert!(
        e.contains("no rows of measure \"ari\"") && e.contains("accuracy_area"),
        "{e}"
    );
    let e = fails(args!("plot {} -o {} --measure runs", csv_path, plot));
    assert!(e.contains("invalid --measure \"runs\""), "{e}");
    // --quick writes into quick/, beside and not over the full-scale CSV.
    let full = std::fs::read_to_string(&csv_path).unwrap();
    let out = ok(args!("run {} -o {} --quick", exp, results));
    assert!(out.contains("quick"), "{out}");
    assert!(std::fs::read_to_string(dir.file("results/quick/tiny.csv")).is_ok());
    assert_eq!(std::fs::read_to_string(&csv_path).unwrap(), full);
}

#[test]
fn places_on_the_image_asks_for_the_yaml() {
    let dir = TempDir::new("places-pgm");
    let map = workspace().join("configs/maps/willow-full-0.10.pgm");
    let e = fails(args!("places {} -o {}", map.display(), dir.file("p.toml")));
    assert!(
        e.contains("pass the map_server .yaml") && e.contains("willow-full-0.10.yaml"),
        "{e}"
    );
}

#[test]
fn shards_run_separately_merge_into_the_unsharded_csv() {
    let dir = TempDir::new("shards");
    let exp = dir.file("tiny.toml");
    let env = office().replace('\\', "/");
    let text = format!(
        "name = \"tiny\"\ntitle = \"Tiny\"\nenvironment = \"{env}\"\nseed = 7\n\
         [settings.protocol]\nplaces = [\"lower-left-room\", \"right-of-table\"]\n\
         datasets = 3\ngrids_per_place = 3\nruns = 5\nn_train = 4\nn_test = 1\n\
         [quick]\n\"protocol.runs\" = 3\n"
    );
    std::fs::write(&exp, text).unwrap();
    let (whole, parts) = (dir.file("whole"), dir.file("parts"));
    ok(args!("run {} -o {}", exp, whole));
    for i in 1..=2 {
        let shard = format!("{i}/2");
        let out = ok(args!("run {} --shard {} -o {}", exp, shard, parts));
        assert!(out.contains(&format!("tiny.part-{i}-of-2.csv")), "{out}");
    }
    // Quick parts live in quick/: none were run there.
    let e = fails(args!("merge {} -o {} --quick", exp, parts));
    assert!(e.contains("quick"), "{e}");
    let out = ok(args!("merge {} -o {}", exp, parts));
    assert!(out.contains("merged 2 part(s)"), "{out}");
    assert_eq!(
        std::fs::read_to_string(dir.file("parts/tiny.csv")).unwrap(),
        std::fs::read_to_string(dir.file("whole/tiny.csv")).unwrap()
    );
    let e = fails(args!("run {} --shard {} -o {}", exp, "3/2", parts));
    assert!(e.contains("--shard") && e.contains("1 to 2"), "{e}");
    let e = fails(args!("merge {} -o {}", exp, dir.file("empty")));
    assert!(e.contains("empty"), "{e}");
}

#[test]
fn bad_input_gives_a_one_line_error() {
    let dir = TempDir::new("bad");
    let out = dir.file("out.png");
    let e = fails(args!("render no-such-office.toml -o {}", out));
    assert!(e.contains("no-such-office.toml"), "{e}");

    let bad_env = dir.file("bad-env.toml");
    std::fs::write(&bad_env, "name = \"x\"\nwalls = 3\n").unwrap();
    let e = fails(args!("render {} -o {}", bad_env, out));
    assert!(e.contains("bad-env.toml:2:"), "{e}");

    let settings = dir.file("bad-settings.toml");
    std::fs::write(&settings, "[sonar]\nerorr = 0.1\n").unwrap();
    let e = fails(args!(
        "scan {} --x 2.5 --y 2 --settings {}",
        office(),
        settings
    ));
    assert!(
        e.contains("bad-settings.toml:2:") && e.contains("erorr"),
        "{e}"
    );

    // Change in the world and two-level grids belong to experiment files: the command-line
    // tool refuses them rather than ignoring them.
    let changing = dir.file("change-settings.toml");
    std::fs::write(&changing, "[change]\nremoval = 0.5\n").unwrap();
    let e = fails(args!(
        "scan {} --x 2.5 --y 2 --settings {}",
        office(),
        changing
    ));
    assert!(e.contains("[change]") && e.contains("as written"), "{e}");
    let two_level = dir.file("two-level-settings.toml");
    std::fs::write(&two_level, "[learner]\ntwo_level = \"prior\"\n").unwrap();
    let e = fails(args!(
        "scan {} --x 2.5 --y 2 --settings {}",
        office(),
        two_level
    ));
    assert!(e.contains("learner.two_level"), "{e}");

    let e = fails(args!("scan {} --place kitchen", office()));
    assert!(
        e.contains("\"kitchen\"") && e.contains("lower-left-room"),
        "{e}"
    );

    let e = fails(args!("grid {} --x 2.5 --y 2 --error -1 -o g.pgm", office()));
    assert!(
        e.contains("sonar.error") && e.contains("0 ≤ error < 1"),
        "{e}"
    );

    let e = fails(args!("scan {} --x 0.1 --y 0.1", office()));
    assert!(e.contains("overlaps"), "{e}");

    let e = fails(args!("scna"));
    assert!(e.contains("'scna'"), "{e}");
    assert_eq!(placelearn(&args!("scna")).0, 2);

    let e = fails(args!("recognize {} --pgm x.pgm", bad_env));
    assert!(e.contains("not a place library"), "{e}");

    let readings = dir.file("bad.csv");
    let text = "case_id,scan_id,x_m,y_m,heading_deg,sensor,range_m,place\n0,0,1,1,0,16,1,a\n";
    std::fs::write(&readings, text).unwrap();
    let e = fails(args!("train --readings {} -o lib.bin", readings));
    assert!(
        e.contains("bad.csv:2:") && e.contains("sensor") && e.contains("0 to 15"),
        "{e}"
    );
}

#[test]
fn every_subcommand_explains_its_options() {
    for (sub, option) in [
        ("render", "--cones"),
        ("scan", "--heading-deg"),
        ("grid", "--strategy"),
        ("train", "--cases-per-place"),
        ("recognize", "--readings"),
        ("run", "--shard"),
        ("merge", "--parts"),
        ("plot", "--measure"),
    ] {
        let out = ok(args!("{} --help", sub));
        assert!(
            out.contains(option) && out.contains("[default"),
            "{sub}: {out}"
        );
    }
}

#[test]
fn grid_of_a_place_and_index_is_the_experiments_grid() {
    use placelearn_harness::progress::Silent;
    use placelearn_harness::{
        experiment::{Experiment, Scale},
        files::load_environment,
        simulate::build_dataset,
    };
    let dir = TempDir::new("same-grid");
    // Figure 3's dataset: the default settings, seed 1995, six grids per place.
    let exp = Experiment::load(&workspace().join("experiments/fig3.toml"), Scale::Full).unwrap();
    let c = &exp.conditions[0];
    let env = load_environment(exp.environment.path().unwrap()).unwrap();
    let dataset = build_dataset(&env, &c.settings, exp.file.seed, &Silent).unwrap();
    for (place, index) in [("upper-left-room", 3), ("right-of-table", 5)] {
        let pgm = dir.file(&format!("{place}-{index}.pgm"));
        ok(args!(
            "grid {} --place {} --index {} --seed 1995 --no-png -o {}",
            office(),
            place,
            index,
            pgm
        ));
        let label = dataset.places.iter().position(|p| p == place).unwrap();
        let grid = &dataset.grids[label * 6 + index];
        assert_eq!(grid.place, label);
        assert_eq!(
            std::fs::read(&pgm).unwrap(),
            placelearn_grid::export::to_pgm(&grid.grid),
            "{place} {index}"
        );
    }
}

/// A reader that goes away (`placelearn scan … | head`) ends the tool quietly, without the
/// panic "failed printing to stdout: Broken pipe".
#[test]
fn a_closed_pipe_ends_the_output_without_a_panic() {
    use std::io::Read;
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_placelearn"))
        .args([
            "scan",
            "configs/office.toml",
            "--place",
            "lower-left-room",
            "--scans",
            "2000",
        ])
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    let mut first = [0u8; 64];
    let mut out = child.stdout.take().expect("stdout");
    out.read_exact(&mut first).expect("some output");
    drop(out);
    let mut err = String::new();
    child
        .stderr
        .take()
        .expect("stderr")
        .read_to_string(&mut err)
        .expect("stderr reads");
    let status = child.wait().expect("the tool ends");
    assert!(!err.contains("panicked"), "{err}");
    assert_ne!(status.code(), Some(101), "{err}");
}
