//! An occupancy map as ROS map_server reads it: a raster of free, occupied and unknown pixels
//! with a resolution and the pose of its lower-left corner.
//!
//! The pixel rule is map_server's (nav2 `map_io`, ROS 1 `image_loader`): a pixel's *shade* is
//! the mean of its colour channels scaled to 0–1 (in `trinary` mode an alpha channel, opaque =
//! 1, joins the mean); its occupancy is `occ = 1 − shade`, or `occ = shade` with `negate`.
//! `occ > occupied_thresh` is occupied, `occ < free_thresh` free, anything else unknown. In
//! `scale` mode a pixel that is not fully opaque is unknown, and a value between the thresholds
//! (which map_server grades 1–99) is unknown here too: the simulated world is binary. In `raw`
//! mode the pixel value `v = round(255 · shade)` (`255 − v` with `negate`, as ROS 1 does) is an
//! occupancy percentage: `v > 100` is unknown, otherwise `v / 100` is thresholded as above.
//!
//! Images are stored as files are: row 0 is the top (north) row.

use crate::error::{SimError, env_error, invalid};
use placelearn_grid::{MAX_CELLS, Point2};
use serde::{Deserialize, Serialize};

/// The largest map image accepted, pixels: the evidence grids' limit (`placelearn_grid::MAX_CELLS`).
pub const MAX_MAP_PIXELS: usize = MAX_CELLS;

/// Bytes per pixel the map pipeline holds at its peak besides the decoded image: occupancy (1),
/// solid mask (1), and room segmentation's distance transform, labels and flood queue (about 24).
const WORKING_BYTES_PER_PIXEL: u128 = 26;

/// Refuses an image of `width × height` pixels holding `image_bytes_per_pixel` bytes each when it
/// exceeds [`MAX_MAP_PIXELS`], with an estimate of the memory it would take.
pub fn check_map_size(
    width: usize,
    height: usize,
    image_bytes_per_pixel: usize,
) -> Result<(), SimError> {
    let pixels = width as u128 * height as u128;
    if width == 0 || height == 0 {
        return Err(env_error(
            "image",
            format!("the image is {width} × {height} pixels: it must have at least one pixel"),
        ));
    }
    if pixels > MAX_MAP_PIXELS as u128 {
        let bytes = pixels * (image_bytes_per_pixel as u128 + WORKING_BYTES_PER_PIXEL);
        return Err(SimError::MapTooLarge {
            width,
            height,
            pixels,
            estimate_mib: bytes >> 20,
            max_pixels: MAX_MAP_PIXELS,
        });
    }
    Ok(())
}

/// How map_server interprets pixel values (`mode` in the YAML; `trinary` when absent).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MapMode {
    /// Occupied, free or unknown by the two thresholds.
    #[default]
    Trinary,
    /// Like trinary, but a transparent pixel is unknown (map_server grades the values between
    /// the thresholds; here they are unknown).
    Scale,
    /// The pixel value is the occupancy in percent; above 100 is unknown.
    Raw,
}

impl MapMode {
    /// The mode named as in map_server's YAML (`trinary`, `scale`, `raw`).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "trinary" => Some(Self::Trinary),
            "scale" => Some(Self::Scale),
            "raw" => Some(Self::Raw),
            _ => None,
        }
    }
}

/// The metadata of a map_server YAML, checked by [`MapMetadata::validate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapMetadata {
    /// Metres per pixel (> 0).
    pub resolution: f64,
    /// Pose of the lower-left corner of the lower-left pixel: x (m), y (m), yaw (rad,
    /// counter-clockwise).
    pub origin: [f64; 3],
    /// Swap the meaning of black and white.
    pub negate: bool,
    /// Occupancy above which a pixel is occupied (0–1).
    pub occupied_thresh: f64,
    /// Occupancy below which a pixel is free (0–1, below `occupied_thresh`).
    pub free_thresh: f64,
    /// How pixel values are read.
    pub mode: MapMode,
}

impl MapMetadata {
    /// Checks each value against its allowed range; errors name the YAML key.
    pub fn validate(&self) -> Result<(), SimError> {
        if !(self.resolution.is_finite() && self.resolution > 0.0) {
            return Err(invalid(
                "resolution",
                self.resolution,
                "a finite number > 0 (metres per pixel)",
            ));
        }
        if self.origin.iter().any(|v| !v.is_finite()) {
            return Err(invalid(
                "origin",
                format!("{:?}", self.origin),
                "three finite numbers [x, y, yaw]",
            ));
        }
        if !(self.occupied_thresh.is_finite() && (0.0..=1.0).contains(&self.occupied_thresh)) {
            return Err(invalid(
                "occupied_thresh",
                self.occupied_thresh,
                "0 ≤ occupied_thresh ≤ 1",
            ));
        }
        if !(self.free_thresh.is_finite()
            && self.free_thresh >= 0.0
            && self.free_thresh < self.occupied_thresh)
        {
            return Err(invalid(
                "free_thresh",
                self.free_thresh,
                "0 ≤ free_thresh < occupied_thresh",
            ));
        }
        Ok(())
    }
}

/// The channels of each pixel of a [`MapImage`], in sample order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PixelChannels {
    /// One grey sample.
    Grey,
    /// Grey, then alpha.
    GreyAlpha,
    /// Red, green, blue.
    Rgb,
    /// Red, green, blue, alpha.
    Rgba,
}

impl PixelChannels {
    /// Samples per pixel.
    pub fn count(self) -> usize {
        match self {
            Self::Grey => 1,
            Self::GreyAlpha => 2,
            Self::Rgb => 3,
            Self::Rgba => 4,
        }
    }
}

/// A decoded map image: row-major samples, row 0 at the top, each `0..=max_value`.
#[derive(Debug, Clone, PartialEq)]
pub struct MapImage {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Channels of each pixel.
    pub channels: PixelChannels,
    /// The value of full intensity (255 for 8-bit images, 65535 for 16-bit).
    pub max_value: u16,
    /// `width × height × channels.count()` samples.
    pub samples: Vec<u16>,
}

/// What a map pixel holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Occupancy {
    /// Known to be empty.
    Free,
    /// Known to be solid.
    Occupied,
    /// Never observed (or between the thresholds).
    Unknown,
}

/// How unknown pixels count in the simulated world.
///
/// The default is [`UnknownCells::Obstacle`]: in map_server maps the space behind walls is
/// unknown, and walls are often only partly marked occupied (the Willow Garage maps draw most
/// walls as the edge between free and unknown), so treating unknown as free lets rays escape
/// through walls and poses land outside the building.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum UnknownCells {
    /// Unknown pixels are solid.
    #[default]
    Obstacle,
    /// Unknown pixels are empty space.
    Free,
}

impl UnknownCells {
    /// True when a pixel holding `o` is solid under this policy.
    pub fn is_solid(self, o: Occupancy) -> bool {
        match o {
            Occupancy::Occupied => true,
            Occupancy::Free => false,
            Occupancy::Unknown => self == UnknownCells::Obstacle,
        }
    }
}

/// A map of free, occupied and unknown pixels placed in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyMap {
    width: usize,
    height: usize,
    resolution: f64,
    origin: [f64; 3],
    cells: Vec<Occupancy>,
}

impl OccupancyMap {
    /// A map from classified pixels (row-major, row 0 at the top); `resolution` in metres per
    /// pixel and `origin` the pose `[x, y, yaw]` of the lower-left corner.
    pub fn from_cells(
        width: usize,
        height: usize,
        resolution: f64,
        origin: [f64; 3],
        cells: Vec<Occupancy>,
    ) -> Result<Self, SimError> {
        check_map_size(width, height, 0)?;
        let meta = MapMetadata {
            resolution,
            origin,
            negate: false,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            mode: MapMode::Trinary,
        };
        meta.validate()?;
        if cells.len() != width * height {
            return Err(env_error(
                "image",
                format!(
                    "{} pixels given for a {width} × {height} map ({} expected)",
                    cells.len(),
                    width * height
                ),
            ));
        }
        Ok(Self {
            width,
            height,
            resolution,
            origin,
            cells,
        })
    }

    /// Classifies each pixel of `image` by map_server's rule (see the module docs).
    pub fn from_image(image: &MapImage, meta: &MapMetadata) -> Result<Self, SimError> {
        meta.validate()?;
        check_map_size(image.width, image.height, 2 * image.channels.count())?;
        let per = image.channels.count();
        let n = image.width * image.height;
        if image.samples.len() != n * per {
            return Err(env_error(
                "image",
                format!(
                    "{} samples for {n} pixels of {per} channel(s) ({} expected)",
                    image.samples.len(),
                    n * per
                ),
            ));
        }
        if image.max_value == 0 {
            return Err(env_error("image", "the image's maximum value is 0"));
        }
        let max = f64::from(image.max_value);
        let cells = image
            .samples
            .chunks_exact(per)
            .map(|px| classify(px, image.channels, max, meta))
            .collect();
        Self::from_cells(
            image.width,
            image.height,
            meta.resolution,
            meta.origin,
            cells,
        )
    }

    /// Columns.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Metres per pixel.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// Pose `[x, y, yaw]` of the lower-left corner of the lower-left pixel.
    pub fn origin(&self) -> [f64; 3] {
        self.origin
    }

    /// Row-major pixels, row 0 at the top.
    pub fn cells(&self) -> &[Occupancy] {
        &self.cells
    }

    /// The pixel at column `col`, row `row` (row 0 at the top).
    pub fn cell(&self, col: usize, row: usize) -> Occupancy {
        self.cells[row * self.width + col]
    }

    /// Number of (free, occupied, unknown) pixels.
    pub fn counts(&self) -> (usize, usize, usize) {
        let mut c = (0, 0, 0);
        for o in &self.cells {
            match o {
                Occupancy::Free => c.0 += 1,
                Occupancy::Occupied => c.1 += 1,
                Occupancy::Unknown => c.2 += 1,
            }
        }
        c
    }

    /// The solid pixels under `unknown`, row-major.
    pub fn solid_mask(&self, unknown: UnknownCells) -> Vec<bool> {
        self.cells.iter().map(|&o| unknown.is_solid(o)).collect()
    }

    /// World point of image coordinates `(u, v)` in pixels: `u` from the left edge, `v` from the
    /// top edge (pixel `(col, row)` spans `[col, col+1] × [row, row+1]`).
    pub fn image_to_world(&self, u: f64, v: f64) -> Point2 {
        let (ex, ey) = (
            u * self.resolution,
            (self.height as f64 - v) * self.resolution,
        );
        let (s, c) = self.origin[2].sin_cos();
        Point2::new(
            self.origin[0] + c * ex - s * ey,
            self.origin[1] + s * ex + c * ey,
        )
    }

    /// Image coordinates `(u, v)` of a world point (the inverse of [`Self::image_to_world`]).
    pub fn world_to_image(&self, p: Point2) -> (f64, f64) {
        let (dx, dy) = (p.x - self.origin[0], p.y - self.origin[1]);
        let (s, c) = self.origin[2].sin_cos();
        let (ex, ey) = (c * dx + s * dy, -s * dx + c * dy);
        (
            ex / self.resolution,
            self.height as f64 - ey / self.resolution,
        )
    }

    /// World position of the centre of pixel `(col, row)`.
    pub fn pixel_centre(&self, col: usize, row: usize) -> Point2 {
        self.image_to_world(col as f64 + 0.5, row as f64 + 0.5)
    }

    /// The pixel `(col, row)` containing world point `p`, if inside the image.
    pub fn pixel_at(&self, p: Point2) -> Option<(usize, usize)> {
        let (u, v) = self.world_to_image(p);
        if u >= 0.0 && v >= 0.0 && u < self.width as f64 && v < self.height as f64 {
            Some((u as usize, v as usize))
        } else {
            None
        }
    }
}

/// map_server's classification of one pixel's samples.
fn classify(px: &[u16], channels: PixelChannels, max: f64, meta: &MapMetadata) -> Occupancy {
    let s = |i: usize| f64::from(px[i]) / max;
    let (colour_sum, colours, alpha) = match channels {
        PixelChannels::Grey => (3.0 * s(0), 3.0, None),
        PixelChannels::GreyAlpha => (3.0 * s(0), 3.0, Some(s(1))),
        PixelChannels::Rgb => (s(0) + s(1) + s(2), 3.0, None),
        PixelChannels::Rgba => (s(0) + s(1) + s(2), 3.0, Some(s(3))),
    };
    let shade = match (meta.mode, alpha) {
        (MapMode::Trinary, Some(a)) => (colour_sum + a) / (colours + 1.0),
        _ => colour_sum / colours,
    };
    if meta.mode == MapMode::Scale && alpha.is_some_and(|a| a < 1.0) {
        return Occupancy::Unknown;
    }
    let occ = if meta.mode == MapMode::Raw {
        let percent = (shade * 255.0).round();
        let percent = if meta.negate {
            255.0 - percent
        } else {
            percent
        };
        if percent > 100.0 {
            return Occupancy::Unknown;
        }
        percent / 100.0
    } else if meta.negate {
        shade
    } else {
        1.0 - shade
    };
    if occ > meta.occupied_thresh {
        Occupancy::Occupied
    } else if occ < meta.free_thresh {
        Occupancy::Free
    } else {
        Occupancy::Unknown
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn meta() -> MapMetadata {
        MapMetadata {
            resolution: 0.1,
            origin: [1.0, 2.0, 0.0],
            negate: false,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            mode: MapMode::Trinary,
        }
    }

    fn grey(values: &[u16]) -> MapImage {
        MapImage {
            width: values.len(),
            height: 1,
            channels: PixelChannels::Grey,
            max_value: 255,
            samples: values.to_vec(),
        }
    }

    #[test]
    fn map_server_trinary_levels() {
        // 0 black = occupied, 205 = unknown (occ 0.19608 is not below 0.196), 254 = free.
        let m = OccupancyMap::from_image(&grey(&[0, 88, 90, 205, 206, 254]), &meta()).unwrap();
        use Occupancy::*;
        assert_eq!(
            m.cells(),
            &[Occupied, Occupied, Unknown, Unknown, Free, Free]
        );
        let neg = MapMetadata {
            negate: true,
            ..meta()
        };
        let m = OccupancyMap::from_image(&grey(&[0, 254]), &neg).unwrap();
        assert_eq!(m.cells(), &[Free, Occupied]);
    }

    #[test]
    fn sixteen_bit_scales_by_max_value() {
        let img = MapImage {
            max_value: 65535,
            ..grey(&[0, 65535, 52685])
        };
        let m = OccupancyMap::from_image(&img, &meta()).unwrap();
        use Occupancy::*;
        assert_eq!(m.cells(), &[Occupied, Free, Unknown]);
    }

    #[test]
    fn scale_mode_transparent_is_unknown_and_raw_is_percent() {
        let img = MapImage {
            width: 2,
            height: 1,
            channels: PixelChannels::GreyAlpha,
            max_value: 255,
            samples: vec![254, 255, 254, 100],
        };
        let scale = MapMetadata {
            mode: MapMode::Scale,
            ..meta()
        };
        let m = OccupancyMap::from_image(&img, &scale).unwrap();
        assert_eq!(m.cells(), &[Occupancy::Free, Occupancy::Unknown]);
        let raw = MapMetadata {
            mode: MapMode::Raw,
            ..meta()
        };
        let m = OccupancyMap::from_image(&grey(&[0, 100, 50, 255]), &raw).unwrap();
        use Occupancy::*;
        assert_eq!(m.cells(), &[Free, Occupied, Unknown, Unknown]);
    }

    #[test]
    fn world_and_image_coordinates_invert_each_other() {
        let rotated = MapMetadata {
            origin: [1.0, 2.0, 0.4],
            ..meta()
        };
        let m = OccupancyMap::from_image(&grey(&[0, 0, 0]), &rotated).unwrap();
        let p = m.image_to_world(2.5, 0.25);
        let (u, v) = m.world_to_image(p);
        assert!((u - 2.5).abs() < 1e-12 && (v - 0.25).abs() < 1e-12);
        // Unrotated: the lower-left corner is the origin, row 0 is the top.
        let m = OccupancyMap::from_image(&grey(&[0, 0, 0]), &meta()).unwrap();
        assert_eq!(m.image_to_world(0.0, 1.0), Point2::new(1.0, 2.0));
        assert_eq!(m.pixel_at(Point2::new(1.25, 2.05)), Some((2, 0)));
        assert_eq!(m.pixel_at(Point2::new(0.9, 2.05)), None);
    }

    #[test]
    fn bad_metadata_names_the_key() {
        for (bad, key) in [
            (
                MapMetadata {
                    resolution: 0.0,
                    ..meta()
                },
                "resolution",
            ),
            (
                MapMetadata {
                    origin: [f64::NAN, 0.0, 0.0],
                    ..meta()
                },
                "origin",
            ),
            (
                MapMetadata {
                    free_thresh: 0.7,
                    ..meta()
                },
                "free_thresh",
            ),
        ] {
            let e = bad.validate().unwrap_err().to_string();
            assert!(e.contains(key), "{e}");
        }
    }

    #[test]
    fn oversized_maps_are_refused_with_an_estimate() {
        let e = check_map_size(100_000, 100_000, 1).unwrap_err().to_string();
        assert!(e.contains("MiB") && e.contains("at most 67108864"), "{e}");
        assert!(check_map_size(584, 526, 1).is_ok());
    }
}
