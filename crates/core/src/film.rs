//! The film camera's shutter: a frame rate, a shutter angle and where the exposure sits
//! around the frame's time, as an alternative to an explicit [open, close].
//!
//! Convention (Blender's Motion Blur "Shutter" and "Position", the rotary shutter of a
//! film camera): key times are seconds; frame f is at time f / fps; a shutter angle
//! a ∈ (0°, 360°] exposes for a/360 of a frame, L = (a / 360) / fps seconds, and
//! * `centre`: [f/fps − L/2, f/fps + L/2] (Blender's "Center", its default);
//! * `start`: [f/fps, f/fps + L] (opens at the frame);
//! * `end`: [f/fps − L, f/fps] (closes at the frame).
//!
//! 180° (half a frame) is the film default, 360° an open shutter (a full frame).

use std::fmt;
use std::str::FromStr;

/// Where the exposure of a frame sits relative to the frame's time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ShutterPosition {
    /// Centred on the frame's time (Blender's "Center").
    Centre,
    /// Opens at the frame's time.
    Start,
    /// Closes at the frame's time.
    End,
}

impl ShutterPosition {
    /// Every position, in the order the scene format lists them.
    pub const ALL: [ShutterPosition; 3] = [
        ShutterPosition::Centre,
        ShutterPosition::Start,
        ShutterPosition::End,
    ];

    /// The name scene files use.
    pub fn name(self) -> &'static str {
        match self {
            ShutterPosition::Centre => "centre",
            ShutterPosition::Start => "start",
            ShutterPosition::End => "end",
        }
    }
}

impl fmt::Display for ShutterPosition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The error of parsing a shutter position.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown shutter position `{0}`: expected one of centre, start, end")]
pub struct UnknownShutterPosition(pub String);

impl FromStr for ShutterPosition {
    type Err = UnknownShutterPosition;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ShutterPosition::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| UnknownShutterPosition(s.to_string()))
    }
}

/// Why a film shutter was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FilmShutterError {
    /// A frame rate that is not a finite positive number.
    #[error("frame rate {0} must be a finite number of frames per second > 0")]
    Fps(f64),
    /// A shutter angle outside (0°, 360°].
    #[error("shutter angle {0}° must be in (0°, 360°]")]
    Angle(f64),
    /// A frame number that is not finite.
    #[error("frame {0} must be finite")]
    Frame(f64),
}

/// A film camera's shutter: frame rate, shutter angle and position (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmShutter {
    /// Frames per second, > 0.
    pub fps: f64,
    /// Shutter angle, degrees, in (0, 360].
    pub angle_deg: f64,
    /// Where the exposure sits around the frame's time.
    pub position: ShutterPosition,
}

impl FilmShutter {
    /// The film default angle: half a frame.
    pub const DEFAULT_ANGLE_DEG: f64 = 180.0;

    /// A checked film shutter.
    ///
    /// # Errors
    /// [`FilmShutterError::Fps`] unless 0 < fps < ∞; [`FilmShutterError::Angle`] unless
    /// 0 < angle ≤ 360.
    pub fn new(
        fps: f64,
        angle_deg: f64,
        position: ShutterPosition,
    ) -> Result<FilmShutter, FilmShutterError> {
        if !(fps.is_finite() && fps > 0.0) {
            return Err(FilmShutterError::Fps(fps));
        }
        if !(angle_deg > 0.0 && angle_deg <= 360.0) {
            return Err(FilmShutterError::Angle(angle_deg));
        }
        Ok(FilmShutter {
            fps,
            angle_deg,
            position,
        })
    }

    /// The exposure length L = (angle / 360) / fps, seconds.
    pub fn length(&self) -> f64 {
        self.angle_deg / 360.0 / self.fps
    }

    /// [open, close] of frame `frame` (module docs): with c = frame / fps and L
    /// [`FilmShutter::length`], [c − L/2, c + L/2], [c, c + L] or [c − L, c].
    ///
    /// # Errors
    /// [`FilmShutterError::Frame`] for a non-finite frame.
    pub fn interval(&self, frame: f64) -> Result<(f64, f64), FilmShutterError> {
        if !frame.is_finite() {
            return Err(FilmShutterError::Frame(frame));
        }
        let c = frame / self.fps;
        let l = self.length();
        Ok(match self.position {
            ShutterPosition::Centre => (c - l / 2.0, c + l / 2.0),
            ShutterPosition::Start => (c, c + l),
            ShutterPosition::End => (c - l, c),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intervals_of_the_three_positions() {
        // 24 fps, 180°: half of 1/24 s; frame 12 is at t = 0.5 s.
        let f = |p| FilmShutter::new(24.0, 180.0, p).unwrap();
        let l = 1.0 / 48.0;
        assert_eq!(
            f(ShutterPosition::Centre).interval(12.0).unwrap(),
            (0.5 - l / 2.0, 0.5 + l / 2.0)
        );
        assert_eq!(
            f(ShutterPosition::Start).interval(12.0).unwrap(),
            (0.5, 0.5 + l)
        );
        assert_eq!(
            f(ShutterPosition::End).interval(12.0).unwrap(),
            (0.5 - l, 0.5)
        );
        // 360° at 25 fps is a whole frame; powers of two stay exact.
        let open = FilmShutter::new(4.0, 360.0, ShutterPosition::Centre).unwrap();
        assert_eq!(open.length(), 0.25);
        assert_eq!(open.interval(2.0).unwrap(), (0.375, 0.625));
    }

    #[test]
    fn bad_values_are_refused() {
        let c = ShutterPosition::Centre;
        for fps in [0.0, -24.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                FilmShutter::new(fps, 180.0, c),
                Err(FilmShutterError::Fps(_))
            ));
        }
        for a in [0.0, -1.0, 360.5, f64::NAN] {
            assert!(matches!(
                FilmShutter::new(24.0, a, c),
                Err(FilmShutterError::Angle(_))
            ));
        }
        assert!(FilmShutter::new(24.0, 360.0, c).is_ok());
        let s = FilmShutter::new(24.0, 90.0, c).unwrap();
        assert!(matches!(
            s.interval(f64::NAN),
            Err(FilmShutterError::Frame(_))
        ));
    }

    #[test]
    fn position_names_round_trip() {
        for p in ShutterPosition::ALL {
            assert_eq!(p.name().parse::<ShutterPosition>(), Ok(p));
            assert_eq!(p.to_string(), p.name());
        }
        let e = "center".parse::<ShutterPosition>().unwrap_err();
        assert!(e.to_string().contains("centre, start, end"));
    }
}
