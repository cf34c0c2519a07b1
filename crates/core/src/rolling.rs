//! The rolling shutter: image rows read out one after another.
//!
//! Convention: with the shutter [open, close] of length D, readout r ∈ [0, 1] and an image
//! of H rows, sensor row k (k = y for `top-down`, k = H − 1 − y for `bottom-up`, y = 0 the
//! top image row) opens at open + k·r·D/H and stays open (1 − r)·D. As a fraction of the
//! shutter, a sample whose warped fraction is w ∈ [0, 1] is taken at
//! x = k·(r/H) + (1 − r)·w: row 0 spans [0, 1 − r], the last row [r(H−1)/H, 1 − r/H], so
//! every row lies inside [open, close] and the camera table over the shutter covers them
//! all. r = 0 is the global shutter: x = w exactly (k·0 + 1·w).
//!
//! Cycles' `rolling_shutter_duration` d (the camera kernel) maps a ray time u ∈ [0, 1] to
//! (u − ½)·d + (ρ − ½)(1 − d) + ½ with ρ ∈ [0, 1) the sample's raster height from the top,
//! the window [ρ(1 − d), ρ(1 − d) + d]: the same model with r = 1 − d, except that Cycles
//! takes the continuous raster height (sub-row jitter included) where Shutter takes the
//! whole sensor row (ρ = k/H), and has one direction only.

use std::fmt;
use std::str::FromStr;

/// The order in which rows are read out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum RowDirection {
    /// The top row first (the default, as most CMOS sensors).
    #[default]
    TopDown,
    /// The bottom row first.
    BottomUp,
}

impl RowDirection {
    /// Every direction, in the order the scene format lists them.
    pub const ALL: [RowDirection; 2] = [RowDirection::TopDown, RowDirection::BottomUp];

    /// The name scene files use.
    pub fn name(self) -> &'static str {
        match self {
            RowDirection::TopDown => "top-down",
            RowDirection::BottomUp => "bottom-up",
        }
    }
}

impl fmt::Display for RowDirection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The error of parsing a row direction.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown rolling-shutter direction `{0}`: expected top-down or bottom-up")]
pub struct UnknownRowDirection(pub String);

impl FromStr for RowDirection {
    type Err = UnknownRowDirection;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        RowDirection::ALL
            .into_iter()
            .find(|d| d.name() == s)
            .ok_or_else(|| UnknownRowDirection(s.to_string()))
    }
}

/// A readout outside [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("rolling-shutter readout {0} must be in [0, 1] (a fraction of the shutter)")]
pub struct BadReadout(pub f64);

/// A rolling shutter (module docs): the readout fraction r and the row order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollingShutter {
    /// r ∈ [0, 1]: the fraction of the shutter over which row openings are spread.
    pub readout: f64,
    /// Which row opens first.
    pub direction: RowDirection,
}

impl Default for RollingShutter {
    fn default() -> Self {
        RollingShutter::GLOBAL
    }
}

impl RollingShutter {
    /// The global shutter: every row open over the whole shutter.
    pub const GLOBAL: RollingShutter = RollingShutter {
        readout: 0.0,
        direction: RowDirection::TopDown,
    };

    /// A checked rolling shutter.
    ///
    /// # Errors
    /// [`BadReadout`] unless 0 ≤ readout ≤ 1.
    pub fn new(readout: f64, direction: RowDirection) -> Result<RollingShutter, BadReadout> {
        if !(0.0..=1.0).contains(&readout) {
            return Err(BadReadout(readout));
        }
        Ok(RollingShutter { readout, direction })
    }

    /// The sensor row k of image row `y` (0 = top) of `height` rows.
    pub fn sensor_row(&self, y: u32, height: u32) -> u32 {
        match self.direction {
            RowDirection::TopDown => y,
            RowDirection::BottomUp => height - 1 - y,
        }
    }

    /// The shutter fraction x = k·(r/H) + (1 − r)·w at which image row `y` of `height`
    /// sees warped fraction w (module docs).
    pub fn fraction(&self, y: u32, height: u32, w: f64) -> f64 {
        let k = f64::from(self.sensor_row(y, height));
        k * (self.readout / f64::from(height)) + (1.0 - self.readout) * w
    }

    /// [open, close] of image row `y` within the shutter [open, close].
    pub fn row_interval(&self, open: f64, close: f64, y: u32, height: u32) -> (f64, f64) {
        let d = close - open;
        let start =
            open + f64::from(self.sensor_row(y, height)) * self.readout * d / f64::from(height);
        (start, start + (1.0 - self.readout) * d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_open_in_turn_and_stay_open_the_rest() {
        let r = RollingShutter::new(0.25, RowDirection::TopDown).unwrap();
        // H = 4, shutter [1, 3]: D = 2, each row opens 0.125 later, stays open 1.5.
        assert_eq!(r.row_interval(1.0, 3.0, 0, 4), (1.0, 2.5));
        assert_eq!(r.row_interval(1.0, 3.0, 3, 4), (1.375, 2.875));
        assert_eq!(r.fraction(3, 4, 0.0), 0.1875);
        assert_eq!(r.fraction(3, 4, 1.0), 0.9375);
        let b = RollingShutter::new(0.25, RowDirection::BottomUp).unwrap();
        assert_eq!(b.row_interval(1.0, 3.0, 3, 4), (1.0, 2.5));
        assert_eq!(b.row_interval(1.0, 3.0, 0, 4), (1.375, 2.875));
    }

    /// Every row's window lies inside the shutter, so the frame's table (made over the
    /// shutter) covers every time a row uses and its bound holds for them.
    #[test]
    fn every_row_stays_inside_the_shutter() {
        for readout in [0.0, 0.3, 1.0] {
            for direction in RowDirection::ALL {
                let r = RollingShutter::new(readout, direction).unwrap();
                for y in 0..37 {
                    let (a, b) = (r.fraction(y, 37, 0.0), r.fraction(y, 37, 1.0));
                    assert!(0.0 <= a && a <= b && b <= 1.0, "{readout} {direction} {y}");
                }
            }
        }
    }

    #[test]
    fn readout_zero_is_the_global_shutter_exactly() {
        let g = RollingShutter::GLOBAL;
        for y in [0, 7, 479] {
            for w in [0.0, 0.1, 0.7, 1.0] {
                assert_eq!(g.fraction(y, 480, w), w);
            }
        }
        assert_eq!(RollingShutter::default(), g);
    }

    #[test]
    fn bad_values_and_names() {
        for r in [-0.1, 1.5, f64::NAN] {
            assert!(RollingShutter::new(r, RowDirection::TopDown).is_err());
        }
        assert!(RollingShutter::new(1.0, RowDirection::TopDown).is_ok());
        for d in RowDirection::ALL {
            assert_eq!(d.name().parse::<RowDirection>(), Ok(d));
        }
        let e = "up".parse::<RowDirection>().unwrap_err();
        assert!(e.to_string().contains("top-down or bottom-up"));
    }
}
