//! Environment files built on maps: a TOML that names a map and adds places and furniture,
//! label images (8- and 16-bit PNG, PGM; wrong size refused), generated buildings written as
//! TOML and drawn, and bad input, each a clear error naming the file and the problem.

mod common;

use placelearn_grid::Point2;
use placelearn_harness::files::load_environment;
use placelearn_harness::ops::write_generated_building;
use placelearn_sim::{BuildingParams, RobotSpec, sample_position};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};

/// A 6 m × 4 m two-room map at 0.1 m: walls one pixel thick, a wall at x = 3 m with a 1 m door,
/// unknown outside. Returns the YAML's path.
fn two_room_map(dir: &Path) -> PathBuf {
    let (w, h) = (62usize, 42usize);
    let mut px = Vec::with_capacity(w * h);
    for r in 0..h {
        for c in 0..w {
            let border = c == 0 || r == 0 || c == w - 1 || r == h - 1;
            let wall =
                c == 1 || r == 1 || c == w - 2 || r == h - 2 || (c == 31 && !(16..26).contains(&r));
            px.push(if border {
                205u8
            } else if wall {
                0
            } else {
                254
            });
        }
    }
    let mut pgm = format!("P5\n{w} {h}\n255\n").into_bytes();
    pgm.extend(px);
    std::fs::write(dir.join("rooms.pgm"), pgm).unwrap();
    let yaml = dir.join("rooms.yaml");
    std::fs::write(
        &yaml,
        "image: rooms.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap();
    yaml
}

/// Labels of the two-room map: 1 in the west room, 2 in the east room (interiors only).
fn label_of(c: usize, r: usize) -> u16 {
    if (3..29).contains(&c) && (3..39).contains(&r) {
        1
    } else if (34..59).contains(&c) && (3..39).contains(&r) {
        2
    } else {
        0
    }
}

fn write_png_labels(path: &Path, w: usize, h: usize, sixteen: bool) {
    let mut data = Vec::new();
    for r in 0..h {
        for c in 0..w {
            let k = label_of(c, r);
            if sixteen {
                data.extend(k.to_be_bytes());
            } else {
                data.push(k as u8);
            }
        }
    }
    let file = std::fs::File::create(path).unwrap();
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w as u32, h as u32);
    enc.set_color(png::ColorType::Grayscale);
    enc.set_depth(if sixteen {
        png::BitDepth::Sixteen
    } else {
        png::BitDepth::Eight
    });
    enc.write_header().unwrap().write_image_data(&data).unwrap();
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn a_toml_adds_places_and_furniture_to_a_map() {
    let dir = common::scratch("map-toml");
    two_room_map(&dir);
    let path = write(
        &dir,
        "env.toml",
        "name = \"two rooms\"\nmap = \"rooms.yaml\"\n[[places]]\nname = \"west\"\nrect = { min = [0.3, 0.3], max = [2.9, 3.8] }\n[[obstacles]]\nname = \"crate\"\nrect = { min = [4.0, 1.0], max = [5.0, 2.0] }\n",
    );
    let env = load_environment(&path).unwrap();
    assert_eq!(env.name(), "two rooms");
    assert_eq!(env.places().len(), 1);
    assert_eq!(env.obstacles().len(), 1);
    // A ray east from (3.5, 1.5) meets the crate at x = 4.0; without it the wall at 5.9 m.
    let hit = env.cast_ray(Point2::new(3.5, 1.5), 0.0, 10.0).unwrap();
    assert!((hit.distance_m - 0.5).abs() < 1e-4, "{hit:?}");
    // West from the same point: the inner wall face of the dividing wall, x = 3.2 m.
    let hit = env
        .cast_ray(Point2::new(3.5, 1.0), std::f64::consts::PI, 10.0)
        .unwrap();
    assert!((hit.distance_m - 0.3).abs() < 0.11, "{hit:?}");
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let p = sample_position(&env, &RobotSpec::nomad_200(), &env.places()[0], &mut rng).unwrap();
    assert!(p.x > 0.2 + 0.229 && p.x < 3.1 - 0.229, "{p:?}");
}

#[test]
fn label_images_in_png_8_and_16_bit_and_pgm_become_named_places() {
    let dir = common::scratch("labels");
    two_room_map(&dir);
    write_png_labels(&dir.join("l8.png"), 62, 42, false);
    write_png_labels(&dir.join("l16.png"), 62, 42, true);
    let mut pgm = b"P5\n62 42\n65535\n".to_vec();
    for r in 0..42 {
        for c in 0..62 {
            pgm.extend(label_of(c, r).to_be_bytes());
        }
    }
    std::fs::write(dir.join("l.pgm"), pgm).unwrap();
    for image in ["l8.png", "l16.png", "l.pgm"] {
        let path = write(
            &dir,
            "env.toml",
            &format!(
                "map = \"rooms.yaml\"\n[labels]\nimage = \"{image}\"\nnames = {{ 2 = \"east\" }}\n"
            ),
        );
        let env = load_environment(&path).unwrap();
        let names: Vec<&str> = env.places().iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["place-1", "east"], "{image}");
        let west = &env.places()[0].region;
        assert!(west.contains(Point2::new(1.5, 2.0)) && !west.contains(Point2::new(4.5, 2.0)));
        // The traced region is the labelled pixels: 26 × 36 pixels of 0.01 m².
        assert!(
            (west.signed_area() - 26.0 * 36.0 * 0.01).abs() < 1e-6,
            "{image}: {}",
            west.signed_area()
        );
    }
}

#[test]
fn bad_input_is_a_clear_error_naming_the_file() {
    let dir = common::scratch("bad-maps");
    let yaml = two_room_map(&dir);
    let good = std::fs::read_to_string(&yaml).unwrap();
    let check = |path: &Path, file: &str, words: &[&str]| {
        let e = load_environment(path).unwrap_err().to_string();
        eprintln!("{e}");
        assert!(e.contains(file), "error should name {file}: {e}");
        for w in words {
            assert!(e.contains(w), "error should say {w:?}: {e}");
        }
    };
    // A YAML naming a missing image.
    let p = write(
        &dir,
        "missing.yaml",
        &good.replace("rooms.pgm", "nowhere.pgm"),
    );
    check(&p, "missing.yaml", &["nowhere.pgm", "does not exist"]);
    // Truncated and odd-sized PGMs.
    std::fs::write(dir.join("short.pgm"), b"P5\n62 42\n255\n\x00\x00").unwrap();
    let p = write(&dir, "short.yaml", &good.replace("rooms.pgm", "short.pgm"));
    check(&p, "short.pgm", &["truncated PGM data", "2604 bytes"]);
    let mut long = b"P5\n3 2\n255\n".to_vec();
    long.extend([254u8; 7]);
    std::fs::write(dir.join("long.pgm"), long).unwrap();
    let p = write(&dir, "long.yaml", &good.replace("rooms.pgm", "long.pgm"));
    check(&p, "long.pgm", &["odd-sized PGM data", "6 bytes"]);
    // Resolution ≤ 0 and a non-finite origin.
    for (name, text, key) in [
        (
            "zero.yaml",
            good.replace("resolution: 0.1", "resolution: 0"),
            "resolution",
        ),
        (
            "negative.yaml",
            good.replace("resolution: 0.1", "resolution: -0.05"),
            "resolution",
        ),
        (
            "nan.yaml",
            good.replace("[0.0, 0.0, 0.0]", "[.nan, 0.0, 0.0]"),
            "origin",
        ),
        (
            "inf.yaml",
            good.replace("[0.0, 0.0, 0.0]", "[0.0, -.inf, 0.0]"),
            "origin",
        ),
    ] {
        let p = write(&dir, name, &text);
        check(&p, name, &[key, "allowed"]);
    }
    // An image too large: refused from its header, with an estimate, before any allocation.
    std::fs::write(dir.join("huge.pgm"), b"P5\n200000 100000\n255\n").unwrap();
    let p = write(&dir, "huge.yaml", &good.replace("rooms.pgm", "huge.pgm"));
    check(
        &p,
        "huge.pgm",
        &["200000 × 100000", "MiB", "at most 67108864 pixels"],
    );
    // A label image of another size.
    write_png_labels(&dir.join("small.png"), 40, 42, false);
    let p = write(
        &dir,
        "labels.toml",
        "map = \"rooms.yaml\"\n[labels]\nimage = \"small.png\"\n",
    );
    check(&p, "small.png", &["40 × 42", "62 × 42"]);
    // A place with no free pixel (inside the dividing wall).
    let p = write(
        &dir,
        "solid.toml",
        "map = \"rooms.yaml\"\n[[places]]\nname = \"in-wall\"\nrect = { min = [3.11, 0.5], max = [3.19, 1.0] }\n",
    );
    check(&p, "solid.toml", &["in-wall", "no free map pixel"]);
    // A TOML naming a missing map, and an unknown key.
    let p = write(&dir, "nomap.toml", "map = \"gone.yaml\"\n");
    check(&p, "nomap.toml", &["gone.yaml", "does not exist"]);
    let p = write(
        &dir,
        "typo.toml",
        "map = \"rooms.yaml\"\nsimplify_tolerance = 1\n",
    );
    check(&p, "typo.toml", &["simplify_tolerance"]);
    let p = write(
        &dir,
        "tol.toml",
        "map = \"rooms.yaml\"\nsimplify_tolerance_px = 9\n",
    );
    check(&p, "tol.toml", &["simplify_tolerance_px", "≤ 5"]);
}

#[test]
fn a_generated_building_is_written_reloaded_identically_and_drawn() {
    let dir = common::scratch("generate");
    let params = BuildingParams {
        rooms: 12,
        seed: 3,
        corridor_places: true,
    };
    let (toml_a, png) = (dir.join("a.toml"), dir.join("a.png"));
    let (spec, env) = write_generated_building(&params, &toml_a, Some(&png)).unwrap();
    let toml_b = dir.join("b.toml");
    write_generated_building(&params, &toml_b, None).unwrap();
    assert_eq!(
        std::fs::read(&toml_a).unwrap(),
        std::fs::read(&toml_b).unwrap()
    );
    let reloaded = load_environment(&toml_a).unwrap();
    assert_eq!(reloaded.places().len(), env.places().len());
    assert_eq!(reloaded.walls(), env.walls());
    assert_eq!(spec.places.len(), env.places().len());
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
}
