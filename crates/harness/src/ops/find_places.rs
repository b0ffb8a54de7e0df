//! Places found automatically on a map, written as an environment TOML that names the map
//! (usable directly as an experiment's `environment`) and drawn as a PNG overlay: the library
//! side of `placelearn places MAP.yaml -o places.toml`.

use crate::error::{HarnessError, Result};
use crate::figures::{OverlayLabel, render_room_overlay};
use crate::files::atomic::write_atomic;
use crate::files::map_environment::MapEnvironmentFile;
use crate::files::occupancy_map::load_occupancy_map;
use crate::files::places_toml::places_toml;
use crate::ops::room_checks::{RoomChecks, RoomRow, Unreachable, check_rooms};
use placelearn_sim::{
    EnvironmentSpec, MapGeometryOptions, OccupancyMap, PlaceSpec, RoomSegmentation,
    SegmentationParams, UnknownCells, map_environment, segment_rooms,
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

/// What [`write_automatic_places`] found, checked and wrote.
#[derive(Debug, Clone)]
pub struct WrittenPlaces {
    /// The rooms found.
    pub found: FoundPlaces,
    /// One row per room found, in order, written or not.
    pub rows: Vec<RoomRow>,
    /// Per room, whether the file holds it.
    pub written: Vec<bool>,
}

impl WrittenPlaces {
    /// The rows of the rooms the robot cannot reach.
    pub fn unreachable(&self) -> impl Iterator<Item = &RoomRow> {
        self.rows.iter().filter(|r| !r.reachable())
    }
}

/// The comment above a room kept though the robot cannot reach it.
fn unreachable_comment(row: &RoomRow) -> String {
    format!(
        "unreachable for the robot: {:.1} of {:.1} m² of its free space joins the other rooms\n(kept by --keep-unreachable; a tour that visits it fails)",
        row.reach.main_m2(),
        row.reach.free_m2()
    )
}

/// Finds the rooms of `map_yaml` (see [`find_places`]), checks them ([`check_rooms`]: can the
/// robot of `checks` reach each on the free space tours plan their paths on; shape flags) and
/// writes `toml_out`, an environment file naming the map (by a path relative to `toml_out`'s
/// folder) with one `[[places]]` entry per room written (coordinates rounded to millimetres,
/// points wrapped over lines): every room the robot can reach, and the others too (each under a
/// comment) when `checks.unreachable` is [`Unreachable::Keep`]. Rooms keep the names of the
/// segmentation (`room-k` for its label `k`) whether or not others are dropped. Writes also
/// `overlay_png`, the map with every room found tinted and numbered (the unreachable ones marked
/// so). Both files are replaced atomically.
///
/// Errors, before writing anything, when the robot can reach no room.
pub fn write_automatic_places(
    map_yaml: &Path,
    params: &SegmentationParams,
    tolerance_px: f64,
    checks: &RoomChecks,
    toml_out: &Path,
    overlay_png: &Path,
) -> Result<WrittenPlaces> {
    let found = find_places(map_yaml, params, tolerance_px)?;
    let places = round_mm(&found.places);
    let options = MapGeometryOptions {
        unknown: params.unknown,
        simplify_tolerance_px: tolerance_px,
    };
    let spec = EnvironmentSpec {
        name: "rooms".into(),
        description: String::new(),
        walls: vec![],
        obstacles: vec![],
        places: places.clone(),
    };
    let env = map_environment(&found.map, &options, &spec)
        .map_err(|e| HarnessError::config(map_yaml, e.to_string()))?;
    let rows = check_rooms(&found.map, &found.segmentation, &env, checks)?;
    if !rows.iter().any(RoomRow::reachable) {
        return Err(HarnessError::config(
            map_yaml,
            format!(
                "the robot (radius {} m) cannot stand in any of the {} rooms found, or they are all cut off from one another on a {} m raster: no room to write",
                checks.robot.radius_m,
                rows.len(),
                checks.tour.raster_cell_m
            ),
        ));
    }
    let written: Vec<bool> = rows
        .iter()
        .map(|r| r.reachable() || checks.unreachable == Unreachable::Keep)
        .collect();
    let kept: Vec<(PlaceSpec, Option<String>)> = places
        .into_iter()
        .zip(&rows)
        .zip(&written)
        .filter(|(_, w)| **w)
        .map(|((p, row), _)| (p, (!row.reachable()).then(|| unreachable_comment(row))))
        .collect();
    let folder = match toml_out.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&folder).map_err(|e| HarnessError::io(&folder, e))?;
    let file = MapEnvironmentFile {
        name: None,
        description: format!(
            "{} of {} rooms found automatically ({})",
            kept.len(),
            rows.len(),
            params.describe()
        ),
        map: relative_to(map_yaml, &folder),
        unknown: params.unknown,
        simplify_tolerance_px: tolerance_px,
        labels: None,
        segmentation: None,
        walls: vec![],
        obstacles: vec![],
        places: vec![],
    };
    let body = toml::to_string(&file)
        .map_err(|e| HarnessError::config(toml_out, format!("cannot write TOML: {e}")))?;
    let dropped: Vec<&str> = rows
        .iter()
        .zip(&written)
        .filter(|(_, w)| !**w)
        .map(|(r, _)| r.name.as_str())
        .collect();
    let dropped_line = if dropped.is_empty() {
        String::new()
    } else {
        format!(
            "\n# Left out, as the robot cannot reach them: {}\n# (the other rooms keep their numbers).",
            dropped.join(", ")
        )
    };
    let text = format!(
        "# Places found by `placelearn places` on\n#   {}\n# one per room, from an automatic room segmentation of the free space\n# ({}).{dropped_line}\n{body}{}",
        map_yaml.display(),
        params.describe(),
        places_toml(&kept)
    );
    write_atomic(toml_out, text.as_bytes())?;
    let names: Vec<OverlayLabel> = found
        .segmentation
        .rooms
        .iter()
        .zip(&rows)
        .map(|(r, row)| {
            let mark = if row.reachable() { "" } else { " unreachable" };
            (format!("{}{mark}", r.label), r.centre_pixel)
        })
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
    Ok(WrittenPlaces {
        found,
        rows,
        written,
    })
}
