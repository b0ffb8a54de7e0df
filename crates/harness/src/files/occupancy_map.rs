//! Reading ROS map_server maps: the YAML (`image`, `resolution`, `origin`, `negate`,
//! `occupied_thresh`, `free_thresh`, and `mode` when present) and the image it names, resolved
//! against the YAML's folder as map_server does. Keys are required as map_server requires them
//! (all but `mode`); other keys are ignored, as map_server ignores them.
//!
//! The YAML is parsed by `yaml-rust2` (a maintained pure-Rust YAML 1.2 parser): map files are
//! written by hand and by tools, with comments, quoting and block or flow lists, so a full
//! parser is safer than a line reader.

use crate::error::{HarnessError, Result};
use crate::files::raster::read_map_image;
use crate::files::toml_file::read_text;
use placelearn_sim::{MapMetadata, MapMode, OccupancyMap};
use std::path::{Path, PathBuf};
use yaml_rust2::{Yaml, YamlLoader};

/// A map_server YAML: its metadata and the image file it names.
#[derive(Debug, Clone, PartialEq)]
pub struct MapYaml {
    /// The checked metadata.
    pub metadata: MapMetadata,
    /// The image file, resolved against the YAML's folder.
    pub image_path: PathBuf,
}

fn number(path: &Path, doc: &Yaml, key: &str) -> Result<f64> {
    let v = &doc[key];
    match v {
        Yaml::BadValue => Err(HarnessError::config(
            path,
            format!("missing key `{key}` (map_server requires it)"),
        )),
        Yaml::Integer(i) => Ok(*i as f64),
        Yaml::Real(_) => v
            .as_f64()
            .ok_or_else(|| HarnessError::config(path, format!("`{key}` is not a number: {v:?}"))),
        other => Err(HarnessError::config(
            path,
            format!("`{key}` must be a number, found {}", describe(other)),
        )),
    }
}

fn describe(v: &Yaml) -> String {
    match v {
        Yaml::String(s) => format!("the text {s:?}"),
        Yaml::Array(a) => format!("a list of {}", a.len()),
        Yaml::Hash(_) => "a table".into(),
        Yaml::Null => "nothing".into(),
        other => format!("{other:?}"),
    }
}

/// Parses map_server YAML text; `path` is the YAML file (for messages and to resolve `image`).
pub fn parse_map_yaml(path: &Path, text: &str) -> Result<MapYaml> {
    let docs = YamlLoader::load_from_str(text).map_err(|e| {
        let m = e.marker();
        HarnessError::Toml {
            path: path.to_path_buf(),
            line: m.line(),
            column: m.col() + 1,
            message: e.info().to_string(),
        }
    })?;
    let doc = docs
        .first()
        .ok_or_else(|| HarnessError::config(path, "the YAML is empty"))?;
    if doc.as_hash().is_none() {
        return Err(HarnessError::config(
            path,
            "a map YAML must be a table of keys (image, resolution, origin, …)",
        ));
    }
    let image = match &doc["image"] {
        Yaml::String(s) if !s.trim().is_empty() => s.trim().to_string(),
        Yaml::BadValue => {
            return Err(HarnessError::config(
                path,
                "missing key `image` (the map's image file)",
            ));
        }
        other => {
            return Err(HarnessError::config(
                path,
                format!(
                    "`image` must name the image file, found {}",
                    describe(other)
                ),
            ));
        }
    };
    let origin = match &doc["origin"] {
        Yaml::Array(items) if items.len() == 3 => {
            let mut o = [0.0; 3];
            for (k, item) in items.iter().enumerate() {
                o[k] = match item {
                    Yaml::Integer(i) => *i as f64,
                    Yaml::Real(_) => item.as_f64().unwrap_or(f64::NAN),
                    other => {
                        return Err(HarnessError::config(
                            path,
                            format!("`origin[{k}]` must be a number, found {}", describe(other)),
                        ));
                    }
                };
            }
            o
        }
        Yaml::BadValue => {
            return Err(HarnessError::config(
                path,
                "missing key `origin` ([x, y, yaw])",
            ));
        }
        other => {
            return Err(HarnessError::config(
                path,
                format!(
                    "`origin` must be a list of 3 numbers [x, y, yaw], found {}",
                    describe(other)
                ),
            ));
        }
    };
    let negate = match &doc["negate"] {
        Yaml::Integer(0) | Yaml::Boolean(false) => false,
        Yaml::Integer(1) | Yaml::Boolean(true) => true,
        Yaml::BadValue => return Err(HarnessError::config(path, "missing key `negate` (0 or 1)")),
        other => {
            return Err(HarnessError::config(
                path,
                format!("`negate` must be 0 or 1, found {}", describe(other)),
            ));
        }
    };
    let mode = match &doc["mode"] {
        Yaml::BadValue => MapMode::Trinary,
        Yaml::String(s) => MapMode::from_name(s.trim()).ok_or_else(|| {
            HarnessError::config(path, format!("`mode` {s:?}: allowed trinary, scale or raw"))
        })?,
        other => {
            return Err(HarnessError::config(
                path,
                format!(
                    "`mode` must be trinary, scale or raw, found {}",
                    describe(other)
                ),
            ));
        }
    };
    let metadata = MapMetadata {
        resolution: number(path, doc, "resolution")?,
        origin,
        negate,
        occupied_thresh: number(path, doc, "occupied_thresh")?,
        free_thresh: number(path, doc, "free_thresh")?,
        mode,
    };
    metadata
        .validate()
        .map_err(|e| HarnessError::config(path, e.to_string()))?;
    let folder = path.parent().unwrap_or(Path::new(""));
    Ok(MapYaml {
        metadata,
        image_path: folder.join(image),
    })
}

/// Reads a map_server YAML and its image into an occupancy map.
pub fn load_occupancy_map(yaml_path: &Path) -> Result<OccupancyMap> {
    let yaml = parse_map_yaml(yaml_path, &read_text(yaml_path)?)?;
    if !yaml.image_path.is_file() {
        return Err(HarnessError::config(
            yaml_path,
            format!(
                "`image` names {}, which does not exist",
                yaml.image_path.display()
            ),
        ));
    }
    let image = read_map_image(&yaml.image_path)?;
    OccupancyMap::from_image(&image, &yaml.metadata)
        .map_err(|e| HarnessError::config(&yaml.image_path, e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "image: w.pgm\nresolution: 0.1\norigin: [-1.5, 2, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

    #[test]
    fn parses_map_server_keys_and_resolves_the_image() {
        let y = parse_map_yaml(Path::new("maps/w.yaml"), GOOD).unwrap();
        assert_eq!(y.image_path, Path::new("maps/w.pgm"));
        assert_eq!(y.metadata.origin, [-1.5, 2.0, 0.0]);
        assert_eq!(y.metadata.mode, MapMode::Trinary);
        let block = "# saved by map_saver\nimage: 'w.png'\nmode: scale\nresolution: 5.0e-2\norigin:\n  - 0\n  - 0\n  - 0\nnegate: true\noccupied_thresh: 0.65\nfree_thresh: 0.25\nextra: ignored\n";
        let y = parse_map_yaml(Path::new("w.yaml"), block).unwrap();
        assert_eq!(
            (y.metadata.mode, y.metadata.negate, y.metadata.resolution),
            (MapMode::Scale, true, 0.05)
        );
    }

    #[test]
    fn bad_yaml_values_name_the_file_and_key() {
        for (text, words) in [
            (
                GOOD.replace("resolution: 0.1", "resolution: 0"),
                "resolution",
            ),
            (
                GOOD.replace("resolution: 0.1", "resolution: -0.1"),
                "resolution",
            ),
            (GOOD.replace("[-1.5, 2, 0.0]", "[.nan, 2, 0.0]"), "origin"),
            (GOOD.replace("[-1.5, 2, 0.0]", "[.inf, 2, 0.0]"), "origin"),
            (GOOD.replace("[-1.5, 2, 0.0]", "[1, 2]"), "origin"),
            (GOOD.replace("negate: 0", "negate: 2"), "negate"),
            (GOOD.replace("image: w.pgm\n", ""), "image"),
            (
                GOOD.replace("free_thresh: 0.196", "free_thresh: 0.9"),
                "free_thresh",
            ),
            (
                GOOD.replace("resolution: 0.1", "resolution: fine"),
                "resolution",
            ),
            (format!("{GOOD}mode: fancy\n"), "mode"),
            ("image: [unclosed\n".to_string(), "m.yaml:"),
        ] {
            let e = parse_map_yaml(Path::new("m.yaml"), &text)
                .unwrap_err()
                .to_string();
            assert!(e.starts_with("m.yaml") && e.contains(words), "{e}");
        }
    }
}
