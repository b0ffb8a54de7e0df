//! A generated building as a map with its true rooms: the occupancy raster a robot's map of it
//! would be (a pixel is occupied when its centre lies within [`WALL_HALF_THICKNESS_M`] of a
//! wall or inside furniture, unknown outside the building's bounds) and the label image of its
//! rooms (label `k` = room `k` of the layout, label `rooms + 1` = the corridor system, 0 = solid
//! or outside). Both can be written as map_server files (a trinary PGM and its YAML) and a
//! 16-bit PGM label image, the forms the map loaders and label readers read.

use crate::building::BuildingLayout;
use crate::error::{SimError, env_error, invalid};
use crate::occupancy_map::{Occupancy, OccupancyMap};
use crate::place_labels::LabelImage;
use placelearn_grid::Point2;

/// Half the thickness of a rasterised wall, metres.
pub const WALL_HALF_THICKNESS_M: f64 = 0.06;

/// A generated building rasterised, with its true rooms.
#[derive(Debug, Clone, PartialEq)]
pub struct BuildingRaster {
    /// The occupancy map.
    pub map: OccupancyMap,
    /// The true room of each pixel (see the module docs).
    pub truth: LabelImage,
}

fn inside(b: &[f64; 4], p: Point2) -> bool {
    (b[0]..=b[2]).contains(&p.x) && (b[1]..=b[3]).contains(&p.y)
}

/// The building of `layout` rasterised at `resolution_m` (0.01 to 0.5 m per pixel) with a
/// margin of two unknown pixels, and its true rooms.
pub fn rasterise_building(
    layout: &BuildingLayout,
    resolution_m: f64,
) -> Result<BuildingRaster, SimError> {
    if !(resolution_m.is_finite() && (0.01..=0.5).contains(&resolution_m)) {
        return Err(invalid(
            "resolution_m",
            resolution_m,
            "0.01 to 0.5 (metres per pixel)",
        ));
    }
    let env = layout.spec.build()?;
    let (lo, hi) = env.bounds();
    let (w, h) = (
        ((hi.x - lo.x) / resolution_m).ceil() as usize + 4,
        ((hi.y - lo.y) / resolution_m).ceil() as usize + 4,
    );
    let origin = [lo.x - 2.0 * resolution_m, lo.y - 2.0 * resolution_m, 0.0];
    let mut cells = vec![Occupancy::Free; w * h];
    let mut labels = vec![0u32; w * h];
    let corridor_label = layout.rooms.len() as u32 + 1;
    for r in 0..h {
        for c in 0..w {
            let p = Point2::new(
                origin[0] + (c as f64 + 0.5) * resolution_m,
                origin[1] + (h as f64 - r as f64 - 0.5) * resolution_m,
            );
            let i = r * w + c;
            let outside = p.x < lo.x || p.y < lo.y || p.x > hi.x || p.y > hi.y;
            cells[i] = if outside {
                Occupancy::Unknown
            } else if env.clearance(p) < WALL_HALF_THICKNESS_M {
                Occupancy::Occupied
            } else {
                Occupancy::Free
            };
            if cells[i] == Occupancy::Free {
                labels[i] = match layout.rooms.iter().position(|b| inside(b, p)) {
                    Some(k) => k as u32 + 1,
                    None if layout.corridors.iter().any(|b| inside(b, p)) => corridor_label,
                    None => 0,
                };
            }
        }
    }
    Ok(BuildingRaster {
        map: OccupancyMap::from_cells(w, h, resolution_m, origin, cells)?,
        truth: LabelImage {
            width: w,
            height: h,
            labels,
        },
    })
}

/// A map image as a binary PGM in map_server's trinary shades: occupied 0, unknown 205, free
/// 254 (read back with `negate: 0`, `occupied_thresh: 0.65`, `free_thresh: 0.196`).
pub fn map_pgm(map: &OccupancyMap) -> Vec<u8> {
    let mut out = format!("P5\n{} {}\n255\n", map.width(), map.height()).into_bytes();
    out.extend(map.cells().iter().map(|o| match o {
        Occupancy::Occupied => 0u8,
        Occupancy::Unknown => 205,
        Occupancy::Free => 254,
    }));
    out
}

/// The map_server YAML of [`map_pgm`]'s image stored as `image_name` beside it.
pub fn map_yaml(map: &OccupancyMap, image_name: &str) -> String {
    let o = map.origin();
    format!(
        "image: {image_name}\nresolution: {}\norigin: [{}, {}, {}]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
        map.resolution(),
        o[0],
        o[1],
        o[2]
    )
}

/// A label image as a binary 16-bit PGM (the grey value is the label). Errors: a label above
/// 65 535.
pub fn label_pgm(labels: &LabelImage) -> Result<Vec<u8>, SimError> {
    let mut out = format!("P5\n{} {}\n65535\n", labels.width, labels.height).into_bytes();
    for &k in &labels.labels {
        let k = u16::try_from(k).map_err(|_| {
            env_error(
                "label image",
                format!("label {k} does not fit a 16-bit image (at most 65535)"),
            )
        })?;
        out.extend(k.to_be_bytes());
    }
    Ok(out)
}
