//! The interpolation schemes, by the names the CLI uses; one file a scheme.

use std::fmt;
use std::str::FromStr;

pub mod alexa;
pub mod alexa_local;
pub mod cubic;
pub mod lookat_lerp;
pub mod matrix_lerp;
pub mod screw;
pub mod trs_slerp;

pub use alexa::Alexa;
pub use alexa_local::AlexaLocal;
pub use cubic::{Cubic, HermiteKey, HermiteTrack};
pub use lookat_lerp::LookAtLerp;
pub use matrix_lerp::MatrixLerp;
pub use screw::Screw;
pub use trs_slerp::TrsSlerp;

/// One way of interpolating between two camera keys.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Scheme {
    /// `matrix-lerp`: element-wise (1−s)·A + s·B ([`MatrixLerp`]).
    MatrixLerp,
    /// `lookat-lerp`: lerp eye, look and up, then LookAt ([`LookAtLerp`]).
    LookAtLerp,
    /// `trs-slerp`: lerp T, slerp R, lerp S of the polar decomposition ([`TrsSlerp`]).
    TrsSlerp,
    /// `alexa`: exp((1−s)·log A + s·log B) ([`Alexa`]).
    Alexa,
    /// `alexa-local`: Alexa's formula in the frame of the segment's middle pose
    /// ([`AlexaLocal`]).
    AlexaLocal,
    /// `screw`: dual-quaternion ScLERP of the rigid part, lerp of the stretch ([`Screw`]).
    Screw,
    /// `cubic`: C1 through every key: Hermite T and S with non-uniform Catmull–Rom
    /// tangents, a cumulative-Bézier quaternion spline for R ([`Cubic`]).
    Cubic,
}

impl Scheme {
    /// Every scheme, in the order the CLI lists them.
    pub const ALL: [Scheme; 7] = [
        Scheme::MatrixLerp,
        Scheme::LookAtLerp,
        Scheme::TrsSlerp,
        Scheme::Alexa,
        Scheme::AlexaLocal,
        Scheme::Screw,
        Scheme::Cubic,
    ];

    /// The scheme's name as the CLI and scene files spell it.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::MatrixLerp => "matrix-lerp",
            Scheme::LookAtLerp => "lookat-lerp",
            Scheme::TrsSlerp => "trs-slerp",
            Scheme::Alexa => "alexa",
            Scheme::AlexaLocal => "alexa-local",
            Scheme::Screw => "screw",
            Scheme::Cubic => "cubic",
        }
    }

    /// True for the schemes built on a rotation (polar factor or log): they refuse
    /// reflections (det < 0) and keep rigid keys rigid.
    pub fn is_rotation_based(self) -> bool {
        matches!(
            self,
            Scheme::TrsSlerp | Scheme::Alexa | Scheme::AlexaLocal | Scheme::Screw | Scheme::Cubic
        )
    }
}

impl fmt::Display for Scheme {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The error of parsing a scheme name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown scheme `{0}`: expected one of matrix-lerp, lookat-lerp, trs-slerp, alexa, alexa-local, screw, cubic")]
pub struct UnknownScheme(pub String);

impl FromStr for Scheme {
    type Err = UnknownScheme;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Scheme::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| UnknownScheme(s.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for s in Scheme::ALL {
            assert_eq!(s.name().parse::<Scheme>(), Ok(s));
            assert_eq!(s.to_string(), s.name());
        }
        assert!("lerp".parse::<Scheme>().is_err());
    }
}

#[cfg(test)]
mod tests_per_scheme;
