//! `placelearn generate`: write a generated office floor (corridors, rooms of varied sizes on
//! both sides, doors, furniture, one place per room) as an environment TOML, and optionally draw
//! it.

use crate::output_path::{check_extension, check_image_extension};
use anyhow::Result;
use clap::Args;
use placelearn_harness::ops::write_generated_building;
use placelearn_sim::BuildingParams;
use std::path::PathBuf;

/// Options of `generate`.
#[derive(Debug, Args)]
pub struct GenerateArgs {
    /// Number of rooms, 2 to 500, one place each (room-1, room-2, …: band by band from the
    /// south, the south row of a band before its north row, west to east); up to 20 rooms share
    /// one corridor, more add corridors joined by a spine along the west side
    #[arg(long, value_name = "N")]
    pub rooms: usize,
    /// Seed of the layout: the same seed and options give the same file, byte for byte
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output environment file (.toml)
    #[arg(short, long, value_name = "FILE.toml")]
    pub output: PathBuf,
    /// Also draw the building with its places, PNG or SVG by the extension
    #[arg(long, value_name = "FILE.png")]
    pub render: Option<PathBuf>,
    /// Also make places of the corridors (corridor-B-J, each band's corridor cut into pieces of
    /// about 8 m)
    #[arg(long)]
    pub corridor_places: bool,
}

/// Runs `generate`.
pub fn run(args: &GenerateArgs) -> Result<()> {
    check_extension(&args.output, "--output", &["toml"])?;
    if let Some(render) = &args.render {
        check_image_extension(render, "--render")?;
    }
    let params = BuildingParams {
        rooms: args.rooms,
        seed: args.seed,
        corridor_places: args.corridor_places,
    };
    let (spec, env) = write_generated_building(&params, &args.output, args.render.as_deref())?;
    let (lo, hi) = env.bounds();
    let mut written = vec![args.output.display().to_string()];
    written.extend(args.render.iter().map(|r| r.display().to_string()));
    println!(
        "generated \"{}\": {} rooms, {} places, {} pieces of furniture, {} wall segments, {:.1} × {:.1} m; wrote {}",
        spec.name,
        args.rooms,
        env.places().len(),
        env.obstacles().len(),
        env.walls().len(),
        hi.x - lo.x,
        hi.y - lo.y,
        written.join(" and ")
    );
    Ok(())
}
