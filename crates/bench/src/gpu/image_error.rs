//! The image error of tables against a many-sample `exact` render, and the shader's
//! `exact` against a fine table.

use crate::paths::BenchPath;
use anyhow::{anyhow, bail, Result};
use shutter_core::scene::TableSize;
use shutter_core::{Lookup, Scheme};
use shutter_render::RenderMode;
use shutter_render::{rmse, Image, ImageSettings, Scene};

use super::{camera, GpuBench};

/// Settings of the image-error measurement.
#[derive(Clone, Debug)]
pub struct ImageConfig {
    /// Frame.
    pub width: u32,
    /// Frame.
    pub height: u32,
    /// Samples of every table render (and of the same-seed exact render).
    pub spp: u32,
    /// Samples of the reference `exact` render.
    pub reference_spp: u32,
    /// Table sizes.
    pub table_sizes: Vec<usize>,
    /// Paths (by name) measured.
    pub paths: Vec<&'static str>,
}

/// One table render against the references.
#[derive(Clone, Debug)]
pub struct ImageError {
    /// Path name.
    pub path: &'static str,
    /// Scheme.
    pub scheme: Scheme,
    /// `nearest`, `linear`, or `exact` (the same-seed exact render itself).
    pub lookup: Lookup,
    /// Entries (0 for exact).
    pub n: usize,
    /// RMSE (linear RGB) against the many-sample exact render.
    pub rmse_vs_reference: f64,
    /// RMSE against the exact render with the same samples (seed and spp): the camera's
    /// share of the error, with the sampling noise cancelled.
    pub rmse_vs_same_samples: f64,
    /// Mean pixel value of the reference, for scale.
    pub reference_mean: f64,
}

fn mean(a: &Image) -> f64 {
    let n = a.rgb.len().max(1);
    a.rgb
        .iter()
        .map(|p| p.iter().map(|&c| f64::from(c)).sum::<f64>())
        .sum::<f64>()
        / (3 * n) as f64
}

/// For each path (trs-slerp): an `exact` render at `reference_spp`, one at `spp`, and
/// tables of each size by `nearest` and `linear` at `spp`, all with seed 1.
pub fn image_error(
    g: &GpuBench,
    scene: &Scene,
    paths: &[BenchPath],
    cfg: &ImageConfig,
) -> Result<Vec<ImageError>> {
    let prepared = g.prepare(scene).map_err(|e| anyhow!(e))?;
    let (w, h) = (cfg.width, cfg.height);
    let mut out = Vec::new();
    for name in &cfg.paths {
        let Some(p) = paths.iter().find(|p| p.name == *name) else {
            bail!("no benchmark path `{name}`")
        };
        let scheme = Scheme::TrsSlerp;
        let exact = camera(&p.keys, scheme, TableSize::Fixed(2), Lookup::Exact, w, h)?;
        let reference = g
            .render(
                scene,
                &prepared,
                &exact,
                &ImageSettings {
                    width: w,
                    height: h,
                    spp: cfg.reference_spp,
                    seed: 1,
                },
                RenderMode::Shade,
            )?
            .1;
        let settings = ImageSettings {
            width: w,
            height: h,
            spp: cfg.spp,
            seed: 1,
        };
        let same = g
            .render(scene, &prepared, &exact, &settings, RenderMode::Shade)?
            .1;
        let reference_mean = mean(&reference);
        out.push(ImageError {
            path: p.name,
            scheme,
            lookup: Lookup::Exact,
            n: 0,
            rmse_vs_reference: rmse(&same, &reference),
            rmse_vs_same_samples: 0.0,
            reference_mean,
        });
        for &n in &cfg.table_sizes {
            for lookup in [Lookup::Nearest, Lookup::Linear] {
                let cam = camera(&p.keys, scheme, TableSize::Fixed(n), lookup, w, h)?;
                let img = g
                    .render(scene, &prepared, &cam, &settings, RenderMode::Shade)?
                    .1;
                out.push(ImageError {
                    path: p.name,
                    scheme,
                    lookup,
                    n,
                    rmse_vs_reference: rmse(&img, &reference),
                    rmse_vs_same_samples: rmse(&img, &same),
                    reference_mean,
                });
            }
        }
    }
    Ok(out)
}

/// The shader's `exact` against a 4096-entry `linear` table of the same scheme, same
/// samples: the table is within ~1e-4 px of the f64 path (see the accuracy sweep), so a
/// large RMSE here means the shader's exact evaluation is not the scheme core defines.
#[derive(Clone, Debug)]
pub struct ExactCheck {
    /// Path.
    pub path: &'static str,
    /// Scheme.
    pub scheme: Scheme,
    /// RMSE of exact against linear-4096, same samples.
    pub rmse: f64,
    /// Fraction of pixels whose first hit differs.
    pub primitive_mismatch: f64,
}

/// Run [`ExactCheck`] for the shader's three exact schemes on some paths.
pub fn exact_check(
    g: &GpuBench,
    scene: &Scene,
    paths: &[BenchPath],
    names: &[&'static str],
    size: (u32, u32),
    spp: u32,
) -> Result<Vec<ExactCheck>> {
    let prepared = g.prepare(scene).map_err(|e| anyhow!(e))?;
    let settings = ImageSettings {
        width: size.0,
        height: size.1,
        spp,
        seed: 1,
    };
    let mut out = Vec::new();
    for name in names {
        let Some(p) = paths.iter().find(|p| p.name == *name) else {
            bail!("no benchmark path `{name}`")
        };
        for scheme in [Scheme::MatrixLerp, Scheme::LookAtLerp, Scheme::TrsSlerp] {
            let exact = camera(
                &p.keys,
                scheme,
                TableSize::Fixed(2),
                Lookup::Exact,
                size.0,
                size.1,
            )?;
            let table = camera(
                &p.keys,
                scheme,
                TableSize::Fixed(4096),
                Lookup::Linear,
                size.0,
                size.1,
            )?;
            let a = g
                .render(scene, &prepared, &exact, &settings, RenderMode::Shade)?
                .1;
            let b = g
                .render(scene, &prepared, &table, &settings, RenderMode::Shade)?
                .1;
            let mismatch = a
                .primitive
                .iter()
                .zip(&b.primitive)
                .filter(|(x, y)| x != y)
                .count() as f64
                / a.primitive.len().max(1) as f64;
            out.push(ExactCheck {
                path: p.name,
                scheme,
                rmse: rmse(&a, &b),
                primitive_mismatch: mismatch,
            });
        }
    }
    Ok(out)
}
