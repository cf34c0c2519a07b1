//! Precomputed matrix tables looked up by ray time, the error bound they guarantee and
//! the choice of their size.
//!
//! * this module: [`CameraTable`], its construction and its lookups;
//! * [`lookup`]: the lookup modes ([`Lookup`]);
//! * [`bound`]: the error bound ([`CameraTable::error_bound`]) and its derivation;
//! * [`auto`]: the smallest table meeting a budget ([`CameraTable::auto`]);
//! * [`object`]: tables of moving objects, their world error and the pixel budget
//!   ([`CameraTable::auto_object`]).

pub mod auto;
pub mod bound;
pub mod lookup;
pub mod object;
#[cfg(test)]
mod test_support;

pub use lookup::{Lookup, UnknownLookup};

use crate::path::CameraSample;
use crate::sampled::TimeSampled;

/// Largest table [`CameraTable::auto`] picks: 65536 entries of 4×4 f32 is 4 MiB, the
/// most a camera table should cost on the GPU when the size is chosen for the user.
pub const TABLE_AUTO_MAX: usize = 65536;

/// Largest table size a scene file or the CLI may ask for explicitly (`table = N`,
/// `--table N`): 2²⁰ entries (64 MiB as 4×4 f32 matrices), above [`TABLE_AUTO_MAX`]
/// so that a user can go past what `auto` would pick; beyond it a typo is likelier
/// than intent.
pub const TABLE_FIXED_MAX: usize = 1 << 20;

/// The error budget a table must meet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorBudget {
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Largest ray-angle error allowed, in pixels (of the central pixel).
    pub max_error_px: f64,
}

/// N ≥ 1 camera samples at x_i = i/(N−1) of the shutter [open, close].
///
/// The fields are private so that every table holds at least one entry: the
/// constructors ([`CameraTable::uniform`], [`CameraTable::auto`]) cannot make an empty
/// one, and the lookups index without a check.
#[derive(Clone, Debug)]
pub struct CameraTable {
    open: f64,
    close: f64,
    entries: Vec<CameraSample>,
}

/// Element-wise a·(1−w) + b·w of two samples, matrix and fov (the shader's `mix`).
fn lerp_sample(a: &CameraSample, b: &CameraSample, w: f64) -> CameraSample {
    CameraSample {
        world_from_camera: a.world_from_camera * (1.0 - w) + b.world_from_camera * w,
        fov_deg: a.fov_deg * (1.0 - w) + b.fov_deg * w,
    }
}

impl CameraTable {
    /// Sample `n` entries uniformly: entry i at x_i = i/(N−1), key time
    /// open·(1−x) + close·x (exactly open and close at the ends); N = 1 (or 0) gives the
    /// single entry at `open`. `path` is any [`TimeSampled`] motion (a [`crate::CameraPath`]
    /// or one piece of an object's path).
    pub fn uniform<P: TimeSampled + ?Sized>(path: &P, open: f64, close: f64, n: usize) -> Self {
        let n = n.max(1);
        let entries = (0..n)
            .map(|i| {
                let x = if n == 1 {
                    0.0
                } else {
                    i as f64 / (n - 1) as f64
                };
                path.sample(open * (1.0 - x) + close * x)
            })
            .collect();
        Self {
            open,
            close,
            entries,
        }
    }

    /// The entries, in time order (never empty).
    pub fn entries(&self) -> &[CameraSample] {
        &self.entries
    }

    /// Shutter open (key time) of the first entry.
    pub fn open(&self) -> f64 {
        self.open
    }

    /// Shutter close (key time) of the last entry.
    pub fn close(&self) -> f64 {
        self.close
    }

    /// Number of entries N (≥ 1).
    #[allow(clippy::len_without_is_empty)] // a table is never empty
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// The shutter fraction x = clamp((t − open)/(close − open), 0, 1); 0 for an empty
    /// shutter or a NaN t.
    /// A shutter whose span overflows (ends near ±f64::MAX) is measured in halves.
    pub fn fraction(&self, t: f64) -> f64 {
        crate::path::local_parameter(t, self.open, self.close)
    }

    /// The entry nearest in time: i = floor(x·(N−1) + ½), clamped to N − 1 (the lab's
    /// floor index, centred). x = 0 gives entry 0, x = 1 the last.
    pub fn nearest(&self, t: f64) -> CameraSample {
        let n = self.entries.len();
        if n == 1 {
            return self.entries[0];
        }
        let i = ((self.fraction(t) * (n - 1) as f64 + 0.5).floor() as usize).min(n - 1);
        self.entries[i]
    }

    /// The blend of the two neighbours: i₀ = min(floor(x·(N−1)), N−2),
    /// w = x·(N−1) − i₀, element-wise a·(1−w) + b·w of the matrix and the fov (no
    /// renormalisation: the shader does exactly this in f32). x = 0 and x = 1 give the
    /// first and last entries exactly.
    pub fn linear(&self, t: f64) -> CameraSample {
        let n = self.entries.len();
        if n == 1 {
            return self.entries[0];
        }
        let f = self.fraction(t) * (n - 1) as f64;
        let i0 = (f.floor() as usize).min(n - 2);
        lerp_sample(&self.entries[i0], &self.entries[i0 + 1], f - i0 as f64)
    }

    /// The camera at `t` by `lookup` (`Exact` evaluates `path`).
    pub fn lookup<P: TimeSampled + ?Sized>(
        &self,
        path: &P,
        lookup: Lookup,
        t: f64,
    ) -> CameraSample {
        match lookup {
            Lookup::Nearest => self.nearest(t),
            Lookup::Linear => self.linear(t),
            Lookup::Exact => path.sample(t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::test_support::{measured_angle, test_paths};
    use super::*;

    #[test]
    fn uniform_entries_and_lookups_at_entries() {
        let path = &test_paths()[4];
        let t = CameraTable::uniform(path, 0.2, 0.9, 8);
        assert_eq!(t.len(), 8);
        for (i, e) in t.entries().iter().enumerate() {
            let x = i as f64 / 7.0;
            let time = 0.2 * (1.0 - x) + 0.9 * x;
            assert_eq!(*e, path.sample(time));
            assert_eq!(t.nearest(time).world_from_camera, e.world_from_camera);
        }
        assert_eq!(t.entries()[0], path.sample(0.2));
        assert_eq!(t.entries()[7], path.sample(0.9));
        assert_eq!(t.linear(0.2), t.entries()[0]);
        assert_eq!(t.linear(0.9), t.entries()[7]);
        // Clamped outside.
        assert_eq!(t.nearest(-5.0), t.entries()[0]);
        assert_eq!(t.linear(5.0), t.entries()[7]);
        assert_eq!(t.linear(f64::NAN), t.entries()[0]);
        // Linear at the middle of a cell is the element-wise average, fov included.
        let mid = 0.2 + 0.7 * 2.5 / 7.0;
        let l = t.linear(mid);
        let want = (t.entries()[2].world_from_camera + t.entries()[3].world_from_camera) * 0.5;
        assert!((l.world_from_camera - want)
            .abs()
            .to_cols_array()
            .iter()
            .all(|&d| d < 1e-15));
        assert!(
            (l.fov_deg - 0.5 * (t.entries()[2].fov_deg + t.entries()[3].fov_deg)).abs() < 1e-13
        );
        // Nearest: floor(x·(N−1) + ½) — just below the half goes down, at it goes up.
        let below = 0.2 + 0.7 * (2.5 - 1e-9) / 7.0;
        assert_eq!(t.nearest(below), t.entries()[2]);
        assert_eq!(t.nearest(0.2 + 0.7 * 2.6 / 7.0), t.entries()[3]);
        let one = CameraTable::uniform(path, 0.2, 0.9, 1);
        assert_eq!(one.entries(), vec![path.sample(0.2)]);
        assert_eq!(one.linear(0.5), one.entries()[0]);
        // No constructor makes an empty table: N = 0 is one entry too.
        let zero = CameraTable::uniform(path, 0.2, 0.9, 0);
        assert_eq!(zero.len(), 1);
        assert_eq!(zero.nearest(0.5), path.sample(0.2));
    }

    #[test]
    fn lookups_converge_to_the_exact_path() {
        for path in test_paths() {
            let mut prev = [f64::INFINITY; 2];
            for n in [5, 20, 80] {
                let t = CameraTable::uniform(&path, 0.0, 1.0, n);
                for (k, lookup) in [Lookup::Nearest, Lookup::Linear].into_iter().enumerate() {
                    let m = measured_angle(&t, &path, lookup, 64, 48, 200);
                    assert!(
                        m < prev[k] || m < 1e-12,
                        "{} n={n} {lookup}: {m} vs {}",
                        path.scheme(),
                        prev[k]
                    );
                    prev[k] = m;
                }
            }
        }
    }
}
