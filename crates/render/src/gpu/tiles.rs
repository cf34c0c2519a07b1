//! The tile plan of a render: whole-row tiles that keep the accumulator binding within
//! the device's limits, and how many samples go in one queue submission. Pure: unit
//! tested without a device.

use super::bindings::ACCUM_BYTES;
use super::pipelines::WORKGROUP_Y;

/// Most pixels in one tile: keeps the accumulator binding (16 bytes a pixel) at 32 MiB,
/// well under lavapipe's 128 MiB storage-binding limit.
pub const MAX_TILE_PIXELS: u64 = 1 << 21;
/// Pixel samples per queue submission: progress is reported after each.
pub const SAMPLES_PER_SUBMIT: u64 = 1 << 21;

/// One tile: a rectangle of the image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tile {
    /// First column.
    pub x: u32,
    /// First row.
    pub y: u32,
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
}

impl Tile {
    /// Pixels in the tile.
    pub fn pixels(&self) -> u64 {
        u64::from(self.width) * u64::from(self.height)
    }
}

/// How a `width` × `height` image is cut into tiles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TilePlan {
    width: u32,
    height: u32,
    tile_width: u32,
    tile_height: u32,
}

impl TilePlan {
    /// The plan for an image under a device's `max_storage_buffer_binding_size` and
    /// `max_compute_workgroups_per_dimension`: tiles of whole rows where they fit, at most
    /// [`MAX_TILE_PIXELS`] and the binding limit each, and at most as many rows as one
    /// dispatch's workgroups cover.
    pub fn new(width: u32, height: u32, max_binding_bytes: u64, max_groups: u32) -> TilePlan {
        let max_pixels = MAX_TILE_PIXELS.min(max_binding_bytes / ACCUM_BYTES).max(1);
        let tile_w = u64::from(width).min(max_pixels);
        let tile_h = (max_pixels / tile_w.max(1))
            .clamp(1, u64::from(height).max(1))
            .min(u64::from(max_groups) * u64::from(WORKGROUP_Y));
        TilePlan {
            width,
            height,
            tile_width: tile_w as u32,
            tile_height: tile_h as u32,
        }
    }

    /// Pixels of the largest tile: the size of the per-tile buffers.
    pub fn tile_pixels(&self) -> u64 {
        u64::from(self.tile_width) * u64::from(self.tile_height)
    }

    /// The tiles, row by row, left to right.
    pub fn tiles(&self) -> impl Iterator<Item = Tile> + '_ {
        let rows = (0..self.height).step_by(self.tile_height as usize);
        rows.flat_map(move |y| {
            (0..self.width)
                .step_by(self.tile_width as usize)
                .map(move |x| Tile {
                    x,
                    y,
                    width: self.tile_width.min(self.width - x),
                    height: self.tile_height.min(self.height - y),
                })
        })
    }

    /// Samples of one tile per submission (between 1 and `spp`): about
    /// [`SAMPLES_PER_SUBMIT`] pixel samples each.
    pub fn samples_per_submit(tile: &Tile, spp: u32) -> u32 {
        (SAMPLES_PER_SUBMIT / tile.pixels().max(1)).clamp(1, u64::from(spp)) as u32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn covered_once(plan: &TilePlan, w: u32, h: u32) {
        let mut seen = vec![0u8; w as usize * h as usize];
        for t in plan.tiles() {
            assert!(t.width >= 1 && t.height >= 1, "{t:?}");
            assert!(t.pixels() <= plan.tile_pixels(), "{t:?}");
            for y in t.y..t.y + t.height {
                for x in t.x..t.x + t.width {
                    seen[(y * w + x) as usize] += 1;
                }
            }
        }
        assert!(seen.iter().all(|&c| c == 1), "{w}×{h}: not a partition");
    }

    #[test]
    fn a_small_image_is_one_tile() {
        let plan = TilePlan::new(640, 480, 128 << 20, 65535);
        let tiles: Vec<_> = plan.tiles().collect();
        assert_eq!(
            tiles,
            [Tile {
                x: 0,
                y: 0,
                width: 640,
                height: 480
            }]
        );
    }

    #[test]
    fn large_images_split_into_whole_rows_within_the_limits() {
        // 4096² is 8× MAX_TILE_PIXELS: 512-row tiles.
        let plan = TilePlan::new(4096, 4096, 128 << 20, 65535);
        assert_eq!(plan.tile_pixels(), MAX_TILE_PIXELS);
        assert!(plan.tiles().all(|t| t.width == 4096 && t.height == 512));
        covered_once(&plan, 4096, 4096);
        // A binding limit of 1 MiB: 65,536 pixels a tile.
        let plan = TilePlan::new(1000, 300, 1 << 20, 65535);
        assert!(plan.tile_pixels() * ACCUM_BYTES <= 1 << 20);
        covered_once(&plan, 1000, 300);
        // Rows wider than a tile: tiles within a row.
        let plan = TilePlan::new(100, 3, 16 * 64, 65535);
        assert_eq!(plan.tile_pixels(), 64);
        covered_once(&plan, 100, 3);
        // Few workgroups per dimension cap the rows.
        let plan = TilePlan::new(16, 1000, 128 << 20, 4);
        assert!(plan.tiles().all(|t| t.height <= 4 * WORKGROUP_Y));
        covered_once(&plan, 16, 1000);
        covered_once(&TilePlan::new(1, 1, 128 << 20, 65535), 1, 1);
    }

    #[test]
    fn submissions_hold_about_two_million_samples() {
        let t = Tile {
            x: 0,
            y: 0,
            width: 640,
            height: 480,
        };
        assert_eq!(TilePlan::samples_per_submit(&t, 64), 6);
        assert_eq!(TilePlan::samples_per_submit(&t, 3), 3);
        let huge = Tile {
            width: 4096,
            height: 4096,
            ..t
        };
        assert_eq!(TilePlan::samples_per_submit(&huge, 16), 1);
    }
}
