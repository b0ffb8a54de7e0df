//! Grid images: 8-bit PGM (dark = occupied, as ROS map_server reads it) with its map_server YAML.

use crate::error::GridError;
use crate::evidence_grid::EvidenceGrid;

/// Grey level of a cell: 255 (white) for certainly empty, 0 (black) for certainly occupied,
/// about 128 at the prior.
pub fn grey_level(probability: f32) -> u8 {
    ((1.0 - probability) * 255.0).round().clamp(0.0, 255.0) as u8
}

/// Row-major grey levels of the grid, row 0 (north) first.
pub fn grey_image(grid: &EvidenceGrid) -> Vec<u8> {
    grid.log_odds()
        .iter()
        .map(|&l| grey_level(crate::evidence_grid::probability_from_log_odds(l)))
        .collect()
}

/// The grid as a binary PGM (P5) image.
pub fn to_pgm(grid: &EvidenceGrid) -> Vec<u8> {
    let mut out = format!("P5\n{} {}\n255\n", grid.cols(), grid.rows()).into_bytes();
    out.extend(grey_image(grid));
    out
}

/// A decoded PGM image: width, height and row-major grey levels.
#[derive(Debug, Clone, PartialEq)]
pub struct PgmImage {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Row-major grey levels scaled to 0–255.
    pub pixels: Vec<u8>,
}

/// Decodes a binary (P5) or ASCII (P2) PGM image with maxval ≤ 255.
pub fn parse_pgm(bytes: &[u8]) -> Result<PgmImage, GridError> {
    let err = |m: &str| GridError::Decode(m.to_string());
    let mut pos = 0usize;
    let mut token = || -> Result<String, GridError> {
        loop {
            while pos < bytes.len() && bytes[pos].is_ascii_whitespace() {
                pos += 1;
            }
            if pos < bytes.len() && bytes[pos] == b'#' {
                while pos < bytes.len() && bytes[pos] != b'\n' {
                    pos += 1;
                }
                continue;
            }
            break;
        }
        let start = pos;
        while pos < bytes.len() && !bytes[pos].is_ascii_whitespace() {
            pos += 1;
        }
        if start == pos {
            return Err(GridError::Decode("truncated PGM header".into()));
        }
        Ok(String::from_utf8_lossy(&bytes[start..pos]).into_owned())
    };
    let magic = token()?;
    let num = |s: String| {
        s.parse::<usize>()
            .map_err(|_| GridError::Decode(format!("bad number {s:?}")))
    };
    let width = num(token()?)?;
    let height = num(token()?)?;
    let maxval = num(token()?)?;
    if width == 0 || height == 0 || width.saturating_mul(height) > crate::grid_geometry::MAX_CELLS {
        return Err(err("image size out of range"));
    }
    if maxval == 0 || maxval > 255 {
        return Err(err("only 8-bit PGM (maxval 1–255) is supported"));
    }
    let scale = |v: usize| ((v * 255 + maxval / 2) / maxval) as u8;
    let n = width * height;
    let pixels = match magic.as_str() {
        "P5" => {
            let data = bytes
                .get(pos + 1..pos + 1 + n)
                .ok_or_else(|| err("truncated PGM data"))?;
            data.iter()
                .map(|&v| scale((v as usize).min(maxval)))
                .collect()
        }
        "P2" => {
            let mut px = Vec::with_capacity(n);
            for _ in 0..n {
                px.push(scale(num(token()?)?.min(maxval)));
            }
            px
        }
        other => {
            return Err(GridError::Decode(format!(
                "not a PGM image (magic {other:?})"
            )));
        }
    };
    Ok(PgmImage {
        width,
        height,
        pixels,
    })
}

/// ROS map_server YAML for the PGM `image_file`: resolution, origin of the lower-left pixel,
/// and the thresholds map_server uses (occupied above 0.65, free below 0.196).
pub fn map_server_yaml(grid: &EvidenceGrid, image_file: &str) -> String {
    let g = grid.geometry();
    let ox = grid.centre().x - g.cols as f64 * g.cell_m / 2.0;
    let oy = grid.centre().y - g.rows as f64 * g.cell_m / 2.0;
    format!(
        "image: {image_file}\nresolution: {}\norigin: [{ox}, {oy}, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
        g.cell_m
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{GridGeometry, Point2};

    #[test]
    fn pgm_round_trips() {
        let g = GridGeometry {
            rows: 3,
            cols: 4,
            cell_m: 0.1,
        };
        let l: Vec<f32> = (0..12).map(|i| i as f32 * 0.6 - 3.3).collect();
        let grid = EvidenceGrid::from_log_odds(g, Point2::new(0.0, 0.0), 4.0, l).unwrap();
        let img = parse_pgm(&to_pgm(&grid)).unwrap();
        assert_eq!((img.width, img.height), (4, 3));
        assert_eq!(img.pixels, grey_image(&grid));
        // Occupied cells (positive log-odds) are darker.
        assert!(img.pixels[11] < img.pixels[0]);
    }

    #[test]
    fn truncated_or_foreign_pgm_is_an_error() {
        assert!(parse_pgm(b"P5\n4 3\n255\n\x00\x01").is_err());
        assert!(parse_pgm(b"GIF89a").is_err());
        assert!(parse_pgm(b"").is_err());
        assert!(parse_pgm(b"P5\n99999999 99999999\n255\n").is_err());
    }

    #[test]
    fn yaml_names_image_and_resolution() {
        let grid = EvidenceGrid::new(GridGeometry::default(), Point2::new(1.0, 2.0)).unwrap();
        let y = map_server_yaml(&grid, "g.pgm");
        assert!(y.contains("image: g.pgm"));
        assert!(y.contains("resolution: 0.15"));
        assert!(y.contains("origin: [-3.8"), "{y}");
    }
}
