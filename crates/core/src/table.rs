//! Precomputed matrix tables looked up by ray time.

use std::fmt;
use std::str::FromStr;

use crate::{CameraPath, CameraSample};

/// How a renderer gets the camera at a ray's time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Lookup {
    /// The table entry nearest in time.
    Nearest,
    /// Element-wise blend of the two neighbouring entries.
    Linear,
    /// Evaluate the path itself.
    Exact,
}

impl Lookup {
    /// Name as the CLI spells it.
    pub fn name(self) -> &'static str {
        match self {
            Lookup::Nearest => "nearest",
            Lookup::Linear => "linear",
            Lookup::Exact => "exact",
        }
    }
}

impl fmt::Display for Lookup {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Lookup {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "nearest" => Ok(Lookup::Nearest),
            "linear" => Ok(Lookup::Linear),
            "exact" => Ok(Lookup::Exact),
            _ => Err(format!("unknown lookup `{s}`: expected nearest, linear or exact")),
        }
    }
}

/// The error budget a table must meet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorBudget {
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Largest ray-angle error allowed, in pixels.
    pub max_error_px: f64,
}

/// N camera samples at x_i = i/(N−1) of the shutter [open, close].
#[derive(Clone, Debug)]
pub struct CameraTable {
    /// Shutter open (key time).
    pub open: f64,
    /// Shutter close (key time).
    pub close: f64,
    /// Entries.
    pub entries: Vec<CameraSample>,
}

impl CameraTable {
    /// Sample `n` entries uniformly.
    pub fn uniform(path: &CameraPath, open: f64, close: f64, n: usize) -> Self {
        let n = n.max(1);
        let entries = (0..n)
            .map(|i| {
                let x = if n == 1 { 0.0 } else { i as f64 / (n - 1) as f64 };
                path.sample(open * (1.0 - x) + close * x)
            })
            .collect();
        Self { open, close, entries }
    }
}
