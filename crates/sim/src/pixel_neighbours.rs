//! The 4-neighbours of a pixel of a row-major raster, shared by the room segmentations.

/// The 4-neighbours of pixel `i` inside a `width × height` image.
pub(crate) fn neighbours(i: usize, width: usize, height: usize) -> impl Iterator<Item = usize> {
    let (c, r) = (i % width, i / width);
    [
        (r > 0).then(|| i - width),
        (c > 0).then(|| i - 1),
        (c + 1 < width).then(|| i + 1),
        (r + 1 < height).then(|| i + width),
    ]
    .into_iter()
    .flatten()
}
