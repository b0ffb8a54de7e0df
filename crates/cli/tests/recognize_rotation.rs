//! `placelearn recognize` under compass error: with a rotation window it prints the heading
//! correction, and for a grid taken where a case was stored, with only the compass wrong, the
//! correction undoes the compass error to within one step; bad rotation flags are one-line
//! errors naming the key.

#[macro_use]
mod common;

use common::{TempDir, fails, office, ok};

/// The number after `label` in `text` (`... heading correction -7.0° ...`).
fn number_after(text: &str, label: &str) -> f64 {
    let rest = text
        .split(label)
        .nth(1)
        .unwrap_or_else(|| panic!("{label:?} not in {text:?}"));
    let word = rest.split_whitespace().next().unwrap();
    word.trim_end_matches(['°', 'm'])
        .parse()
        .unwrap_or_else(|_| panic!("{word:?} after {label:?} is not a number"))
}

#[test]
fn a_known_compass_error_is_undone_by_the_rotation_search() {
    let dir = TempDir::new("recognize-rotation");
    let lib = dir.file("lib.bin");
    // Perfect-compass cases: grids 0 and 1 of two places under seed 1.
    let train = "train {} --places lower-left-room,right-of-table --cases-per-place 2 -o {}";
    ok(args!(train, office(), lib));
    // The same pose and noise as stored grid 1 of right-of-table, the compass off by up to ±12°.
    let settings = dir.file("compass.toml");
    std::fs::write(&settings, "[robot]\ncompass_error_deg = 12.0\n").unwrap();
    let recognise = "recognize {} --environment {} --place right-of-table --index 1 --settings {}";
    let without = ok(args!(recognise, lib, office(), settings));
    assert!(!without.contains("heading correction"), "{without}");
    let error = number_after(&without, "compass error");
    assert!(error.abs() > 2.0 && error.abs() <= 12.0, "{without}");
    let with = ok(args!(
        "recognize {} --environment {} --place right-of-table --index 1 --settings {} --rotation-window-deg 15 --rotation-step-deg 1",
        lib,
        office(),
        settings
    ));
    assert!(with.contains("place right-of-table"), "{with}");
    let correction = number_after(&with, "heading correction");
    // The library's cases are world-aligned: the correction should be −error.
    assert!(
        (correction + error).abs() <= 1.0,
        "correction {correction} for compass error {error}: {with}"
    );
    let heading_error = number_after(&with, "heading error");
    assert!(
        (heading_error - (correction + error).abs()).abs() < 0.06,
        "{with}"
    );
    let position_error = number_after(&with, "error");
    assert!(position_error < 0.2, "{with}");
}

#[test]
fn bad_rotation_flags_name_the_key() {
    let dir = TempDir::new("recognize-rotation-bad");
    let lib = dir.file("lib.bin");
    ok(args!(
        "train {} --places lower-left-room --cases-per-place 1 -o {}",
        office(),
        lib
    ));
    let run = |flags: &str| {
        let mut args = args!(
            "recognize {} --environment {} --place lower-left-room",
            lib,
            office()
        );
        args.extend(flags.split_whitespace().map(String::from));
        fails(args)
    };
    let e = run("--rotation-window-deg 10 --rotation-step-deg 0");
    assert!(
        e.contains("learner.rotation_step_deg") && e.contains("> 0"),
        "{e}"
    );
    let e = run("--rotation-window-deg 200");
    assert!(
        e.contains("learner.rotation_window_deg") && e.contains("180"),
        "{e}"
    );
    let e = run("--rotation-window-deg 2 --rotation-step-deg 5");
    assert!(
        e.contains("learner.rotation_step_deg") && e.contains("rotation_window_deg = 2"),
        "{e}"
    );
}
