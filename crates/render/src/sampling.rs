//! Samples as a pure function of (pixel, sample index, dimension, seed); the twin of
//! `shaders/sampling.wgsl`, integer-exact so both draw the same numbers.
//!
//! Each dimension is a rank-1 lattice in the sample index (R1 with the golden ratio, R2
//! with the plastic constant; Roberts 2018) in 0.32 fixed point, Cranley–Patterson
//! rotated per pixel and dimension by the PCG hash (Jarzynski & Olano 2020).

/// 2³² / φ.
pub const R1_ALPHA: u32 = 0x9e37_79b9;
/// 2³² / ρ (ρ the plastic constant).
pub const R2_ALPHA_X: u32 = 0xc13f_a9a9;
/// 2³² / ρ².
pub const R2_ALPHA_Y: u32 = 0x91e1_0da5;

/// Pixel jitter dimensions (2).
pub const DIM_PIXEL: u32 = 0;
/// Shutter time dimension.
pub const DIM_TIME: u32 = 2;
/// First light dimension; light k uses DIM_LIGHT + 2k and the next.
pub const DIM_LIGHT: u32 = 3;

/// The PCG hash of one u32.
#[inline]
pub fn pcg_hash(x: u32) -> u32 {
    let state = x.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277_803_737);
    (word >> 22) ^ word
}

/// The per-(pixel, dimension, seed) rotation.
#[inline]
pub fn scramble(pixel: u32, dim: u32, seed: u32) -> u32 {
    pcg_hash(pcg_hash(pixel ^ pcg_hash(seed)).wrapping_add(dim.wrapping_mul(R1_ALPHA)))
}

/// The top 24 bits as a float in [0, 1), exact in f32.
#[inline]
pub fn to_unit(x: u32) -> f32 {
    (x >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// A 1D sample in [0, 1).
#[inline]
pub fn sample_1d(pixel: u32, index: u32, dim: u32, seed: u32) -> f32 {
    to_unit(scramble(pixel, dim, seed).wrapping_add(index.wrapping_mul(R1_ALPHA)))
}

/// A 2D sample in [0, 1)² (dimensions dim and dim + 1).
#[inline]
pub fn sample_2d(pixel: u32, index: u32, dim: u32, seed: u32) -> [f32; 2] {
    [
        to_unit(scramble(pixel, dim, seed).wrapping_add(index.wrapping_mul(R2_ALPHA_X))),
        to_unit(scramble(pixel, dim + 1, seed).wrapping_add(index.wrapping_mul(R2_ALPHA_Y))),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_samples_are_stratified() {
        // The first n samples of one pixel fall one per stratum of width 1/n, give or take
        // one: R1's gaps take at most three distinct sizes (three-distance theorem).
        for pixel in [0u32, 7, 12345] {
            let n = 64;
            let mut xs: Vec<f32> = (0..n).map(|i| sample_1d(pixel, i, DIM_TIME, 9)).collect();
            xs.sort_by(f32::total_cmp);
            let max_gap = xs.windows(2).map(|w| w[1] - w[0]).fold(0.0f32, f32::max);
            assert!(max_gap < 2.7 / n as f32, "pixel {pixel}: max gap {max_gap}");
        }
    }

    #[test]
    fn samples_in_unit_interval() {
        for i in 0..1000 {
            let s = sample_2d(i * 31, i, DIM_PIXEL, 1);
            assert!((0.0..1.0).contains(&s[0]) && (0.0..1.0).contains(&s[1]));
        }
    }
}
