//! `placelearn places`: find the rooms of a ROS map_server map automatically and write them as
//! an environment TOML that names the map, with a PNG overlay of the rooms on the map.

use crate::output_path::{as_flag, as_named_flag, check_extension, check_image_extension};
use anyhow::{Result, bail};
use clap::{Args, ValueEnum};
use placelearn_harness::{
    HarnessError,
    files::{load_environment, load_occupancy_map, load_toml, read_label_image},
    ops::{RoomChecks, RoomRow, Unreachable, room_table, write_automatic_places},
    settings::Settings,
};
use placelearn_sim::{
    MATCH_IOU, MapGeometryOptions, SegmentationMethod, SegmentationParams, UnknownCells,
    check_truth_size, score_segmentation,
};
use std::path::PathBuf;

/// What unknown pixels of the map are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum UnknownArg {
    /// Solid: rooms stop at unexplored space, and so do the traced walls
    Obstacle,
    /// Free space
    Free,
}

impl From<UnknownArg> for UnknownCells {
    fn from(u: UnknownArg) -> Self {
        match u {
            UnknownArg::Obstacle => UnknownCells::Obstacle,
            UnknownArg::Free => UnknownCells::Free,
        }
    }
}

/// How rooms are told apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Doors are the short constrictions of the free space, of any width (no tuning)
    Auto,
    /// Doors are the gaps at most --door-width-m wide
    DoorWidth,
    /// Gaps at most --door-width-m wide as door-width finds them, wider openings as auto does,
    /// then the pieces of one corridor joined
    TwoScale,
}

impl From<MethodArg> for SegmentationMethod {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Auto => SegmentationMethod::Auto,
            MethodArg::DoorWidth => SegmentationMethod::DoorWidth,
            MethodArg::TwoScale => SegmentationMethod::TwoScale,
        }
    }
}

/// Options of `places`.
#[derive(Debug, Args)]
pub struct PlacesArgs {
    /// The map: a ROS map_server YAML (image, resolution, origin, negate, occupied_thresh,
    /// free_thresh) whose PGM or PNG image lies beside it, e.g. configs/maps/willow-full-0.10.yaml
    pub map: PathBuf,
    /// Output environment file (.toml): names the map by a path relative to its own folder and
    /// lists one place per room (room-1, room-2, … numbered north-west first); usable wherever
    /// an environment file is (`environment = "places.toml"`)
    #[arg(short, long, value_name = "FILE.toml")]
    pub output: PathBuf,
    /// The map with the rooms tinted and numbered, PNG (or SVG) [default: the --output file with
    /// the extension .png]
    #[arg(long, value_name = "FILE.png")]
    pub overlay: Option<PathBuf>,
    /// How rooms are told apart: door-width (gaps at most --door-width-m wide), auto (short
    /// constrictions of the free space, of any width) or two-scale (door-width's doors, auto's
    /// wider ones, corridor pieces joined); none meets recall and precision 0.9 on the real
    /// Willow floor yet (docs/DECISIONS.md §11) [default: door-width]
    #[arg(long, value_enum)]
    pub method: Option<MethodArg>,
    /// With door-width and two-scale: the widest gap that separates two rooms, metres, 0.3 to 5
    /// (free space narrower than this, a door, splits the rooms it joins) [default: 1]
    #[arg(long, value_name = "W", allow_negative_numbers = true)]
    pub door_width_m: Option<f64>,
    /// Rooms smaller than this, square metres, 0 to 10000, merge into the neighbour they share
    /// the longest border with (or are dropped when they touch none)
    #[arg(long, value_name = "A", allow_negative_numbers = true, default_value_t = SegmentationParams::default().min_room_area_m2)]
    pub min_room_area_m2: f64,
    /// What unknown pixels are: obstacle (walls are often only the edge between free and
    /// unknown) or free
    #[arg(long, value_enum, default_value_t = UnknownArg::Obstacle)]
    pub unknown: UnknownArg,
    /// Douglas–Peucker tolerance of the room outlines (and of the walls traced when the file is
    /// loaded), pixels, 0 to 5 (0 keeps the exact pixel outline)
    #[arg(long, value_name = "T", allow_negative_numbers = true, default_value_t = MapGeometryOptions::default().simplify_tolerance_px)]
    pub tolerance_px: f64,
    /// A label image of the map's size with the true rooms (PGM or PNG: the grey value or
    /// palette index is the room, 0 none): prints recall, precision and mean IoU of the rooms
    /// found, matched one-to-one at IoU ≥ 0.5
    #[arg(long, value_name = "LABELS.png")]
    pub truth: Option<PathBuf>,
    /// Write the rooms the robot cannot reach too, each under a comment saying so [default:
    /// leave them out; the other rooms keep their names]. A room is reachable when at least
    /// half its free space (for the robot's disc) joins the main free space, on the raster
    /// `placelearn tour` plans its paths on
    #[arg(long)]
    pub keep_unreachable: bool,
    /// Settings file whose `[robot]` (radius_m) and `[tour]` (raster_cell_m) tables are those of
    /// the tours that will run on the rooms, as `placelearn tour --settings` reads them
    /// [default: the Nomad 200, radius 0.229 m; a raster of 0.1 m]
    #[arg(long, value_name = "FILE")]
    pub settings: Option<PathBuf>,
}

/// Runs `places`.
pub fn run(args: &PlacesArgs) -> Result<()> {
    if args.map.extension().is_some_and(|e| {
        ["pgm", "png"]
            .iter()
            .any(|image| e.eq_ignore_ascii_case(image))
    }) {
        bail!(
            "{} is the map's image: pass the map_server .yaml beside it (it names the image and gives the resolution and origin), e.g. {}",
            args.map.display(),
            args.map.with_extension("yaml").display()
        );
    }
    check_extension(&args.output, "--output", &["toml"])?;
    let overlay = args
        .overlay
        .clone()
        .unwrap_or_else(|| args.output.with_extension("png"));
    check_image_extension(&overlay, "--overlay")?;
    if overlay == args.output {
        bail!(
            "--overlay {} is the --output file: give another file name",
            overlay.display()
        );
    }
    let params = SegmentationParams {
        method: SegmentationMethod::implied(
            args.method.map(Into::into),
            args.door_width_m.is_some(),
        ),
        door_width_m: args
            .door_width_m
            .unwrap_or(SegmentationParams::default().door_width_m),
        min_room_area_m2: args.min_room_area_m2,
        unknown: args.unknown.into(),
    };
    params.validate().map_err(as_flag)?;
    MapGeometryOptions {
        unknown: params.unknown,
        simplify_tolerance_px: args.tolerance_px,
    }
    .validate()
    .map_err(|e| as_named_flag(e, "--tolerance-px"))?;
    // Read before anything is written, so that an unreadable truth file leaves no output behind.
    let truth = args.truth.as_deref().map(read_label_image).transpose()?;
    if let (Some(truth), Some(path)) = (&truth, &args.truth) {
        let map = load_occupancy_map(&args.map)?;
        check_truth_size(truth, map.width(), map.height())
            .map_err(|e| anyhow::anyhow!("--truth {}: {e}", path.display()))?;
    }
    let checks = room_checks(args)?;
    let written = write_automatic_places(
        &args.map,
        &params,
        args.tolerance_px,
        &checks,
        &args.output,
        &overlay,
    )?;
    let found = &written.found;
    // The file just written must load as an environment: walls traced, every place valid.
    let env = load_environment(&args.output)?;
    let areas: Vec<f64> = found.segmentation.rooms.iter().map(|r| r.area_m2).collect();
    let (smallest, largest) = areas.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &a| {
        (lo.min(a), hi.max(a))
    });
    let free_m2 = found
        .map
        .cells()
        .iter()
        .filter(|&&o| !params.unknown.is_solid(o))
        .count() as f64
        * found.map.resolution()
        * found.map.resolution();
    let in_rooms_m2: f64 = areas.iter().sum();
    let sizes = if areas.is_empty() {
        String::new()
    } else {
        format!(
            ", {smallest:.1} to {largest:.1} m², covering {in_rooms_m2:.0} of {free_m2:.0} m² of free space"
        )
    };
    print!("{}", room_table(&written.rows));
    let unreachable: Vec<String> = written
        .unreachable()
        .map(RoomRow::unreachable_note)
        .collect();
    if !unreachable.is_empty() {
        eprintln!(
            "warning: {} of {} rooms cannot be reached by the robot (radius {} m, on the {} m raster placelearn tour plans its paths on): {}; {}",
            unreachable.len(),
            written.rows.len(),
            checks.robot.radius_m,
            checks.tour.raster_cell_m,
            unreachable.join(", "),
            match checks.unreachable {
                Unreachable::Drop => format!(
                    "left out of {} (the other rooms keep their names; --keep-unreachable writes them, marked)",
                    args.output.display()
                ),
                Unreachable::Keep => format!(
                    "written to {} under a comment (--keep-unreachable): a tour that visits one fails",
                    args.output.display()
                ),
            }
        );
    }
    println!(
        "found {} rooms in {} ({}{sizes}); wrote {} ({} places, {} wall segments) and {}",
        found.segmentation.rooms.len(),
        args.map.display(),
        params.describe(),
        args.output.display(),
        env.places().len(),
        env.walls().len(),
        overlay.display()
    );
    if let (Some(truth), Some(path)) = (truth, &args.truth) {
        let score = score_segmentation(&found.segmentation.labels, &truth)
            .map_err(|e| anyhow::anyhow!("--truth {}: {e}", path.display()))?;
        println!(
            "against {}: {} true rooms, {} found, {} matched at IoU ≥ {MATCH_IOU}: recall {:.3}, precision {:.3}, mean IoU of matched rooms {}",
            path.display(),
            score.truth_rooms,
            score.found_rooms,
            score.matches.len(),
            score.recall(),
            score.precision(),
            score
                .mean_iou()
                .map_or("– (none matched)".to_string(), |m| format!("{m:.3}"))
        );
    }
    Ok(())
}

/// The robot and tour raster of `--settings` (or the defaults), and what to do with rooms the
/// robot cannot reach.
fn room_checks(args: &PlacesArgs) -> Result<RoomChecks> {
    let settings: Settings = match &args.settings {
        Some(path) => load_toml(path)?,
        None => Settings::default(),
    };
    let checked = |error| HarnessError::Settings {
        path: args.settings.clone(),
        error: Box::new(error),
    };
    let simulation = settings.check_simulation().map_err(checked)?;
    settings.tour.check().map_err(checked)?;
    Ok(RoomChecks {
        robot: *simulation.robot(),
        tour: settings.tour,
        unreachable: if args.keep_unreachable {
            Unreachable::Keep
        } else {
            Unreachable::Drop
        },
    })
}
