//! One frame of a shot: the scene with the camera's shutter set to that frame's interval
//! ([`FilmClock::interval`]) and the sampler seeded by the frame, a pure function of
//! (scene, frame number, seed) so that a frame rendered alone or inside a range is the
//! same picture bit for bit.

use crate::film::FilmClock;

use super::SceneDesc;

/// Why a scene has no frame to give.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FrameError {
    /// The scene fixes one interval (`camera.shutter = [open, close]`).
    #[error("the scene's `camera.shutter` fixes one interval, so it has no frames: give the film shutter (`camera.fps`, optionally `shutter_angle`, `shutter_position`, `frame_offset`) instead to render by frame number")]
    NoFilmShutter,
}

/// The sampler seed of frame `frame` of a scene seeded `seed`: the high 32 bits of
/// SplitMix64 (Steele, Lea & Flood 2014, "Fast splittable pseudorandom number
/// generators"; Vigna's `splitmix64.c`) advanced once from the state
/// `seed << 32 | frame`, that is of `mix(state + 0x9E3779B97F4A7C15)` with
/// `mix(z) = z₂ ^ (z₂ >> 31)`, `z₁ = (z ^ (z >> 30)) · 0xBF58476D1CE4E5B9`,
/// `z₂ = (z₁ ^ (z₁ >> 27)) · 0x94D049BB133111EB` (wrapping). A bijection of the 64-bit
/// state, so no two (seed, frame) pairs share a state.
#[must_use]
pub fn frame_seed(seed: u32, frame: u32) -> u32 {
    let mut z = ((u64::from(seed) << 32) | u64::from(frame)).wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 32) as u32
}

impl SceneDesc {
    /// Frame `frame` of the shot: the same scene with the camera's shutter
    /// [`FilmClock::interval`]`(frame)` (warp and rolling shutter kept), the frame's time
    /// [`FilmClock::time`]`(frame)` (where its camera cuts belong), and the seed
    /// [`frame_seed`]`(image.seed, frame)`. Tables and the render origin follow from the
    /// shutter, so the renderer sizes every table for this frame's interval alone.
    ///
    /// # Errors
    /// [`FrameError::NoFilmShutter`] when [`SceneDesc::film`] is `None`.
    pub fn at_frame(&self, frame: u32) -> Result<SceneDesc, FrameError> {
        let clock: FilmClock = self.film.ok_or(FrameError::NoFilmShutter)?;
        let (open, close) = clock
            .interval(f64::from(frame))
            .expect("a u32 frame is finite");
        let mut out = self.clone();
        out.camera.shutter.open = open;
        out.camera.shutter.close = close;
        out.camera.frame_time = Some(clock.time(f64::from(frame)));
        out.image.seed = frame_seed(self.image.seed, frame);
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::super::file::parse_scene;
    use super::*;

    /// Two keys at 0 s and 1 s; `extra` goes into `[camera]`.
    fn scene(extra: &str) -> SceneDesc {
        let text = format!(
            "[image]\nseed = 7\n[camera]\n{extra}\n[[camera.keys]]\ntime = 0.0\neye = [0.0, 0.0, 5.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\nfov = 40.0\n[[camera.keys]]\ntime = 1.0\neye = [1.0, 0.0, 5.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 1.0, 0.0]\nfov = 40.0\n"
        );
        parse_scene(&text, Path::new("s.toml")).unwrap()
    }

    #[test]
    fn frame_seed_is_splitmix64() {
        // Reference outputs of splitmix64.c's next() from state 0 (0xE220A8397B1DCDAF,
        // its well-known first value) and from 7 << 32 | 3 (computed in Python from the
        // same constants).
        assert_eq!(frame_seed(0, 0), 0xE220_A839);
        assert_eq!(frame_seed(7, 3), 0xFD32_3448);
        assert_ne!(frame_seed(7, 3), frame_seed(3, 7));
    }

    #[test]
    fn a_frame_exposes_its_own_interval_with_its_own_seed() {
        // No film fields: 24 fps, 180°, centred: frame f is [(f − ¼)/24, (f + ¼)/24].
        let s = scene("");
        assert_eq!(s.film, Some(FilmClock::DEFAULT));
        for f in [1u32, 12, 24] {
            let at = s.at_frame(f).unwrap();
            let ff = f64::from(f);
            assert!((at.camera.shutter.open - (ff - 0.25) / 24.0).abs() < 1e-15);
            assert!((at.camera.shutter.close - (ff + 0.25) / 24.0).abs() < 1e-15);
            assert_eq!(at.image.seed, frame_seed(7, f));
            assert_eq!(at.image.width, s.image.width);
        }
        // The plain scene keeps the keys' span and the scene's own seed.
        assert_eq!((s.camera.shutter.open, s.camera.shutter.close), (0.0, 1.0));
        assert_eq!(s.image.seed, 7);
        // 25 fps, 90° opening at the frame, frame 1 at time 0: frame 26 opens at 1 s.
        let s =
            scene("fps = 25\nshutter_angle = 90\nshutter_position = \"start\"\nframe_offset = 1");
        let at = s.at_frame(26).unwrap();
        assert_eq!(at.camera.shutter.open, 1.0);
        assert!((at.camera.shutter.close - (1.0 + 0.25 / 25.0)).abs() < 1e-15);
        // Without `camera.frame`, the plain render exposes the frame at the first key.
        assert_eq!(s.camera.shutter.open, 0.0);
    }

    #[test]
    fn an_explicit_shutter_has_no_frames() {
        let s = scene("shutter = [0.0, 0.5]");
        assert_eq!(s.film, None);
        assert_eq!(s.at_frame(1).unwrap_err(), FrameError::NoFilmShutter);
    }
}
