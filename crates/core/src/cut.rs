//! Camera cuts at a frame's edges: which frame a `STEP` cut of a camera's exact motion
//! ([`crate::CameraChain::jumps`]) belongs to, and how that frame holds the camera.
//!
//! Blender's still-frame semantics: a camera cut keyed on frame f (at f/fps) means
//! frame f shows the camera after the cut and frame f − 1 the camera before it, and no
//! frame blends across a cut. So a cut in the shutter [open, close] is
//! * on the frame's own time ([`CutPlace::FrameTime`]) or at the opening
//!   ([`CutPlace::Opening`]): it belongs to this frame, which sees the camera after the
//!   cut; from the opening to the cut the camera holds the post-cut pose at the cut
//!   (the sampled time clamped to ≥ τ);
//! * at a close that is not the frame's time ([`CutPlace::Close`]): it belongs to the
//!   next frame; from the cut to the close this frame holds the pre-cut pose (the left
//!   limit at τ);
//! * anywhere else: refused ([`crate::PathError::CameraJumpInShutter`]).
//!
//! glTF key times are f32 (glTF 2.0 §3.11: accessor `FLOAT`), so a cut keyed at f/fps
//! lies up to half an f32 ulp to either side of the f64 time: a cut within one f32 ulp
//! of an edge ([`on_f32_time`]) is on it. The tolerance lives here, at the check, rather
//! than in snapping key times to k/fps when the file is read: key times stay as the file
//! gives them (every other frame and every shot without such a cut is the same motion,
//! bit for bit), it needs no frame rate (an explicit `camera.shutter` gets it too), and
//! one f32 ulp (≈ 1.2e-7 s at 1 s, 7.5e-9 s at 1/24 s) is far below any frame.

use std::fmt;

use glam::DMat4;

use crate::animated::AnimatedTransform;
use crate::error::PathError;
use crate::path::CameraChain;

/// Where in a frame's shutter a held camera cut lies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CutPlace {
    /// At the shutter's opening (not the frame's time): the frame sees the camera after
    /// the cut.
    Opening,
    /// On the frame's own time f/fps: the frame sees the camera after the cut.
    FrameTime,
    /// At the shutter's close (not the frame's time): the cut belongs to the next frame,
    /// this one sees the camera before it.
    Close,
}

/// A camera cut that a frame renders by holding the camera still (module docs): what
/// the renderer says once a frame ([`crate::scene::CameraDesc::held_cuts`]).
#[derive(Clone, Debug, PartialEq)]
pub struct HeldCut {
    /// The cut's time τ as keyed (seconds).
    pub time: f64,
    /// The sampler that makes the cut, e.g. `animations[0].samplers[1]`.
    pub sampler: String,
    /// Where it lies in the shutter.
    pub place: CutPlace,
}

/// The notice, e.g. `the camera cut at t = 1.0416666 s (animations[0].samplers[1]) is on
/// the frame's time: the frame sees the camera after the cut, held still from the
/// opening until the cut` (the time printed as the f32 the file keys).
impl fmt::Display for HeldCut {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "the camera cut at t = {} s ({}) ",
            self.time as f32, self.sampler
        )?;
        f.write_str(match self.place {
            CutPlace::Opening => "is at the shutter's opening: the frame sees the camera after the cut, held still from the opening until the cut",
            CutPlace::FrameTime => "is on the frame's time: the frame sees the camera after the cut, held still from the opening until the cut",
            CutPlace::Close => "is at the shutter's close, so it belongs to the next frame: this frame sees the camera before the cut, held still from the cut to the close",
        })
    }
}

/// True when `time` is within one f32 ulp of `edge` (the spacing of f32 at |edge|): a
/// key time that is the f32 rounding of `edge` (half an ulp off at most) is on it, with
/// room for the f64 rounding of `edge` itself.
#[must_use]
pub fn on_f32_time(time: f64, edge: f64) -> bool {
    let e = edge.abs() as f32;
    let ulp = f64::from(e.next_up()) - f64::from(e);
    (time - edge).abs() <= ulp
}

/// The cuts of one frame's shutter and the hold they ask for.
#[derive(Clone, Debug, PartialEq, Default)]
pub(crate) struct FrameCuts {
    /// Each cut the frame renders by holding, in time order.
    pub held: Vec<HeldCut>,
    /// The latest cut that belongs to this frame after the opening: [open, from) holds
    /// the pose at `from`.
    pub from: Option<f64>,
    /// The earliest cut that belongs to the next frame, at or before the close:
    /// [until, close] holds the left limit at `until`.
    pub until: Option<f64>,
}

/// The cuts of `jumps` (sorted, [`CameraChain::jumps`]) for the shutter [open, close] of
/// a frame at `frame_time` (`None` for an explicit shutter), by the module's rules.
///
/// # Errors
/// [`PathError::CameraJumpInShutter`] for the first cut in (open, close] that is on no
/// edge.
pub(crate) fn frame_cuts(
    jumps: &[(f64, String)],
    open: f64,
    close: f64,
    frame_time: Option<f64>,
) -> Result<FrameCuts, PathError> {
    let mut cuts = FrameCuts::default();
    for (time, sampler) in jumps {
        let t = *time;
        let place = if frame_time.is_some_and(|c| on_f32_time(t, c)) {
            CutPlace::FrameTime
        } else if on_f32_time(t, open) {
            CutPlace::Opening
        } else if on_f32_time(t, close) {
            CutPlace::Close
        } else if t > open && t <= close {
            return Err(PathError::CameraJumpInShutter {
                sampler: sampler.clone(),
                time: t,
                open,
                close,
            });
        } else {
            continue;
        };
        // A cut that the shutter [open, close] as sampled would not see needs no hold.
        let holds = match place {
            CutPlace::Opening | CutPlace::FrameTime => t > open,
            CutPlace::Close => t <= close,
        };
        if !holds {
            continue;
        }
        match place {
            CutPlace::Opening | CutPlace::FrameTime => {
                cuts.from = Some(cuts.from.map_or(t, |f: f64| f.max(t)));
            }
            CutPlace::Close => cuts.until = Some(cuts.until.map_or(t, |u: f64| u.min(t))),
        }
        cuts.held.push(HeldCut {
            time: t,
            sampler: sampler.clone(),
            place,
        });
    }
    Ok(cuts)
}

/// A frame's hold of its camera around the cuts at its edges ([`FrameCuts`]): inside the
/// shutter [open, close], times in [open, from) see the pose at `from`, times in
/// [until, close] the left limit at `until`; every other time the chain itself.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct CutHold {
    open: f64,
    close: f64,
    /// The cut the frame begins with and the chain's pose at it.
    from: Option<(f64, DMat4)>,
    /// The cut the next frame begins with and the chain's left limit at it.
    until: Option<(f64, DMat4)>,
}

/// `transform` on the piece that ends at `until` (its `STEP` channels frozen just
/// before it): continuous there, so its value at `until` is the left limit of the chain.
fn before(transform: &AnimatedTransform, until: f64) -> AnimatedTransform {
    transform.frozen_at(until.next_down())
}

impl CutHold {
    /// The hold of `cuts` on `chain` over [open, close]; `None` when nothing is held.
    pub(crate) fn new(
        chain: &CameraChain,
        cuts: &FrameCuts,
        open: f64,
        close: f64,
    ) -> Option<Self> {
        if cuts.from.is_none() && cuts.until.is_none() {
            return None;
        }
        Some(CutHold {
            open,
            close,
            from: cuts.from.map(|f| (f, chain.world_from_camera(f))),
            until: cuts.until.map(|u| {
                let m = before(&chain.transform, u).world_from_object(u);
                (u, crate::path::without_scale(m))
            }),
        })
    }

    /// The held time and pose at `t`, when `t` is held.
    pub(crate) fn at(&self, t: f64) -> Option<(f64, DMat4)> {
        if let Some((u, m)) = self.until {
            if t >= u && t <= self.close {
                return Some((u, m));
            }
        }
        match self.from {
            Some((f, m)) if t >= self.open && t < f => Some((f, m)),
            _ => None,
        }
    }

    /// True when the held chain is constant over [a, b]; a sound `false` for a span that
    /// leaves the shutter (held and unheld times would meet there).
    pub(crate) fn is_static_within(&self, transform: &AnimatedTransform, a: f64, b: f64) -> bool {
        if a < self.open || b > self.close {
            return false;
        }
        let (mut lo, mut hi) = (a, b);
        if let Some((f, _)) = self.from {
            if b < f {
                return true;
            }
            lo = lo.max(f);
        }
        match self.until {
            Some((u, _)) if a >= u => true,
            Some((u, _)) => {
                hi = hi.min(u);
                lo <= hi && before(transform, u).is_static_within(lo, hi)
            }
            None => transform.is_static_within(lo, hi),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn jumps(times: &[f64]) -> Vec<(f64, String)> {
        times
            .iter()
            .enumerate()
            .map(|(i, &t)| (t, format!("animations[0].samplers[{i}]")))
            .collect()
    }

    #[test]
    fn an_f32_key_time_is_on_the_f64_time_it_rounds() {
        // 25/24 as f32 is 1.04166662693…, 4e-8 s below; 1/24 as f32 is 0.0416666679…,
        // 1.2e-9 s above (the README's frame 1).
        for k in [1.0f64, 25.0, 48.0, 1001.0] {
            let c = k / 24.0;
            let key = f64::from(c as f32);
            assert!(on_f32_time(key, c), "{k}");
            assert!(!on_f32_time(c + 1e-5, c), "{k}");
        }
        assert!(on_f32_time(0.0, 0.0));
        assert!(!on_f32_time(1e-30, 0.0));
    }

    #[test]
    fn cuts_sort_into_their_frames() {
        // Frame 25 at 24 fps, 180°: centred [24.75, 25.25]/24, start [25, 25.5]/24,
        // end [24.5, 25]/24. The cut keyed at f32(25/24) is below 25/24.
        let c = 25.0 / 24.0;
        let tau = f64::from(c as f32);
        let l = 0.5 / 24.0;
        let j = jumps(&[tau]);
        // Centred: on the frame's time, held from the opening.
        let cuts = frame_cuts(&j, c - l / 2.0, c + l / 2.0, Some(c)).unwrap();
        assert_eq!(cuts.from, Some(tau));
        assert_eq!(cuts.until, None);
        assert_eq!(cuts.held[0].place, CutPlace::FrameTime);
        // Start: the cut is a hair before the opening: nothing to hold.
        let cuts = frame_cuts(&j, c, c + l, Some(c)).unwrap();
        assert_eq!(cuts, FrameCuts::default());
        // End: the close is the frame's time: held from the opening.
        let cuts = frame_cuts(&j, c - l, c, Some(c)).unwrap();
        assert_eq!(
            (cuts.from, cuts.held[0].place),
            (Some(tau), CutPlace::FrameTime)
        );
        // A start shutter of 360° on frame 24 closes at 25/24: the next frame's cut.
        let cuts = frame_cuts(&j, 24.0 / 24.0, c, Some(1.0)).unwrap();
        assert_eq!(
            (cuts.until, cuts.held[0].place),
            (Some(tau), CutPlace::Close)
        );
        // 0.3 of the way through a shutter: refused, as before.
        let mid = jumps(&[c - l / 2.0 + 0.3 * l]);
        match frame_cuts(&mid, c - l / 2.0, c + l / 2.0, Some(c)) {
            Err(PathError::CameraJumpInShutter { time, .. }) => assert_eq!(time, mid[0].0),
            other => panic!("{other:?}"),
        }
        // Without a frame time the explicit shutter's edges still hold.
        let cuts = frame_cuts(&jumps(&[0.5]), 0.0, 0.5, None).unwrap();
        assert_eq!(cuts.until, Some(0.5));
    }
}
