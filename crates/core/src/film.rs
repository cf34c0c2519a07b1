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
//!
//! A [`FilmClock`] adds where frame numbers start: frame f sits at key time
//! (f − frame_offset) / fps. The default offset 0 is Blender's glTF exporter, which writes
//! key times as frame / fps with no slide to zero (frame 1 at 1/24 s); a file whose first
//! frame 1 is keyed at time 0 takes `frame_offset = 1`.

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
    /// A frame offset that is not finite.
    #[error("frame offset {0} must be finite")]
    FrameOffset(f64),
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

/// Frame numbers on the key-time axis: a film shutter and the frame that sits at time 0
/// (module docs). Frame f is at (f − frame_offset) / fps and exposes
/// [`FilmShutter::interval`]`(f − frame_offset)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmClock {
    /// Frame rate, angle and position of the exposure.
    pub shutter: FilmShutter,
    /// The frame number at key time 0 (finite; 0 by default).
    pub frame_offset: f64,
}

impl FilmClock {
    /// The frame rate where a scene gives none: 24 fps, film's.
    pub const DEFAULT_FPS: f64 = 24.0;

    /// The clock of a scene that names no film shutter: 24 fps, a 180° shutter centred on
    /// the frame, frame 0 at time 0; frame f exposes [(f − ¼)/24, (f + ¼)/24] s.
    pub const DEFAULT: FilmClock = FilmClock {
        shutter: FilmShutter {
            fps: FilmClock::DEFAULT_FPS,
            angle_deg: FilmShutter::DEFAULT_ANGLE_DEG,
            position: ShutterPosition::Centre,
        },
        frame_offset: 0.0,
    };

    /// A checked clock.
    ///
    /// # Errors
    /// [`FilmShutterError::FrameOffset`] for a non-finite offset.
    pub fn new(shutter: FilmShutter, frame_offset: f64) -> Result<FilmClock, FilmShutterError> {
        if !frame_offset.is_finite() {
            return Err(FilmShutterError::FrameOffset(frame_offset));
        }
        Ok(FilmClock {
            shutter,
            frame_offset,
        })
    }

    /// The key time of frame `frame`: (frame − frame_offset) / fps.
    pub fn time(&self, frame: f64) -> f64 {
        (frame - self.frame_offset) / self.shutter.fps
    }

    /// The frame at key time `t`: t · fps + frame_offset (the inverse of
    /// [`FilmClock::time`] up to rounding).
    pub fn frame_at(&self, t: f64) -> f64 {
        t * self.shutter.fps + self.frame_offset
    }

    /// [open, close] of frame `frame`: [`FilmShutter::interval`] of frame − frame_offset.
    ///
    /// # Errors
    /// [`FilmShutterError::Frame`] for a non-finite frame.
    pub fn interval(&self, frame: f64) -> Result<(f64, f64), FilmShutterError> {
        if !frame.is_finite() {
            return Err(FilmShutterError::Frame(frame));
        }
        self.shutter.interval(frame - self.frame_offset)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_clock_is_24_fps_180_degrees_centred() {
        // Frame f exposes [(f − ¼)/24, (f + ¼)/24] (issue 12), for frames 0, 1, 7, 48.
        for f in [0.0, 1.0, 7.0, 48.0] {
            let (open, close) = FilmClock::DEFAULT.interval(f).unwrap();
            assert!(
                (open - (f - 0.25) / 24.0).abs() < 1e-15,
                "frame {f}: {open}"
            );
            assert!(
                (close - (f + 0.25) / 24.0).abs() < 1e-15,
                "frame {f}: {close}"
            );
            assert_eq!(FilmClock::DEFAULT.time(f), f / 24.0);
        }
    }

    #[test]
    fn frame_offset_moves_frame_numbers_along_time() {
        // A file keyed from time 0 for frame 1: frame 1 at t = 0, frame 25 at t = 1 s.
        let shutter = FilmShutter::new(24.0, 360.0, ShutterPosition::Start).unwrap();
        let clock = FilmClock::new(shutter, 1.0).unwrap();
        assert_eq!(clock.time(1.0), 0.0);
        assert_eq!(clock.time(25.0), 1.0);
        assert_eq!(clock.interval(1.0).unwrap(), (0.0, 1.0 / 24.0));
        assert_eq!(clock.frame_at(1.0), 25.0);
        assert!(matches!(
            FilmClock::new(shutter, f64::NAN),
            Err(FilmShutterError::FrameOffset(_))
        ));
        assert!(matches!(
            clock.interval(f64::INFINITY),
            Err(FilmShutterError::Frame(_))
        ));
    }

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
