//! Reading raster images for occupancy maps and place labels: PGM (binary P5 or ASCII P2,
//! 8- or 16-bit) and PNG (any colour type and bit depth; 16-bit kept). The size is checked
//! against the map limit from the header, before the pixels are allocated; every error names
//! the file.
//!
//! Map images keep their samples as stored, for map_server's shade rule
//! ([`placelearn_sim::OccupancyMap::from_image`]); label images keep raw values: a grey level
//! or a palette index is the label.

use crate::error::{HarnessError, Result};
use placelearn_sim::{LabelImage, MapImage, PixelChannels, check_map_size};
use std::path::Path;

const PNG_SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";

fn bad(path: &Path, message: impl Into<String>) -> HarnessError {
    HarnessError::config(path, message)
}

fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| HarnessError::io(path, e))
}

/// Reads a map image (PGM or PNG, recognised by its first bytes).
pub fn read_map_image(path: &Path) -> Result<MapImage> {
    let bytes = read_bytes(path)?;
    if bytes.starts_with(PNG_SIGNATURE) {
        decode_png(path, &bytes, png::Transformations::EXPAND).map(|(image, _)| image)
    } else if bytes.starts_with(b"P5") || bytes.starts_with(b"P2") {
        decode_pgm(path, &bytes)
    } else {
        Err(bad(
            path,
            "not a PGM (P5/P2) or PNG image: map images must be one of these",
        ))
    }
}

/// Reads a label image: a greyscale PGM or PNG (8 or 16 bit; the grey value is the label) or
/// an indexed PNG (the palette index is the label).
pub fn read_label_image(path: &Path) -> Result<LabelImage> {
    let bytes = read_bytes(path)?;
    let (image, indexed) = if bytes.starts_with(PNG_SIGNATURE) {
        decode_png(path, &bytes, png::Transformations::IDENTITY)?
    } else if bytes.starts_with(b"P5") || bytes.starts_with(b"P2") {
        (decode_pgm(path, &bytes)?, false)
    } else {
        return Err(bad(path, "not a PGM (P5/P2) or PNG label image"));
    };
    let step = match image.channels {
        PixelChannels::Grey => 1,
        PixelChannels::GreyAlpha => 2,
        _ if indexed => 1,
        _ => {
            return Err(bad(
                path,
                "a label image must be greyscale (8 or 16 bit) or indexed, not colour",
            ));
        }
    };
    Ok(LabelImage {
        width: image.width,
        height: image.height,
        labels: image
            .samples
            .iter()
            .step_by(step)
            .map(|&v| u32::from(v))
            .collect(),
    })
}

/// A PGM's header fields and the offset of the first byte after them.
struct PgmHeader {
    binary: bool,
    width: usize,
    height: usize,
    max_value: usize,
    data_start: usize,
}

fn pgm_header(path: &Path, bytes: &[u8]) -> Result<PgmHeader> {
    let mut pos = 2usize;
    let mut fields = [0usize; 3];
    for (k, name) in ["width", "height", "maximum value"].iter().enumerate() {
        loop {
            while pos < bytes.len() && bytes[pos].is_ascii_whitespace() {
                pos += 1;
            }
            if bytes.get(pos) == Some(&b'#') {
                while pos < bytes.len() && bytes[pos] != b'\n' {
                    pos += 1;
                }
                continue;
            }
            break;
        }
        let start = pos;
        while pos < bytes.len() && bytes[pos].is_ascii_digit() {
            pos += 1;
        }
        let text = std::str::from_utf8(&bytes[start..pos]).unwrap_or("");
        fields[k] = text.parse().map_err(|_| {
            bad(
                path,
                format!("truncated or malformed PGM header: no {name} at byte {start}"),
            )
        })?;
    }
    if !bytes.get(pos).is_some_and(u8::is_ascii_whitespace) {
        return Err(bad(
            path,
            "truncated or malformed PGM header: no whitespace after the maximum value",
        ));
    }
    let [width, height, max_value] = fields;
    if !(1..=65535).contains(&max_value) {
        return Err(bad(
            path,
            format!("PGM maximum value {max_value}: allowed 1 to 65535"),
        ));
    }
    Ok(PgmHeader {
        binary: bytes[1] == b'5',
        width,
        height,
        max_value,
        data_start: pos + 1,
    })
}

fn decode_pgm(path: &Path, bytes: &[u8]) -> Result<MapImage> {
    let h = pgm_header(path, bytes)?;
    let sample_bytes = if h.max_value < 256 { 1 } else { 2 };
    check_map_size(h.width, h.height, 2).map_err(|e| bad(path, e.to_string()))?;
    let n = h.width * h.height;
    let samples: Vec<u16> = if h.binary {
        let data = &bytes[h.data_start.min(bytes.len())..];
        let expected = n * sample_bytes;
        if data.len() != expected {
            return Err(bad(
                path,
                format!(
                    "{} PGM data: the header says {} × {} pixels of {sample_bytes} byte(s) = {expected} bytes, the file has {} after the header",
                    if data.len() < expected {
                        "truncated"
                    } else {
                        "odd-sized"
                    },
                    h.width,
                    h.height,
                    data.len()
                ),
            ));
        }
        if sample_bytes == 1 {
            data.iter().map(|&b| u16::from(b)).collect()
        } else {
            data.chunks_exact(2)
                .map(|b| u16::from_be_bytes([b[0], b[1]]))
                .collect()
        }
    } else {
        let text = std::str::from_utf8(&bytes[h.data_start.min(bytes.len())..])
            .map_err(|_| bad(path, "ASCII PGM (P2) data is not text"))?;
        let mut values = Vec::with_capacity(n);
        for token in text.split_ascii_whitespace() {
            if values.len() == n {
                return Err(bad(
                    path,
                    format!(
                        "odd-sized PGM data: more than the {} × {} = {n} values the header announces",
                        h.width, h.height
                    ),
                ));
            }
            let v: u16 = token
                .parse()
                .map_err(|_| bad(path, format!("PGM value {token:?} is not a number 0–65535")))?;
            values.push(v);
        }
        if values.len() < n {
            return Err(bad(
                path,
                format!(
                    "truncated PGM data: {} of the {} × {} = {n} values",
                    values.len(),
                    h.width,
                    h.height
                ),
            ));
        }
        values
    };
    if let Some(v) = samples.iter().find(|&&v| usize::from(v) > h.max_value) {
        return Err(bad(
            path,
            format!(
                "PGM value {v} exceeds the header's maximum value {}",
                h.max_value
            ),
        ));
    }
    Ok(MapImage {
        width: h.width,
        height: h.height,
        channels: PixelChannels::Grey,
        max_value: h.max_value as u16,
        samples,
    })
}

/// Decodes a PNG with `transformations`; returns the image and whether its samples are palette
/// indices.
fn decode_png(
    path: &Path,
    bytes: &[u8],
    transformations: png::Transformations,
) -> Result<(MapImage, bool)> {
    let png_error = |e: png::DecodingError| bad(path, format!("PNG: {e}"));
    let mut decoder = png::Decoder::new_with_limits(bytes, png::Limits { bytes: usize::MAX });
    decoder.set_transformations(transformations);
    let mut reader = decoder.read_info().map_err(png_error)?;
    let (width, height) = (reader.info().width as usize, reader.info().height as usize);
    let (colour, depth) = reader.output_color_type();
    let channels = match colour {
        png::ColorType::Grayscale | png::ColorType::Indexed => PixelChannels::Grey,
        png::ColorType::GrayscaleAlpha => PixelChannels::GreyAlpha,
        png::ColorType::Rgb => PixelChannels::Rgb,
        png::ColorType::Rgba => PixelChannels::Rgba,
    };
    let bits = depth as usize;
    check_map_size(width, height, channels.count() * bits.div_ceil(8))
        .map_err(|e| bad(path, e.to_string()))?;
    let mut buf = vec![0u8; reader.output_buffer_size()];
    let frame = reader.next_frame(&mut buf).map_err(png_error)?;
    let per_row = width * channels.count();
    let mut samples = Vec::with_capacity(per_row * height);
    for line in buf[..frame.buffer_size()]
        .chunks(frame.line_size)
        .take(height)
    {
        match bits {
            16 => samples.extend(
                line.chunks_exact(2)
                    .take(per_row)
                    .map(|b| u16::from_be_bytes([b[0], b[1]])),
            ),
            8 => samples.extend(line.iter().take(per_row).map(|&b| u16::from(b))),
            _ => {
                let mask = (1u16 << bits) - 1;
                samples.extend((0..per_row).map(|i| {
                    let bit = i * bits;
                    let shift = 8 - bits - bit % 8;
                    (u16::from(line[bit / 8]) >> shift) & mask
                }));
            }
        }
    }
    let max_value = ((1u32 << bits) - 1) as u16;
    Ok((
        MapImage {
            width,
            height,
            channels,
            max_value,
            samples,
        },
        colour == png::ColorType::Indexed,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("placelearn-raster-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }

    fn png_bytes(
        w: u32,
        h: u32,
        colour: png::ColorType,
        depth: png::BitDepth,
        data: &[u8],
    ) -> Vec<u8> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, w, h);
            enc.set_color(colour);
            enc.set_depth(depth);
            if colour == png::ColorType::Indexed {
                enc.set_palette(vec![0u8; 3 * 256]);
            }
            let mut writer = enc.write_header().unwrap();
            writer.write_image_data(data).unwrap();
        }
        out
    }

    #[test]
    fn pgm_8_and_16_bit_binary_and_ascii() {
        let p = scratch("a.pgm", b"P5\n# c\n3 2\n255\n\x00\x01\x02\x03\x04\xff");
        let img = read_map_image(&p).unwrap();
        assert_eq!((img.width, img.height, img.max_value), (3, 2, 255));
        assert_eq!(img.samples, vec![0, 1, 2, 3, 4, 255]);
        let p = scratch("b.pgm", b"P5 2 1 65535\n\x01\x02\xff\xff");
        let img = read_map_image(&p).unwrap();
        assert_eq!(
            (img.max_value, img.samples.clone()),
            (65535, vec![258, 65535])
        );
        let p = scratch("c.pgm", b"P2\n2 2\n1000\n0 1\n999 1000\n");
        assert_eq!(read_map_image(&p).unwrap().samples, vec![0, 1, 999, 1000]);
    }

    #[test]
    fn bad_pgms_name_the_file_and_the_problem() {
        for (name, bytes, words) in [
            (
                "t.pgm",
                &b"P5\n4 3\n255\n\x00\x01"[..],
                "truncated PGM data",
            ),
            (
                "o.pgm",
                &b"P5\n2 1\n255\n\x00\x01\x02"[..],
                "odd-sized PGM data",
            ),
            ("h.pgm", &b"P5\n4"[..], "truncated or malformed PGM header"),
            ("m.pgm", &b"P2\n2 1\n9\n3 10\n"[..], "exceeds"),
            ("z.pgm", &b"P5\n0 5\n255\n"[..], "at least one pixel"),
            ("x.pgm", &b"P5\n100000 100000\n255\n"[..], "MiB"),
            ("g.gif", &b"GIF89a"[..], "not a PGM"),
        ] {
            let p = scratch(name, bytes);
            let e = read_map_image(&p).unwrap_err().to_string();
            assert!(e.contains(name) && e.contains(words), "{e}");
        }
    }

    #[test]
    fn png_grey_rgba_and_labels() {
        let p = scratch(
            "g.png",
            &png_bytes(
                2,
                1,
                png::ColorType::Grayscale,
                png::BitDepth::Sixteen,
                &[0, 7, 255, 255],
            ),
        );
        let img = read_map_image(&p).unwrap();
        assert_eq!(
            (img.channels, img.max_value, img.samples.clone()),
            (PixelChannels::Grey, 65535, vec![7, 65535])
        );
        assert_eq!(read_label_image(&p).unwrap().labels, vec![7, 65535]);
        let p = scratch(
            "c.png",
            &png_bytes(
                1,
                1,
                png::ColorType::Rgba,
                png::BitDepth::Eight,
                &[1, 2, 3, 4],
            ),
        );
        assert_eq!(read_map_image(&p).unwrap().channels, PixelChannels::Rgba);
        let e = read_label_image(&p).unwrap_err().to_string();
        assert!(e.contains("c.png") && e.contains("greyscale"), "{e}");
        // A 4-bit indexed label image: the palette index is the label.
        let p = scratch(
            "i.png",
            &png_bytes(
                3,
                1,
                png::ColorType::Indexed,
                png::BitDepth::Four,
                &[0x12, 0x30],
            ),
        );
        assert_eq!(read_label_image(&p).unwrap().labels, vec![1, 2, 3]);
        let p = scratch(
            "bad.png",
            &PNG_SIGNATURE
                .iter()
                .copied()
                .chain([0u8; 8])
                .collect::<Vec<_>>(),
        );
        let e = read_map_image(&p).unwrap_err().to_string();
        assert!(e.contains("bad.png") && e.contains("PNG"), "{e}");
    }
}
