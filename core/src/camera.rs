//! §III camera preprocessing: a 4×120 RGB crop → eight 4×15 blocks → mean RGB → red threshold → 1×8.
//!
//! The same function runs on the simulator's rendered pixels and on the robot's real camera crop,
//! so a network sees the same kind of input in both. Promises: no allocation, no panics, and the
//! result depends only on the pixels and the [`RedThreshold`] (integer sums, then one division
//! per channel, so every target produces the same bits).
//!
//! A block is *red* when its mean colour is bright enough in red **and** red exceeds both green
//! and blue by a margin. The margin test makes the decision depend on *how much* of the block is
//! covered by a red object: with the defaults and a neutral (grey) background, a block lights up
//! once 2 of its 15 columns show a saturated red target (mean excess ≥ 20 needs a red excess of
//! ≥ 150 over 2/15 of the block) and not with 1, so a target spanning four or more columns always
//! lights at least one block wherever it falls.

use crate::controller::CAMERA_BLOCKS;

/// Rows of the preprocessed crop (the paper's 4×120 area, Fig. 2).
pub const CAMERA_ROWS: usize = 4;
/// Columns of the crop.
pub const CAMERA_COLUMNS: usize = 120;
/// Columns per block: `CAMERA_COLUMNS / CAMERA_BLOCKS` = 15.
pub const BLOCK_COLUMNS: usize = CAMERA_COLUMNS / CAMERA_BLOCKS;
/// Pixels per block (4 × 15 = 60).
pub const BLOCK_PIXELS: usize = CAMERA_ROWS * BLOCK_COLUMNS;

const _: () = assert!(BLOCK_COLUMNS * CAMERA_BLOCKS == CAMERA_COLUMNS);

/// One pixel: red, green, blue, 0..=255 each.
pub type Rgb = [u8; 3];

/// The 4×120 crop of the camera image, row-major, column 0 on the robot's left.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CameraImage {
    /// `pixels[row][column]`, column 0 = leftmost (most counter-clockwise bearing).
    pub pixels: [[Rgb; CAMERA_COLUMNS]; CAMERA_ROWS],
}

impl CameraImage {
    /// An image with every pixel set to `colour`.
    pub const fn filled(colour: Rgb) -> Self {
        Self { pixels: [[colour; CAMERA_COLUMNS]; CAMERA_ROWS] }
    }

    /// Sets every row of column `column` to `colour` (a 2D world renders one colour per column).
    /// Out-of-range columns are ignored.
    pub fn set_column(&mut self, column: usize, colour: Rgb) {
        for row in self.pixels.iter_mut() {
            if let Some(p) = row.get_mut(column) {
                *p = colour;
            }
        }
    }
}

impl Default for CameraImage {
    fn default() -> Self {
        Self::filled([0, 0, 0])
    }
}

/// When a block's mean colour counts as red. Means are on the 0..=255 scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RedThreshold {
    /// Minimum mean red value.
    pub min_red: f32,
    /// Minimum of `mean red − max(mean green, mean blue)`.
    pub min_excess: f32,
}

impl RedThreshold {
    /// The defaults: mean red ≥ 60 and red exceeding green and blue by ≥ 20.
    pub const DEFAULT: Self = Self { min_red: 60.0, min_excess: 20.0 };

    /// Whether a mean colour `[r, g, b]` is red.
    pub fn is_red(&self, mean: [f32; 3]) -> bool {
        let [r, g, b] = mean;
        r >= self.min_red && r - g.max(b) >= self.min_excess
    }
}

impl Default for RedThreshold {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Mean RGB of each of the eight 4×15 blocks, left to right.
pub fn block_means(image: &CameraImage) -> [[f32; 3]; CAMERA_BLOCKS] {
    let mut sums = [[0u32; 3]; CAMERA_BLOCKS];
    for row in &image.pixels {
        for (block, columns) in sums.iter_mut().zip(row.chunks_exact(BLOCK_COLUMNS)) {
            for pixel in columns {
                for (s, &c) in block.iter_mut().zip(pixel) {
                    *s += u32::from(c);
                }
            }
        }
    }
    let mut means = [[0.0f32; 3]; CAMERA_BLOCKS];
    for (m, s) in means.iter_mut().zip(&sums) {
        for (mc, &sc) in m.iter_mut().zip(s) {
            // Sums are at most 60 · 255 = 15300: exact in f32.
            *mc = sc as f32 / BLOCK_PIXELS as f32;
        }
    }
    means
}

/// The full §III preprocessing: 1.0 for each block whose mean colour is red, else 0.0.
/// The result is what [`Observation::camera`](crate::Observation::camera) holds.
pub fn preprocess(image: &CameraImage, threshold: &RedThreshold) -> [f32; CAMERA_BLOCKS] {
    let means = block_means(image);
    let mut blocks = [0.0; CAMERA_BLOCKS];
    for (b, m) in blocks.iter_mut().zip(means) {
        *b = if threshold.is_red(m) { 1.0 } else { 0.0 };
    }
    blocks
}

#[cfg(test)]
mod tests {
    use super::*;

    const GREY: Rgb = [128, 128, 128];
    const RED: Rgb = [210, 20, 20];

    fn with_red_columns(columns: core::ops::Range<usize>) -> CameraImage {
        let mut image = CameraImage::filled(GREY);
        for c in columns {
            image.set_column(c, RED);
        }
        image
    }

    #[test]
    fn grey_image_has_no_red() {
        assert_eq!(preprocess(&CameraImage::filled(GREY), &RedThreshold::DEFAULT), [0.0; 8]);
    }

    #[test]
    fn fully_red_block_is_lit_alone() {
        let blocks = preprocess(&with_red_columns(30..45), &RedThreshold::DEFAULT);
        assert_eq!(blocks, [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn block_means_are_exact() {
        // Columns 0..5 red, 5..15 grey: the mean of block 0 is (5·210 + 10·128) / 15.
        let means = block_means(&with_red_columns(0..5));
        assert_eq!(means[0][0], (5.0 * 210.0 + 10.0 * 128.0) / 15.0);
        assert_eq!(means[1], [128.0; 3]);
    }

    #[test]
    fn coverage_threshold_is_two_columns_of_fifteen() {
        let t = RedThreshold::DEFAULT;
        assert_eq!(preprocess(&with_red_columns(60..61), &t)[4], 0.0, "1 column must not light a block");
        assert_eq!(preprocess(&with_red_columns(60..62), &t)[4], 1.0, "2 columns must light a block");
        // A darker, shaded red (0.85 ×) still lights a block with 2 columns.
        let mut image = CameraImage::filled(GREY);
        image.set_column(60, [187, 21, 21]);
        image.set_column(61, [187, 21, 21]);
        assert_eq!(preprocess(&image, &t)[4], 1.0);
    }

    #[test]
    fn four_columns_light_a_block_wherever_they_fall() {
        for start in 0..=(CAMERA_COLUMNS - 4) {
            let blocks = preprocess(&with_red_columns(start..start + 4), &RedThreshold::DEFAULT);
            assert!(blocks.contains(&1.0), "4 red columns from {start} lit nothing");
        }
    }

    #[test]
    fn dark_or_unsaturated_colours_are_not_red() {
        let t = RedThreshold::DEFAULT;
        assert!(!t.is_red([50.0, 0.0, 0.0]), "too dark");
        assert!(!t.is_red([220.0, 220.0, 30.0]), "yellow");
        assert!(!t.is_red([160.0, 150.0, 140.0]), "warm grey");
        assert!(!t.is_red([255.0, 255.0, 255.0]), "white");
        assert!(t.is_red([200.0, 30.0, 30.0]));
    }

    #[test]
    fn only_rows_inside_the_image_are_touched() {
        let mut image = CameraImage::filled(GREY);
        image.set_column(CAMERA_COLUMNS, RED);
        assert_eq!(image, CameraImage::filled(GREY));
    }
}
