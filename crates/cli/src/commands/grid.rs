//! `placelearn grid`: build an evidence grid at a pose and export it as PGM + YAML and PNG.

use crate::sim_args::{SimArgs, StrategyArg};
use crate::site::{SiteArgs, simulate_site};
use anyhow::{Result, bail};
use clap::Args;
use placelearn_grid::export::{map_server_yaml, to_pgm};
use placelearn_harness::figures::render_grid_png;
use placelearn_harness::files::{load_environment, write_atomic};
use std::path::PathBuf;

/// Options of `grid`.
#[derive(Debug, Args)]
pub struct GridArgs {
    /// Environment: a TOML file (configs/office.toml, one written by `placelearn generate` or
    /// `placelearn places`, or one naming a map), or a bare ROS map_server map
    /// (configs/maps/willow-full-0.10.yaml; its places are found automatically: room-1, …)
    pub environment: PathBuf,
    #[command(flatten)]
    pub site: SiteArgs,
    /// Output PGM image (dark = occupied); its ROS map_server YAML is written beside it with the
    /// extension .yaml, and a PNG with the extension .png
    #[arg(short, long, value_name = "FILE.pgm")]
    pub output: PathBuf,
    /// Pixels per grid cell in the PNG, 1 to 64
    #[arg(long, default_value_t = 4, value_name = "PX")]
    pub scale: u32,
    /// Do not write the PNG
    #[arg(long)]
    pub no_png: bool,
    /// Sensing strategy [default: one, or the settings file's strategy.positions]
    #[arg(long, value_enum)]
    pub strategy: Option<StrategyArg>,
    #[command(flatten)]
    pub sim: SimArgs,
}

/// Runs `grid`.
pub fn run(args: &GridArgs) -> Result<()> {
    let settings = args.sim.settings(args.strategy)?;
    if !(1..=64).contains(&args.scale) {
        bail!(
            "invalid --scale {}: allowed range is 1 to 64 pixels per cell",
            args.scale
        );
    }
    if args.output.extension().is_none_or(|e| e != "pgm") {
        bail!(
            "invalid --output {}: the grid file must end in .pgm (the .yaml and .png go beside it)",
            args.output.display()
        );
    }
    let env = load_environment(&args.environment)?;
    let site = args.site.resolve(&env, &args.environment, &settings)?;
    let (grid, plan) = simulate_site(&env, &settings, args.sim.seed, &site)?;
    let positions = plan.positions;
    let pgm = &args.output;
    let yaml = pgm.with_extension("yaml");
    let image_name = pgm
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    write_atomic(pgm, &to_pgm(&grid))?;
    write_atomic(&yaml, map_server_yaml(&grid, &image_name).as_bytes())?;
    let mut written = vec![pgm.display().to_string(), yaml.display().to_string()];
    if !args.no_png {
        let png = pgm.with_extension("png");
        render_grid_png(&grid, &png, args.scale)?;
        written.push(png.display().to_string());
    }
    let at: Vec<String> = positions
        .iter()
        .map(|p| format!("({:.3}, {:.3})", p.x, p.y))
        .collect();
    println!(
        "grid {} × {} cells of {} m centred at {} m, scanned from {} m ({} cells touched); wrote {}",
        grid.rows(),
        grid.cols(),
        grid.geometry().cell_m,
        at[0],
        at.join(" and "),
        grid.touched_cells(),
        written.join(", ")
    );
    Ok(())
}
