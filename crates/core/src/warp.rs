//! Time warps of the shutter fraction and the shutter interval.
//!
//! The lab's wish of "nonlinear weighting": rays get u uniform in [0, 1), the warp
//! maps it to w(u), and the ray's key time is open·(1 − w) + close·w. A warp whose
//! slope is small near one end puts more rays (ray times) there.

use std::str::FromStr;

use crate::error::PathError;

/// A monotone map of the shutter fraction u ∈ [0, 1] onto itself, w(0) = 0, w(1) = 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeWarp {
    /// w(u) = u: ray times uniform over the shutter.
    Linear,
    /// w(u) = u²: slow start, more ray times near open (density ∝ 1/√w).
    EaseIn,
    /// w(u) = 1 − (1 − u)²: slow end, more ray times near close.
    EaseOut,
    /// w(u) = 3u² − 2u³: slow at both ends, more ray times near open and close.
    Smoothstep,
    /// Schlick's bias, w(u) = u^(ln b / ln ½), b ∈ (0, 1), w(½) = b (C. Schlick, "Fast
    /// alternatives to Perlin's bias and gain functions", Graphics Gems IV, 1994).
    /// b > ½ weights the END: w(u) ≥ u, so more ray times fall near close;
    /// b < ½ weights the start; b = ½ is linear.
    Bias(f64),
}

impl TimeWarp {
    /// The warps named by a single word, in the order the scene format lists them
    /// ([`TimeWarp::Bias`] takes a parameter: `{ bias = b }` in a scene file).
    pub const NAMED: [TimeWarp; 4] = [
        TimeWarp::Linear,
        TimeWarp::EaseIn,
        TimeWarp::EaseOut,
        TimeWarp::Smoothstep,
    ];

    /// The warp's name as scene files spell it: `linear`, `ease-in`, `ease-out`,
    /// `smoothstep`, and `bias` for [`TimeWarp::Bias`] (whatever its parameter).
    pub fn name(&self) -> &'static str {
        match self {
            TimeWarp::Linear => "linear",
            TimeWarp::EaseIn => "ease-in",
            TimeWarp::EaseOut => "ease-out",
            TimeWarp::Smoothstep => "smoothstep",
            TimeWarp::Bias(_) => "bias",
        }
    }

    /// A validated [`TimeWarp::Bias`].
    ///
    /// # Errors
    /// [`PathError::BadBias`] unless 0 < b < 1.
    pub fn bias(b: f64) -> Result<TimeWarp, PathError> {
        let w = TimeWarp::Bias(b);
        w.validate()?;
        Ok(w)
    }

    /// Check the warp's parameter.
    ///
    /// # Errors
    /// [`PathError::BadBias`] for a bias outside (0, 1) (or NaN).
    pub fn validate(&self) -> Result<(), PathError> {
        match *self {
            TimeWarp::Bias(b) if !(b > 0.0 && b < 1.0) => Err(PathError::BadBias(b)),
            _ => Ok(()),
        }
    }

    /// Apply the warp: u is clamped to [0, 1] (NaN counts as 0), w(0) = 0 and
    /// w(1) = 1 exactly; a valid bias gives w(½) = b for every b ∈ (0, 1). An invalid
    /// bias is clamped into [1e-6, 1 − 1e-6] so the result is never NaN (validate first
    /// to refuse it instead).
    pub fn apply(&self, u: f64) -> f64 {
        let u = if u >= 0.0 { u.min(1.0) } else { 0.0 };
        match *self {
            TimeWarp::Linear => u,
            TimeWarp::EaseIn => u * u,
            TimeWarp::EaseOut => 1.0 - (1.0 - u) * (1.0 - u),
            TimeWarp::Smoothstep => u * u * (3.0 - 2.0 * u),
            TimeWarp::Bias(b) => u.powf(bias_exponent(b)),
        }
    }
}

/// The error of parsing a warp name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown warp `{0}`: expected linear, ease-in, ease-out, smoothstep or {{ bias = b }} with 0 < b < 1")]
pub struct UnknownWarp(pub String);

impl FromStr for TimeWarp {
    type Err = UnknownWarp;
    /// One of [`TimeWarp::NAMED`] by its [`TimeWarp::name`]; `bias` needs its
    /// parameter and is refused.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        TimeWarp::NAMED
            .into_iter()
            .find(|w| w.name() == s)
            .ok_or_else(|| UnknownWarp(s.to_string()))
    }
}

/// The exponent k = ln b / ln ½ of Schlick's bias w(u) = u^k, shared with the shader
/// (which evaluates `pow(u, k)` in f32). Every valid b ∈ (0, 1) is honoured exactly, so
/// w(½) = b (k runs from ~1e-16 for b just below 1 to 1074 for the smallest
/// subnormal); only an invalid bias is clamped into [1e-6, 1 − 1e-6] (NaN counts as
/// ½), so k is always finite and positive.
pub fn bias_exponent(b: f64) -> f64 {
    let b = if b.is_nan() {
        0.5
    } else if b > 0.0 && b < 1.0 {
        b
    } else {
        b.clamp(1e-6, 1.0 - 1e-6)
    };
    b.ln() / 0.5f64.ln()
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
    /// The shutter open over key times [0, 1] with no warp.
    pub const UNIT: Shutter = Shutter {
        open: 0.0,
        close: 1.0,
        warp: TimeWarp::Linear,
    };

    /// A validated shutter.
    ///
    /// # Errors
    /// [`PathError::BadShutter`] unless open and close are finite with open ≤ close;
    /// [`PathError::BadBias`] for a bad warp.
    pub fn new(open: f64, close: f64, warp: TimeWarp) -> Result<Shutter, PathError> {
        let s = Shutter { open, close, warp };
        s.validate()?;
        Ok(s)
    }

    /// Check the interval and the warp.
    ///
    /// # Errors
    /// As [`Shutter::new`].
    pub fn validate(&self) -> Result<(), PathError> {
        if !(self.open.is_finite() && self.close.is_finite() && self.open <= self.close) {
            return Err(PathError::BadShutter {
                open: self.open,
                close: self.close,
            });
        }
        self.warp.validate()
    }

    /// Key time of shutter fraction u: open·(1−w) + close·w with w = warp(u);
    /// u = 0 gives open and u = 1 gives close exactly.
    pub fn time(&self, u: f64) -> f64 {
        let w = self.warp.apply(u);
        self.open * (1.0 - w) + self.close * w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const WARPS: [TimeWarp; 6] = [
        TimeWarp::Linear,
        TimeWarp::EaseIn,
        TimeWarp::EaseOut,
        TimeWarp::Smoothstep,
        TimeWarp::Bias(0.2),
        TimeWarp::Bias(0.8),
    ];

    #[test]
    fn ends_exact_and_monotone() {
        for w in WARPS {
            assert_eq!(w.apply(0.0), 0.0, "{w:?}");
            assert_eq!(w.apply(1.0), 1.0, "{w:?}");
            assert_eq!(w.apply(-1.0), 0.0);
            assert_eq!(w.apply(f64::NAN), 0.0);
            assert_eq!(w.apply(2.0), 1.0);
            let mut prev = 0.0;
            for i in 1..=100 {
                let v = w.apply(i as f64 / 100.0);
                assert!(v >= prev, "{w:?}");
                prev = v;
            }
        }
    }

    #[test]
    fn names_round_trip() {
        for w in TimeWarp::NAMED {
            assert_eq!(w.name().parse::<TimeWarp>(), Ok(w));
        }
        assert_eq!(TimeWarp::Bias(0.3).name(), "bias");
        assert_eq!(
            "bias".parse::<TimeWarp>(),
            Err(UnknownWarp("bias".to_string()))
        );
        assert_eq!(
            "wobbly".parse::<TimeWarp>().unwrap_err().to_string(),
            "unknown warp `wobbly`: expected linear, ease-in, ease-out, smoothstep or { bias = b } with 0 < b < 1"
        );
    }

    #[test]
    fn closed_forms() {
        let u: f64 = 0.3;
        assert_eq!(TimeWarp::EaseIn.apply(u), 0.09);
        assert!((TimeWarp::EaseOut.apply(u) - 0.51).abs() < 1e-15);
        assert!((TimeWarp::Smoothstep.apply(u) - (3.0 * 0.09 - 2.0 * 0.027)).abs() < 1e-15);
        // Schlick: w(½) = b, and b > ½ pushes ray times toward the end.
        assert!((TimeWarp::Bias(0.8).apply(0.5) - 0.8).abs() < 1e-15);
        assert!(TimeWarp::Bias(0.8).apply(u) > u);
        assert!(TimeWarp::Bias(0.2).apply(u) < u);
        assert!((TimeWarp::Bias(0.5).apply(u) - u).abs() < 1e-15);
    }

    /// Issue 9, item 7: w(½) = b for every accepted b, down to the smallest subnormal
    /// and up to the largest f64 below 1 (Schlick's defining property).
    #[test]
    fn bias_is_honoured_for_every_accepted_b() {
        for b in [
            0.3,
            1e-6,
            5e-7,
            1e-12,
            1e-100,
            1e-300,
            f64::MIN_POSITIVE,
            1.0 - 1e-6,
            1.0 - 1e-9,
            1.0 - f64::EPSILON,
        ] {
            let w = TimeWarp::bias(b).unwrap();
            let half = w.apply(0.5);
            assert!((half - b).abs() <= 1e-12 * b, "b={b:e}: w(½)={half:e}");
            assert_eq!(w.apply(0.0), 0.0);
            assert_eq!(w.apply(1.0), 1.0);
        }
        // The smallest subnormal: k = 1074, w(½) = 2⁻¹⁰⁷⁴ exactly.
        let tiny = f64::from_bits(1);
        assert_eq!(TimeWarp::bias(tiny).unwrap().apply(0.5), tiny);
    }

    #[test]
    fn bias_and_shutter_validation() {
        assert!(TimeWarp::bias(0.7).is_ok());
        for b in [0.0, 1.0, -0.5, f64::NAN] {
            assert!(matches!(TimeWarp::bias(b), Err(PathError::BadBias(_))));
            assert!(TimeWarp::Bias(b).apply(0.5).is_finite());
        }
        assert!(Shutter::new(1.0, 0.0, TimeWarp::Linear).is_err());
        assert!(Shutter::new(0.0, f64::INFINITY, TimeWarp::Linear).is_err());
        let s = Shutter::new(2.0, 4.0, TimeWarp::EaseIn).unwrap();
        assert_eq!(s.time(0.0), 2.0);
        assert_eq!(s.time(1.0), 4.0);
        assert_eq!(s.time(0.5), 2.5);
    }
}
