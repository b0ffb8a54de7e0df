//! `[[places]]` tables written to be edited by hand: a polygon's points wrapped
//! [`POINTS_PER_LINE`] to a line, each place optionally preceded by comment lines. The text
//! parses (as the `places` of any environment file) to exactly the places written: numbers are
//! written in Rust's shortest round-trip form.

use placelearn_sim::{PlaceSpec, PointSpec};
use std::fmt::Write;

/// Points of a polygon per line.
pub const POINTS_PER_LINE: usize = 4;

/// A TOML float that parses back to `v` bit for bit (`3.0`, `-12.345`, `1e-7`).
fn float(v: f64) -> String {
    format!("{v:?}")
}

fn point(p: &PointSpec) -> String {
    format!("[{}, {}]", float(p[0]), float(p[1]))
}

/// A TOML basic string (quoted and escaped).
fn string(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

/// The `[[places]]` tables of `places`, in order, each preceded by its comment lines (`# ` is
/// added to each line of the note), separated by blank lines.
pub fn places_toml(places: &[(PlaceSpec, Option<String>)]) -> String {
    let mut out = String::new();
    for (place, note) in places {
        out.push('\n');
        for line in note.iter().flat_map(|n| n.lines()) {
            let _ = writeln!(out, "# {line}");
        }
        let _ = writeln!(out, "[[places]]\nname = {}", string(&place.name));
        if let Some(points) = &place.polygon {
            out.push_str("polygon = [\n");
            for line in points.chunks(POINTS_PER_LINE) {
                let items: Vec<String> = line.iter().map(point).collect();
                let _ = writeln!(out, "    {},", items.join(", "));
            }
            out.push_str("]\n");
        }
        if let Some(r) = &place.rect {
            let _ = writeln!(
                out,
                "rect = {{ min = {}, max = {} }}",
                point(&r.min),
                point(&r.max)
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use placelearn_sim::RectSpec;
    use serde::Deserialize;

    #[derive(Deserialize)]
    struct Places {
        places: Vec<PlaceSpec>,
    }

    #[test]
    fn wrapped_places_parse_back_to_the_same_places() {
        let ring: Vec<PointSpec> = (0..11)
            .map(|i| {
                let a = i as f64 * 0.571;
                // Millimetres, as `placelearn places` writes them.
                let mm = |v: f64| (v * 1000.0).round() / 1000.0;
                [mm(12.345 * a.cos() - 0.001), mm(3.0 * a.sin())]
            })
            .chain([[3.0, -0.0], [1e-7, 2.0e21]])
            .collect();
        let places = vec![
            (
                PlaceSpec {
                    name: "room-1".into(),
                    polygon: Some(ring.clone()),
                    rect: None,
                },
                Some("unreachable: 0.0 of 4.2 m² joins the rest\nsecond line".into()),
            ),
            (
                PlaceSpec {
                    name: "a \"quoted\" name".into(),
                    polygon: None,
                    rect: Some(RectSpec {
                        min: [0.5, 1.0],
                        max: [2.0, 3.25],
                    }),
                },
                None,
            ),
        ];
        let text = places_toml(&places);
        let back: Places = toml::from_str(&text).unwrap();
        let written: Vec<PlaceSpec> = places.iter().map(|(p, _)| p.clone()).collect();
        assert_eq!(back.places, written, "{text}");
        // 13 points: four lines of at most four points, and every line short.
        let lines: Vec<&str> = text.lines().collect();
        let point_lines = lines.iter().filter(|l| l.starts_with("    [")).count();
        assert_eq!(point_lines, 4, "{text}");
        assert!(lines.iter().all(|l| l.len() < 100), "{text}");
        assert!(
            text.contains(
                "\n# unreachable: 0.0 of 4.2 m² joins the rest\n# second line\n[[places]]\n"
            ),
            "{text}"
        );
    }
}
