//! `placelearn render --change-seed N` (docs/DECISIONS.md §13): the office drawn in the world of
//! one encounter under the `[change]` table of a settings file. The seed and the encounter
//! change the image; zero amounts leave it byte for byte the environment as written; bad
//! amounts are refused by the settings' one check, by key and range.

#[macro_use]
mod common;

use common::{TempDir, fails, office, ok};

/// Renders the office to `name` in `dir` with `extra` arguments; returns the image's bytes.
fn render(dir: &TempDir, name: &str, extra: &str) -> Vec<u8> {
    let png = dir.file(name);
    let mut args = args!("render {} -o {}", office(), png);
    args.extend(extra.split_whitespace().map(String::from));
    ok(args);
    std::fs::read(&png).unwrap()
}

#[test]
fn the_change_seed_and_the_encounter_choose_the_world_drawn() {
    let dir = TempDir::new("render-change");
    let changing = dir.file("change.toml");
    std::fs::write(&changing, "[change]\ndisplacement_m = 2.0\nremoval = 0.5\n").unwrap();
    let plain = render(&dir, "plain.png", "");
    let with =
        |seed: u64, extra: &str| format!("--settings {changing} --change-seed {seed} {extra}");
    let one = render(&dir, "one.png", &with(1, ""));
    let two = render(&dir, "two.png", &with(2, ""));
    let one_again = render(&dir, "one-again.png", &with(1, ""));
    let one_later = render(&dir, "one-later.png", &with(1, "--encounter 3"));
    assert_ne!(one, plain, "the furniture moved");
    assert_ne!(one, two, "another dataset seed, another day's world");
    assert_eq!(one, one_again, "the same seed draws the same world");
    assert_ne!(one, one_later, "each encounter on a day of its own");

    // One day for every encounter (`days = 1`): encounters 0 and 3 are the same world.
    let one_day = dir.file("one-day.toml");
    std::fs::write(
        &one_day,
        "[change]\ndisplacement_m = 2.0\nremoval = 0.5\ndays = 1\n",
    )
    .unwrap();
    let day = |e: usize| {
        render(
            &dir,
            &format!("day-{e}.png"),
            &format!("--settings {one_day} --change-seed 1 --encounter {e}"),
        )
    };
    assert_eq!(day(0), day(3));
}

#[test]
fn zero_amounts_draw_the_environment_as_written() {
    let dir = TempDir::new("render-no-change");
    let plain = render(&dir, "plain.png", "--place left-of-table --samples 3");
    let zero = dir.file("zero.toml");
    std::fs::write(&zero, "[change]\ndisplacement_m = 0.0\nremoval = 0.0\n").unwrap();
    for (name, extra) in [
        ("seed.png", "--change-seed 7".to_string()),
        ("zero.png", format!("--settings {zero} --change-seed 7")),
    ] {
        let drawn = render(
            &dir,
            name,
            &format!("--place left-of-table --samples 3 {extra}"),
        );
        assert!(drawn == plain, "{name} differs from the unchanged image");
    }
}

#[test]
fn bad_change_input_is_refused_by_key_and_range() {
    let dir = TempDir::new("render-change-errors");
    let png = dir.file("x.png");
    let cases = [
        (
            "[change]\ndisplacement_m = -1.0\n",
            "invalid change.displacement_m = -1: allowed range is 0 ≤ displacement_m ≤ 20 (metres)",
        ),
        (
            "[change]\nremoval = 1.5\n",
            "invalid change.removal = 1.5: allowed range is 0 ≤ removal ≤ 1 (a probability)",
        ),
        (
            "[change]\naddition = -0.2\n",
            "invalid change.addition = -0.2: allowed range is 0 ≤ addition ≤ 1 (a probability)",
        ),
    ];
    for (k, (table, message)) in cases.iter().enumerate() {
        let settings = dir.file(&format!("bad-{k}.toml"));
        std::fs::write(&settings, table).unwrap();
        let e = fails(args!(
            "render {} -o {} --settings {} --change-seed 1",
            office(),
            png,
            settings
        ));
        assert!(e.contains(message), "{e}");
    }
    let changing = dir.file("change.toml");
    std::fs::write(&changing, "[change]\nremoval = 0.5\n").unwrap();
    let e = fails(args!(
        "render {} -o {} --settings {}",
        office(),
        png,
        changing
    ));
    assert!(e.contains("--change-seed"), "{e}");
    let e = fails(args!(
        "render {} -o {} --settings {} --change-seed 1 --encounter 6",
        office(),
        png,
        changing
    ));
    assert!(e.contains("invalid encounter = 6"), "{e}");
    let e = fails(args!(
        "render {} -o {} --change-seed 1 --grids-per-place 0",
        office(),
        png
    ));
    assert!(e.contains("--grids-per-place 0"), "{e}");
    let e = fails(args!("render {} -o {} --encounter 2", office(), png));
    assert!(e.contains("--change-seed"), "{e}");
}
