//! Reading results back: mapping a staging buffer, and a tile's accumulator and first
//! hits into the image.

use std::sync::mpsc;

use super::bindings::{ACCUM_BYTES, FIRST_HIT_BYTES};
use super::tiles::Tile;
use crate::error::RenderError;
use crate::image::Image;
use crate::layout::NO_HIT_DISTANCE;
use crate::scene::Scene;

/// Map `buffer`, copy `size` bytes out, unmap.
pub(crate) fn read_buffer(
    device: &wgpu::Device,
    buffer: &wgpu::Buffer,
    size: u64,
) -> Result<Vec<u8>, RenderError> {
    let (tx, rx) = mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, 0..size, move |r| {
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RenderError::Gpu(format!("waiting for readback: {e}")))?;
    rx.recv()
        .map_err(|e| RenderError::Gpu(format!("readback callback lost: {e}")))?
        .map_err(|e| RenderError::Gpu(format!("mapping the readback buffer: {e}")))?;
    let bytes = buffer
        .get_mapped_range(0..size)
        .map_err(|e| RenderError::Gpu(format!("mapped range: {e:?}")))?
        .to_vec();
    buffer.unmap();
    Ok(bytes)
}

/// Bytes of the staging buffer for a tile of `pixels`: accumulator then first hits.
pub(crate) fn staging_bytes(pixels: u64) -> u64 {
    pixels * (ACCUM_BYTES + FIRST_HIT_BYTES)
}

/// Copy a tile's accumulator and first hits into the staging buffer.
pub(crate) fn copy_tile(
    encoder: &mut wgpu::CommandEncoder,
    accum: &wgpu::Buffer,
    first_hit: &wgpu::Buffer,
    staging: &wgpu::Buffer,
    pixels: u64,
) {
    encoder.copy_buffer_to_buffer(accum, 0, staging, 0, pixels * ACCUM_BYTES);
    encoder.copy_buffer_to_buffer(
        first_hit,
        0,
        staging,
        pixels * ACCUM_BYTES,
        pixels * FIRST_HIT_BYTES,
    );
}

/// Write a tile's staged results into `image`: the mean of `spp` samples, sample 0's
/// distance (∞ where the shader wrote [`NO_HIT_DISTANCE`]) and its input triangle index.
pub(crate) fn unpack_tile(bytes: &[u8], tile: &Tile, spp: u32, scene: &Scene, image: &mut Image) {
    let px = tile.pixels() as usize;
    let split = px * ACCUM_BYTES as usize;
    let acc: &[[f32; 4]] = bytemuck::cast_slice(&bytes[..split]);
    let hits: &[u32] = bytemuck::cast_slice(&bytes[split..split + px * FIRST_HIT_BYTES as usize]);
    let inv_spp = 1.0 / spp as f32;
    let (w, width) = (tile.width as usize, image.width as usize);
    for row in 0..tile.height as usize {
        for col in 0..w {
            let l = row * w + col;
            let g = (tile.y as usize + row) * width + tile.x as usize + col;
            let a = acc[l];
            image.rgb[g] = [a[0] * inv_spp, a[1] * inv_spp, a[2] * inv_spp];
            image.depth[g] = if a[3] >= NO_HIT_DISTANCE {
                f32::INFINITY
            } else {
                a[3]
            };
            image.primitive[g] = scene.original_index(hits[l]);
        }
    }
}
