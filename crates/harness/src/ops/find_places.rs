//! Places found automatically on a map, written as an environment TOML that names the map
//! (usable directly as an experiment's `environment`) and drawn as a PNG overlay: the library
//! side of `placelearn places MAP.yaml -o places.toml`.

use crate::error::{HarnessError, Result};
use crate::figures::{OverlayLabel, render_room_overlay};
use crate::files::atomic::write_atomic;
use crate::files::map_environment::MapEnvironmentFile;
use crate::files::occupancy_map::load_occupancy_map;
use placelearn_sim::{
    OccupancyMap, PlaceSpec, RoomSegmentation, SegmentationParams, UnknownCells, segment_rooms,
};
use std::path::{Component, Path, PathBuf};

/// What [`write_automatic_places`] found and wrote.
#[derive(Debug, Clone)]
pub struct FoundPlaces {
    /// The map.
    pub map: OccupancyMap,
    /// The rooms with their label raster.
    pub segmentation: RoomSegmentation,
    /// The rooms as places (`room-1`, …), polygons in metres.
    pub places: Vec<PlaceSpec>,
}

/// Segments the map of `map_yaml` into rooms and traces them as places, outlines simplified
/// within `tolerance_px` pixels.
pub fn find_places(
    map_yaml: &Path,
    params: &SegmentationParams,
    tolerance_px: f64,
) -> Result<FoundPlaces> {
    let map = load_occupancy_map(map_yaml)?;
    let segmentation = segment_rooms(&map, params)
        .map_err(|e| HarnessError::config(map_yaml, format!("segmentation: {e}")))?;
    let places = segmentation
        .places(&map, tolerance_px)
        .map_err(|e| HarnessError::config(map_yaml, e.to_string()))?;
    Ok(FoundPlaces {
        map,
        segmentation,
        places,
    })
}

/// `target` relative to the folder `from` when both resolve on disk and share a folder below the
/// root, else `target` made absolute (or as given).
fn relative_to(target: &Path, from: &Path) -> PathBuf {
    let (Ok(t), Ok(f)) = (target.canonicalize(), from.canonicalize()) else {
        return std::path::absolute(target).unwrap_or_else(|_| target.to_path_buf());
    };
    let (tc, fc): (Vec<Component>, Vec<Component>) =
        (t.components().collect(), f.components().collect());
    let common = tc.iter().zip(&fc).take_while(|(a, b)| a == b).count();
    // Sharing no folder but the root (or drive): the absolute path reads better than ../../..
    if common <= 1 {
        return t;
    }
    let mut out = PathBuf::new();
    for _ in common..fc.len() {
        out.push("..");
    }
    for c in &tc[common..] {
        out.push(c);
    }
    out
}

fn round_mm(places: &[PlaceSpec]) -> Vec<PlaceSpec> {
    let mm = |v: f64| (v * 1000.0).round() / 1000.0;
    places
        .iter()
        .map(|p| PlaceSpec {
            polygon: p
                .polygon
                .as_ref()
                .map(|pts| pts.iter().map(|q| [mm(q[0]), mm(q[1])]).collect()),
            ..p.clone()
        })
        .collect()
}

/// Finds the rooms of `map_yaml` (see [`find_places`]) and writes `toml_out`, an environment
/// file naming the map (by a path relative to `toml_out`'s folder) with one `[[places]]` entry
/// per room (coordinates rounded to millimetres), and `overlay_png`, the map with the rooms
/// tinted and named. Both files are replaced atomically.
pub fn write_automatic_places(
    map_yaml: &Path,
    params: &SegmentationParams,
    tolerance_px: f64,
    toml_out: &Path,
    overlay_png: &Path,
) -> Result<FoundPlaces> {
    let found = find_places(map_yaml, params, tolerance_px)?;
    let folder = match toml_out.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&folder).map_err(|e| HarnessError::io(&folder, e))?;
    let file = MapEnvironmentFile {
        name: None,
        description: format!(
            "{} rooms found automatically ({})",
            found.places.len(),
            params.describe()
        ),
        map: relative_to(map_yaml, &folder),
        unknown: params.unknown,
        simplify_tolerance_px: tolerance_px,
        labels: None,
        segmentation: None,
        walls: vec![],
        obstacles: vec![],
        places: round_mm(&found.places),
    };
    let body = toml::to_string(&file)
        .map_err(|e| HarnessError::config(toml_out, format!("cannot write TOML: {e}")))?;
    let text = format!(
        "# Places found by `placelearn places` on {}: one per room, from an automatic room\n# segmentation of the free space ({}).\n{body}",
        map_yaml.display(),
        params.describe()
    );
    write_atomic(toml_out, text.as_bytes())?;
    let names: Vec<OverlayLabel> = found
        .segmentation
        .rooms
        .iter()
        .map(|r| (r.label.to_string(), r.centre_pixel))
        .collect();
    let title = format!(
        "{}: {} rooms ({})",
        map_yaml.file_name().unwrap_or_default().to_string_lossy(),
        found.segmentation.rooms.len(),
        params.describe()
    );
    let unknown: UnknownCells = params.unknown;
    render_room_overlay(
        &found.map,
        unknown,
        &found.segmentation.labels,
        &names,
        &title,
        overlay_png,
    )?;
    Ok(found)
}
