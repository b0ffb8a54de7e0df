//! Environments built on an occupancy map: a bare map_server YAML, or an environment TOML that
//! names a map and adds places, furniture and walls.
//!
//! ```toml
//! name = "willow"                       # optional: the map file's stem
//! map = "maps/willow-full-0.10.yaml"    # relative to this file's folder
//! unknown = "obstacle"                  # or "free" (default obstacle)
//! simplify_tolerance_px = 1.0           # wall simplification, pixels (default 1)
//!
//! [labels]                              # places from a label image of the map's size
//! image = "willow-labels.png"           # 0 = no place, k = place k
//! names = { 1 = "kitchen", 4 = "lab" }  # optional; others are "place-k"
//!
//! [segmentation]                        # places found automatically (room-1, room-2, …)
//! method = "door-width"                 # the default; or "auto" (doors as short constrictions)
//! min_room_area_m2 = 2.0
//!
//! [[places]]                            # and/or polygons, as in any environment file
//! name = "corridor"
//! rect = { min = [10.0, 20.0], max = [14.0, 22.0] }
//!
//! [[obstacles]]                         # furniture added to the map
//! rect = { min = [11.0, 20.5], max = [11.6, 21.0] }
//! ```
//!
//! Places are listed in that order: `[[places]]`, then label places, then automatic ones. A bare
//! YAML gets automatic places with the default segmentation parameters.

use crate::error::{HarnessError, Result};
use crate::files::occupancy_map::load_occupancy_map;
use crate::files::raster::read_label_image;
use crate::files::toml_file::{parse_toml, read_text};
use placelearn_sim::{
    Environment, EnvironmentSpec, MapGeometryOptions, PlaceSpec, SegmentationMethod,
    SegmentationParams, ShapeSpec, UnknownCells, WallSpec, map_environment, places_from_labels,
    segment_rooms,
};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn default_tolerance() -> f64 {
    MapGeometryOptions::default().simplify_tolerance_px
}

fn is_default_tolerance(t: &f64) -> bool {
    *t == default_tolerance()
}

fn is_default_unknown(u: &UnknownCells) -> bool {
    *u == UnknownCells::default()
}

/// An environment TOML that names an occupancy map (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapEnvironmentFile {
    /// The environment's name; the map file's stem when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Free-text description.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// The map_server YAML, relative to this file's folder.
    pub map: PathBuf,
    /// Whether unknown pixels are solid or free.
    #[serde(default, skip_serializing_if = "is_default_unknown")]
    pub unknown: UnknownCells,
    /// Douglas–Peucker tolerance of the traced walls and place outlines, pixels.
    #[serde(
        default = "default_tolerance",
        skip_serializing_if = "is_default_tolerance"
    )]
    pub simplify_tolerance_px: f64,
    /// Places from a label image.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub labels: Option<LabelsSpec>,
    /// Places found by automatic room segmentation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub segmentation: Option<SegmentationSpec>,
    /// Extra walls.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub walls: Vec<WallSpec>,
    /// Furniture added to the map.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<ShapeSpec>,
    /// Place polygons.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub places: Vec<PlaceSpec>,
}

/// A label image and optional names of its labels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LabelsSpec {
    /// The label image (PGM or PNG, the map's size), relative to the environment file.
    pub image: PathBuf,
    /// Names by label number (`{ 1 = "kitchen" }`); unnamed labels are `place-k`.
    #[serde(default)]
    pub names: BTreeMap<String, String>,
}

/// The automatic room segmentation's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SegmentationSpec {
    /// How rooms are told apart; absent: `door-width` when `door_width_m` is given, else the
    /// default method, `door-width` too ([`SegmentationMethod::implied`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub method: Option<SegmentationMethod>,
    /// The widest gap that separates two rooms by its width alone, metres (`door-width` and
    /// `two-scale`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub door_width_m: Option<f64>,
    /// Rooms smaller than this merge into a neighbour, square metres.
    pub min_room_area_m2: f64,
}

impl Default for SegmentationSpec {
    fn default() -> Self {
        Self {
            method: None,
            door_width_m: None,
            min_room_area_m2: SegmentationParams::default().min_room_area_m2,
        }
    }
}

impl SegmentationSpec {
    /// The simulator's parameters with the unknown-pixel policy `unknown`.
    pub fn params(&self, unknown: UnknownCells) -> SegmentationParams {
        let d = SegmentationParams::default();
        SegmentationParams {
            method: SegmentationMethod::implied(self.method, self.door_width_m.is_some()),
            door_width_m: self.door_width_m.unwrap_or(d.door_width_m),
            min_room_area_m2: self.min_room_area_m2,
            unknown,
        }
    }
}

/// True for a file name ending in `.yaml` or `.yml`: a bare map_server map.
pub fn is_map_yaml(path: &Path) -> bool {
    path.extension()
        .map(|e| e.eq_ignore_ascii_case("yaml") || e.eq_ignore_ascii_case("yml"))
        .unwrap_or(false)
}

/// The map file's stem, as an environment name.
fn stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "map".into())
}

/// Loads a map-based environment if `path` is one (a `.yaml`/`.yml` map, or a TOML with a
/// `map` key); `Ok(None)` for any other file, including a malformed TOML (whose errors the
/// ordinary environment loader reports).
pub fn load_if_map_environment(path: &Path) -> Result<Option<Environment>> {
    if is_map_yaml(path) {
        return load_bare_map(path).map(Some);
    }
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(None);
    };
    match text.parse::<toml::Table>() {
        Ok(table) if table.contains_key("map") => {
            let file: MapEnvironmentFile = parse_toml(path, &text)?;
            load_map_environment(path, &file).map(Some)
        }
        _ => Ok(None),
    }
}

/// A bare map_server map as an environment, named by its file's stem, with places found by
/// automatic room segmentation (default parameters, unknown pixels solid).
pub fn load_bare_map(yaml_path: &Path) -> Result<Environment> {
    let file = MapEnvironmentFile {
        name: None,
        description: String::new(),
        map: PathBuf::from(yaml_path.file_name().unwrap_or_default()),
        unknown: UnknownCells::default(),
        simplify_tolerance_px: default_tolerance(),
        labels: None,
        segmentation: Some(SegmentationSpec::default()),
        walls: vec![],
        obstacles: vec![],
        places: vec![],
    };
    load_map_environment(yaml_path, &file)
}

/// Builds the environment `file` describes; `path` is the file it came from (its folder
/// resolves `map` and `labels.image`, and errors name it).
pub fn load_map_environment(path: &Path, file: &MapEnvironmentFile) -> Result<Environment> {
    let folder = path.parent().unwrap_or(Path::new(""));
    let map_path = folder.join(&file.map);
    if !map_path.is_file() {
        return Err(HarnessError::config(
            path,
            format!(
                "map = {:?}: {} does not exist",
                file.map,
                map_path.display()
            ),
        ));
    }
    let map = load_occupancy_map(&map_path)?;
    let options = MapGeometryOptions {
        unknown: file.unknown,
        simplify_tolerance_px: file.simplify_tolerance_px,
    };
    options
        .validate()
        .map_err(|e| HarnessError::config(path, e.to_string()))?;
    let mut places = file.places.clone();
    if let Some(labels) = &file.labels {
        let image_path = folder.join(&labels.image);
        let image = read_label_image(&image_path)?;
        let mut names = BTreeMap::new();
        for (k, name) in &labels.names {
            let label: u32 = k.trim().parse().map_err(|_| {
                HarnessError::config(
                    path,
                    format!("labels.names: key {k:?} is not a label number (1, 2, …)"),
                )
            })?;
            names.insert(label, name.clone());
        }
        places.extend(
            places_from_labels(&map, &image, &names, "place", options.simplify_tolerance_px)
                .map_err(|e| HarnessError::config(&image_path, e.to_string()))?,
        );
    }
    if let Some(seg) = &file.segmentation {
        let rooms = segment_rooms(&map, &seg.params(file.unknown))
            .map_err(|e| HarnessError::config(path, format!("segmentation: {e}")))?;
        places.extend(
            rooms
                .places(&map, options.simplify_tolerance_px)
                .map_err(|e| HarnessError::config(path, e.to_string()))?,
        );
    }
    let extras = EnvironmentSpec {
        name: file.name.clone().unwrap_or_else(|| stem(&map_path)),
        description: file.description.clone(),
        walls: file.walls.clone(),
        obstacles: file.obstacles.clone(),
        places,
    };
    map_environment(&map, &options, &extras).map_err(|e| HarnessError::config(path, e.to_string()))
}

/// Reads a map-based environment TOML.
pub fn read_map_environment_file(path: &Path) -> Result<MapEnvironmentFile> {
    parse_toml(path, &read_text(path)?)
}
