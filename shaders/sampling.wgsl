// Samples: a pure function of (pixel, sample index, dimension, seed), integer-exact, so
// the CPU reference (crates/render/src/sampling.rs) draws the very same numbers.
//
// Each dimension is a rank-1 lattice in the sample index (R1: golden ratio; R2: the
// plastic constant, Roberts 2018 "The unreasonable effectiveness of quasirandom
// sequences") in 0.32 fixed point, Cranley–Patterson rotated per pixel and dimension by
// the PCG hash (Jarzynski & Olano 2020, "Hash Functions for GPU Rendering").

const R1_ALPHA: u32 = 0x9e3779b9u;
const R2_ALPHA_X: u32 = 0xc13fa9a9u;
const R2_ALPHA_Y: u32 = 0x91e10da5u;

// Dimensions: pixel jitter (2), shutter time (1), then two per area light.
const DIM_PIXEL: u32 = 0u;
const DIM_TIME: u32 = 2u;
const DIM_LIGHT: u32 = 3u;

fn pcg_hash(x: u32) -> u32 {
    let state = x * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

fn scramble(pixel: u32, dim: u32, seed: u32) -> u32 {
    return pcg_hash(pcg_hash(pixel ^ pcg_hash(seed)) + dim * R1_ALPHA);
}

// The top 24 bits as a float in [0, 1): exact in f32.
fn to_unit(x: u32) -> f32 {
    return f32(x >> 8u) * (1.0 / 16777216.0);
}

fn sample_1d(pixel: u32, index: u32, dim: u32, seed: u32) -> f32 {
    return to_unit(scramble(pixel, dim, seed) + index * R1_ALPHA);
}

fn sample_2d(pixel: u32, index: u32, dim: u32, seed: u32) -> vec2<f32> {
    return vec2<f32>(
        to_unit(scramble(pixel, dim, seed) + index * R2_ALPHA_X),
        to_unit(scramble(pixel, dim + 1u, seed) + index * R2_ALPHA_Y),
    );
}
