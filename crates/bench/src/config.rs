//! The two sizes of a run: [`Config::full`] (the figures the README quotes) and
//! [`Config::quick`] (the smoke run of the test suite).

use shutter_render::ImageSettings;

use crate::accuracy::SweepConfig;
use crate::metric::ImageGrid;
use crate::paths::{self, BenchPath, PathId};
use crate::{gpu, objects, throughput, timing};

/// Everything one run measures, sized for a full or a quick run.
#[derive(Clone, Debug)]
pub struct Config {
    /// Quick (smoke) run.
    pub quick: bool,
    /// Paths measured by the CPU sections.
    pub paths: Vec<paths::BenchPath>,
    /// Accuracy sweep.
    pub sweep: SweepConfig,
    /// Shutter times of the between-schemes comparison (and of the screen displacement).
    pub scheme_times: (usize, usize),
    /// CPU timing loop.
    pub timing: timing::TimingConfig,
    /// The lookup-cost measurement.
    pub lookup: gpu::LookupConfig,
    /// The image-error measurement.
    pub image: gpu::ImageConfig,
    /// The exact-against-table check: paths, frame, spp.
    pub exact_check: (Vec<&'static str>, (u32, u32), u32),
    /// Scale sweeps.
    pub scale: gpu::ScaleConfig,
    /// The path of the lookup-cost measurement (a near-identity motion).
    pub lookup_path: BenchPath,
    /// The path of the sample sweep and of the CPU cost's table lookups.
    pub orbit: BenchPath,
    /// The renderer's throughput.
    pub throughput: throughput::ThroughputConfig,
    /// Moving objects: object-table error, instancing and motion-bound cost.
    pub objects: objects::ObjectsConfig,
}

fn powers_of_two(max: usize) -> Vec<usize> {
    (1..)
        .map(|k| 1usize << k)
        .take_while(|&n| n <= max)
        .collect()
}

impl Config {
    /// The default run: ~10 minutes on a 2-core machine with lavapipe.
    pub fn full() -> Config {
        Config {
            quick: false,
            paths: paths::all(),
            sweep: SweepConfig {
                table_sizes: powers_of_two(4096),
                budgets_px: vec![0.1, 0.01],
                grids: vec![ImageGrid::new(640, 480), ImageGrid::new(3840, 2160)],
                per_interval: 8,
                max_intervals: 1024,
                exact_times: 8193,
            },
            scheme_times: (1025, 129),
            timing: timing::TimingConfig {
                evals: 2048,
                repeats: 51,
            },
            lookup: gpu::LookupConfig {
                width: 640,
                height: 480,
                spp: 2,
                repeats: 25,
                table_n: 64,
            },
            image: gpu::ImageConfig {
                width: 160,
                height: 120,
                spp: 32,
                reference_spp: 256,
                table_sizes: vec![2, 8, 32, 128, 512],
                paths: vec![
                    PathId::Shift.name(),
                    PathId::Roll.name(),
                    PathId::OrbitNinety.name(),
                    PathId::Turn179.name(),
                    PathId::Spin360.name(),
                    PathId::DollyZoom.name(),
                ],
            },
            exact_check: (
                vec![
                    PathId::Shift.name(),
                    PathId::OrbitNinety.name(),
                    PathId::DollyZoom.name(),
                ],
                (160, 120),
                8,
            ),
            scale: gpu::ScaleConfig {
                meshes: vec![
                    "teapot.obj",
                    "bunny.obj",
                    "dragon_res4.obj",
                    "dragon_res3.obj",
                    "dragon_res2.obj",
                ],
                procedural: vec![
                    10_000, 31_600, 100_000, 316_000, 1_000_000, 2_500_000, 4_000_000, 8_000_000,
                ],
                primary: ImageSettings {
                    width: 640,
                    height: 480,
                    spp: 2,
                    seed: 1,
                },
                shade: ImageSettings {
                    width: 320,
                    height: 240,
                    spp: 4,
                    seed: 1,
                },
                repeats: 7,
                build_repeats: 3,
                sizes: vec![
                    (80, 60),
                    (160, 120),
                    (320, 240),
                    (640, 480),
                    (1280, 960),
                    (1920, 1440),
                ],
                sizes_spp: 2,
                spps: vec![1, 2, 4, 8, 16, 32, 64],
                spp_size: (320, 240),
            },
            lookup_path: PathId::NearIdentity.path(),
            orbit: PathId::OrbitNinety.path(),
            throughput: throughput::ThroughputConfig::full(),
            objects: objects::ObjectsConfig::full(),
        }
    }

    /// The smoke run of the test suite.
    pub fn quick() -> Config {
        Config {
            quick: true,
            paths: [PathId::Shift, PathId::Roll, PathId::OrbitNinety]
                .map(PathId::path)
                .to_vec(),
            sweep: SweepConfig {
                table_sizes: powers_of_two(16),
                budgets_px: vec![0.1],
                grids: vec![ImageGrid::new(640, 480), ImageGrid::new(3840, 2160)],
                per_interval: 4,
                max_intervals: 64,
                exact_times: 65,
            },
            scheme_times: (65, 9),
            timing: timing::TimingConfig {
                evals: 256,
                repeats: 3,
            },
            lookup: gpu::LookupConfig {
                width: 160,
                height: 120,
                spp: 1,
                repeats: 2,
                table_n: 16,
            },
            image: gpu::ImageConfig {
                width: 64,
                height: 48,
                spp: 4,
                reference_spp: 16,
                table_sizes: vec![2, 16],
                paths: vec![PathId::Shift.name()],
            },
            exact_check: (vec![PathId::Shift.name()], (64, 48), 1),
            scale: gpu::ScaleConfig {
                meshes: vec!["teapot.obj"],
                procedural: vec![10_000, 40_000],
                primary: ImageSettings {
                    width: 160,
                    height: 120,
                    spp: 1,
                    seed: 1,
                },
                shade: ImageSettings {
                    width: 80,
                    height: 60,
                    spp: 1,
                    seed: 1,
                },
                repeats: 1,
                build_repeats: 1,
                sizes: vec![(80, 60), (160, 120)],
                sizes_spp: 1,
                spps: vec![1, 2],
                spp_size: (80, 60),
            },
            lookup_path: PathId::NearIdentity.path(),
            orbit: PathId::OrbitNinety.path(),
            throughput: throughput::ThroughputConfig::quick(),
            objects: objects::ObjectsConfig::quick(),
        }
    }
}
