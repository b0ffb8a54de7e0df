//! The command-line tool on real and generated buildings: `placelearn places` on the Willow
//! Garage maps, `placelearn generate`, and render / grid / scan / train / recognize on a bare
//! map, on a TOML naming a map and on a generated building; bad input gives a one-line error
//! naming the file and the problem.

#[macro_use]
mod common;

use common::{TempDir, fails, ok, png_size, workspace};
use placelearn_harness::files::{load_environment, load_occupancy_map};
use placelearn_sim::{RobotSpec, sample_position};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};

const WILLOW_MAPS: [&str; 2] = ["willow-full-0.10", "willow-2010-02-18-0.10"];

/// A Willow Garage map_server YAML, as an argument.
fn willow(stem: &str) -> String {
    map_path(stem).display().to_string()
}

fn map_path(stem: &str) -> PathBuf {
    workspace().join(format!("configs/maps/{stem}.yaml"))
}

/// The number in `found N rooms` of `places` output (the line after the room table).
fn rooms_found(stdout: &str) -> usize {
    stdout
        .lines()
        .find_map(|l| l.strip_prefix("found "))
        .and_then(|s| s.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no room count in {stdout}"))
}

#[test]
fn places_on_both_willow_maps_write_a_loadable_toml_and_an_overlay_of_the_maps_size() {
    let dir = TempDir::new("willow-places");
    for stem in WILLOW_MAPS {
        let (toml, png) = (
            dir.file(&format!("{stem}.toml")),
            dir.file(&format!("{stem}.png")),
        );
        let out = ok(args!("places {} -o {}", willow(stem), toml));
        let rooms = rooms_found(&out);
        // Offices, corridors, conference rooms: tens of rooms, not one blob nor pixel dust.
        assert!((20..=150).contains(&rooms), "{stem}: {out}");
        assert!(out.contains(&toml) && out.contains(&png), "{out}");
        // The TOML names the map and loads as an environment with one place per room.
        let text = std::fs::read_to_string(&toml).unwrap();
        assert!(text.contains(&format!("{stem}.yaml\"")), "{text}");
        let env = load_environment(Path::new(&toml)).unwrap();
        // One place per room the robot can reach, under the segmentation's names (rooms it
        // cannot reach are left out and flagged in the table, places_reach.rs).
        let names: Vec<&str> = env.places().iter().map(|p| p.name.as_str()).collect();
        let expected: Vec<String> = (1..=rooms)
            .map(|k| format!("room-{k}"))
            .filter(|name| {
                !out.lines()
                    .any(|l| l.starts_with(&format!("{name} ")) && l.contains("unreachable"))
            })
            .collect();
        assert_eq!(names, expected, "{stem}");
        assert!(env.walls().len() > 100, "{stem}: walls traced from the map");
        // The overlay is the map, each pixel a k × k square, under a title band.
        let map = load_occupancy_map(&map_path(stem)).unwrap();
        let (w, h) = png_size(&png);
        let k = w as usize / map.width();
        assert!(k >= 1 && w as usize == k * map.width(), "{w} × {h}");
        let title = h as usize - k * map.height();
        assert!(
            (10..=80).contains(&title),
            "{w} × {h} for {} × {}",
            map.width(),
            map.height()
        );
    }
}

#[test]
fn places_options_change_the_segmentation_and_are_checked() {
    let dir = TempDir::new("places-options");
    let (toml, overlay) = (dir.file("p.toml"), dir.file("overlay.svg"));
    let map = willow("willow-full-0.10");
    let default_rooms = rooms_found(&ok(args!("places {} -o {} --method door-width", map, toml)));
    // Narrower doors: fewer gaps separate rooms, so fewer rooms; a larger minimum area merges
    // small rooms into their neighbours.
    let narrow = "places {} -o {} --door-width-m 0.6 --overlay {}";
    let narrow_rooms = rooms_found(&ok(args!(narrow, map, toml, overlay)));
    assert!(
        narrow_rooms < default_rooms,
        "{narrow_rooms} vs {default_rooms}"
    );
    assert!(std::fs::read_to_string(&overlay).unwrap().contains("<svg"));
    let merged = "places {} -o {} --method door-width --min-room-area-m2 40";
    let merged_rooms = rooms_found(&ok(args!(merged, map, toml)));
    assert!(
        merged_rooms < default_rooms,
        "{merged_rooms} vs {default_rooms}"
    );
    let text = std::fs::read_to_string(&toml).unwrap();
    assert!(
        text.contains("door width 1 m, minimum room 40 m²"),
        "{text}"
    );

    let e = fails(args!("places {} -o {} --door-width-m 0.1", map, toml));
    assert!(
        e.contains("--door-width-m 0.1") && e.contains("0.3 ≤ door_width_m ≤ 5"),
        "{e}"
    );
    let e = fails(args!("places {} -o {} --min-room-area-m2 -1", map, toml));
    assert!(e.contains("--min-room-area-m2 -1"), "{e}");
    let e = fails(args!("places {} -o {} --tolerance-px 9", map, toml));
    assert!(e.contains("--tolerance-px 9") && e.contains("≤ 5"), "{e}");
    let e = fails(args!("places {} -o {} --unknown maybe", map, toml));
    assert!(e.contains("maybe") && e.contains("obstacle"), "{e}");
    let e = fails(args!("places {} -o {}", map, dir.file("p.yaml")));
    assert!(e.contains("p.yaml") && e.contains(".toml"), "{e}");
    let e = fails(args!(
        "places {} -o {} --overlay {}",
        map,
        toml,
        dir.file("o.jpg")
    ));
    assert!(e.contains("o.jpg") && e.contains(".png"), "{e}");
}

#[test]
fn render_grid_scan_train_and_recognize_work_on_a_bare_map() {
    let dir = TempDir::new("bare-map");
    let map = willow("willow-full-0.10");
    let png = dir.file("willow.png");
    let out = ok(args!(
        "render {} -o {} --place room-3 --samples 2 --cones",
        map,
        png
    ));
    assert!(out.contains("2 robot poses"), "{out}");
    let (w, h) = png_size(&png);
    assert!(
        w > 900 && h > 900,
        "a 58 m map is drawn large enough to read: {w} × {h}"
    );
    let svg = dir.file("willow.svg");
    ok(args!("render {} -o {}", map, svg));
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    // Place names are drawn as they are typed (room-12, not "room 12").
    assert!(
        svg_text.lines().any(|l| l.trim() == "room-12"),
        "room-12 label missing"
    );

    let pgm = dir.file("g.pgm");
    let out = ok(args!("grid {} --place room-2 --index 1 -o {}", map, pgm));
    assert!(out.contains("64 × 64 cells"), "{out}");
    assert_eq!(png_size(&dir.file("g.png")), (256, 256));

    let out = ok(args!("scan {} --place room-2", map));
    assert_eq!(out.lines().count(), 17, "{out}");
    assert!(out.lines().nth(1).unwrap().ends_with(",room-2"), "{out}");

    let lib = dir.file("lib.bin");
    let train = "train {} --places room-2,room-11,room-20 --cases-per-place 2 -o {}";
    let out = ok(args!(train, map, lib));
    assert!(
        out.starts_with("stored 6 cases of 3 places (room-2, room-11, room-20)"),
        "{out}"
    );
    let out = ok(args!(
        "recognize {} --environment {} --place room-11 --seed 9",
        lib,
        map
    ));
    assert!(out.starts_with("place room-"), "{out}");
    assert!(out.contains("truth room-11"), "{out}");
}

#[test]
fn a_toml_naming_a_map_adds_places_and_furniture() {
    let dir = TempDir::new("toml-map");
    let toml = dir.file("willow.toml");
    let map = willow("willow-full-0.10").replace('\\', "/");
    // Room 2 of the automatic segmentation lies around (9-12, 45-50); a hand-made place and a
    // box of furniture beside the automatic rooms.
    std::fs::write(
        &toml,
        format!(
            "name = \"willow-annotated\"\nmap = \"{map}\"\n[segmentation]\nmethod = \"door-width\"\n\
             [[places]]\nname = \"kitchen-corner\"\nrect = {{ min = [10.0, 45.5], max = [12.0, 46.8] }}\n\
             [[obstacles]]\nname = \"crate\"\nrect = {{ min = [10.2, 47.4], max = [10.6, 47.8] }}\n"
        ),
    )
    .unwrap();
    let png = dir.file("w.png");
    let out = ok(args!("render {} -o {} --place kitchen-corner", toml, png));
    assert!(out.contains("1 robot poses"), "{out}");
    let out = ok(args!(
        "grid {} --place kitchen-corner -o {}",
        toml,
        dir.file("k.pgm")
    ));
    assert!(out.contains("64 × 64 cells"), "{out}");
    let out = ok(args!(
        "grid {} --place room-5 -o {}",
        toml,
        dir.file("r.pgm")
    ));
    assert!(out.contains("64 × 64 cells"), "{out}");
    let env = load_environment(Path::new(&toml)).unwrap();
    assert_eq!(env.name(), "willow-annotated");
    assert_eq!(env.places()[0].name, "kitchen-corner");
    assert!(env.obstacles().iter().any(|o| o.name == "crate"));
}

#[test]
fn generate_is_deterministic_for_a_seed() {
    let dir = TempDir::new("generate-seed");
    let build = |name: &str, seed: u64| {
        let (toml, png) = (
            dir.file(&format!("{name}.toml")),
            dir.file(&format!("{name}.png")),
        );
        let out = ok(args!(
            "generate --rooms 24 --seed {} --corridor-places -o {} --render {}",
            seed,
            toml,
            png
        ));
        assert!(out.contains("24 rooms"), "{out}");
        (std::fs::read(&toml).unwrap(), std::fs::read(&png).unwrap())
    };
    let (a_toml, a_png) = build("a", 5);
    let (b_toml, b_png) = build("b", 5);
    let (c_toml, _) = build("c", 6);
    assert_eq!(a_toml, b_toml, "same seed, same TOML");
    assert_eq!(a_png, b_png, "same seed, same rendering");
    assert_ne!(a_toml, c_toml, "another seed, another building");
    let text = String::from_utf8(a_toml).unwrap();
    assert!(
        text.contains("rooms = 24, seed = 5, corridor_places = true"),
        "{text}"
    );
}

#[test]
fn every_generated_place_has_a_collision_free_pose() {
    let dir = TempDir::new("generate-valid");
    let robot = RobotSpec::nomad_200();
    for (rooms, seed) in [(2, 1), (21, 2), (60, 3)] {
        let toml = dir.file(&format!("b{rooms}.toml"));
        ok(args!(
            "generate --rooms {} --seed {} --corridor-places -o {}",
            rooms,
            seed,
            toml
        ));
        let env = load_environment(Path::new(&toml)).unwrap();
        let room_places = env.places().iter().filter(|p| p.name.starts_with("room-"));
        assert_eq!(room_places.count(), rooms);
        assert!(env.places().iter().any(|p| p.name.starts_with("corridor-")));
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for place in env.places() {
            let p = sample_position(&env, &robot, place, &mut rng)
                .unwrap_or_else(|e| panic!("{rooms} rooms, {}: {e}", place.name));
            assert!(place.region.contains(p) && env.disc_is_free(p, robot.radius_m));
        }
    }
}

#[test]
fn render_grid_train_and_recognize_work_on_a_generated_building() {
    let dir = TempDir::new("generated-use");
    let toml = dir.file("b.toml");
    ok(args!("generate --rooms 8 --seed 4 -o {}", toml));
    let png = dir.file("b.png");
    ok(args!("render {} -o {} --place room-8 --cones", toml, png));
    assert!(png_size(&png).0 >= 900);
    ok(args!(
        "grid {} --place room-1 -o {}",
        toml,
        dir.file("g.pgm")
    ));
    let lib = dir.file("lib.bin");
    let out = ok(args!(
        "train {} --places room-1,room-5 --cases-per-place 2 -o {}",
        toml,
        lib
    ));
    assert!(out.starts_with("stored 4 cases of 2 places"), "{out}");
    let out = ok(args!(
        "recognize {} --environment {} --place room-5 --seed 3",
        lib,
        toml
    ));
    assert!(out.contains("truth room-5"), "{out}");
}

#[test]
fn bad_maps_and_buildings_give_a_one_line_error_naming_the_file() {
    let dir = TempDir::new("bad-maps");
    let out = dir.file("out.png");
    let yaml = |name: &str, text: &str| {
        let path = dir.file(name);
        std::fs::write(&path, text).unwrap();
        path
    };
    let meta = "origin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let missing = yaml(
        "missing.yaml",
        &format!("image: nowhere.pgm\nresolution: 0.1\n{meta}"),
    );
    for sub in ["render {} -o {}", "places {} -o {}"] {
        let target = if sub.starts_with("places") {
            dir.file("p.toml")
        } else {
            out.clone()
        };
        let e = fails(args!(sub, missing, target));
        assert!(
            e.contains("missing.yaml") && e.contains("nowhere.pgm"),
            "{e}"
        );
    }
    std::fs::copy(
        workspace().join("configs/maps/willow-full-0.10.pgm"),
        dir.0.join("willow.pgm"),
    )
    .unwrap();
    for resolution in ["0", "-0.1"] {
        let name = format!("res{resolution}.yaml");
        let bad = yaml(
            &name,
            &format!("image: willow.pgm\nresolution: {resolution}\n{meta}"),
        );
        let e = fails(args!(
            "grid {} --place room-1 -o {}",
            bad,
            dir.file("g.pgm")
        ));
        assert!(e.contains(&name) && e.contains("resolution"), "{e}");
    }
    // A place the map does not have: the file, the name, a near match and the names it has.
    let map = willow("willow-full-0.10");
    let e = fails(args!(
        "grid {} --place {} -o {}",
        map,
        "room_3",
        dir.file("g.pgm")
    ));
    assert!(
        e.contains("willow-full-0.10.yaml") && e.contains("\"room_3\""),
        "{e}"
    );
    assert!(
        e.contains("did you mean \"room-3\"") && e.contains("room-1, room-2"),
        "{e}"
    );
    let e = fails(args!(
        "train {} --places room-999 -o {}",
        map,
        dir.file("l.bin")
    ));
    assert!(
        e.contains("willow-full-0.10.yaml") && e.contains("room-999"),
        "{e}"
    );
    let e = fails(args!("render {} --place kitchen -o {}", map, out));
    assert!(
        e.contains("willow-full-0.10.yaml") && e.contains("kitchen"),
        "{e}"
    );
    // Buildings outside 2 to 500 rooms, and output names that cannot work.
    for rooms in ["1", "501"] {
        let e = fails(args!(
            "generate --rooms {} -o {}",
            rooms,
            dir.file("b.toml")
        ));
        assert!(
            e.contains(&format!("rooms = {rooms}")) && e.contains("2 to 500"),
            "{e}"
        );
    }
    let e = fails(args!("generate --rooms 5 -o {}", dir.file("b.yaml")));
    assert!(e.contains("b.yaml") && e.contains(".toml"), "{e}");
    let e = fails(args!(
        "generate --rooms 5 -o {} --render {}",
        dir.file("b.toml"),
        dir.file("b.gif")
    ));
    assert!(e.contains("b.gif"), "{e}");
    assert!(
        !dir.0.join("b.toml").exists(),
        "nothing written on a refused command"
    );
}

#[test]
fn the_new_subcommands_explain_their_options() {
    for (sub, options) in [
        (
            "places",
            &[
                "--door-width-m",
                "--min-room-area-m2",
                "--unknown",
                "--tolerance-px",
                "--overlay",
            ][..],
        ),
        (
            "generate",
            &["--rooms", "--seed", "--render", "--corridor-places"][..],
        ),
    ] {
        let out = ok(args!("{} --help", sub));
        for option in options {
            assert!(out.contains(option), "{sub} {option}: {out}");
        }
        assert!(out.contains("[default"), "{sub}: {out}");
    }
}
