//! Time warps of the shutter fraction and the shutter interval.

/// A monotone map of the shutter fraction u ∈ [0, 1] onto itself.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeWarp {
    /// w(u) = u.
    Linear,
    /// w(u) = u².
    EaseIn,
    /// w(u) = 1 − (1 − u)².
    EaseOut,
    /// w(u) = 3u² − 2u³.
    Smoothstep,
    /// Bias weight b ∈ (0, 1) toward the start (b < ½) or end (b > ½).
    Bias(f64),
}

impl TimeWarp {
    /// Apply the warp.
    pub fn apply(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        match *self {
            TimeWarp::Linear => u,
            TimeWarp::EaseIn => u * u,
            TimeWarp::EaseOut => 1.0 - (1.0 - u) * (1.0 - u),
            TimeWarp::Smoothstep => u * u * (3.0 - 2.0 * u),
            TimeWarp::Bias(b) => u.powf((1.0 - b).ln() / 0.5f64.ln()),
        }
    }
}

/// The shutter interval in key time and its warp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shutter {
    /// Open time.
    pub open: f64,
    /// Close time.
    pub close: f64,
    /// Warp of the fraction.
    pub warp: TimeWarp,
}

impl Shutter {
    /// Key time of shutter fraction u: open·(1−w) + close·w with w = warp(u).
    pub fn time(&self, u: f64) -> f64 {
        let w = self.warp.apply(u);
        self.open * (1.0 - w) + self.close * w
    }
}
