//! How a renderer gets the camera at a ray's time: the lookup modes by the names the
//! CLI and scene files use.

use std::fmt;
use std::str::FromStr;

/// How a renderer gets the camera at a ray's time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Lookup {
    /// The table entry nearest in time ([`super::CameraTable::nearest`]).
    Nearest,
    /// Element-wise blend of the two neighbouring entries ([`super::CameraTable::linear`]).
    Linear,
    /// Evaluate the path itself.
    Exact,
}

impl Lookup {
    /// Every lookup, in the order the CLI lists them.
    pub const ALL: [Lookup; 3] = [Lookup::Nearest, Lookup::Linear, Lookup::Exact];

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

/// The error of parsing a lookup name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown lookup `{0}`: expected nearest, linear or exact")]
pub struct UnknownLookup(pub String);

impl FromStr for Lookup {
    type Err = UnknownLookup;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Lookup::ALL
            .into_iter()
            .find(|l| l.name() == s)
            .ok_or_else(|| UnknownLookup(s.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for l in Lookup::ALL {
            assert_eq!(l.name().parse::<Lookup>(), Ok(l));
            assert_eq!(l.to_string(), l.name());
        }
        assert_eq!("linear".parse::<Lookup>(), Ok(Lookup::Linear));
        assert!("bilinear".parse::<Lookup>().is_err());
        assert_eq!(
            "bilinear".parse::<Lookup>().unwrap_err().to_string(),
            "unknown lookup `bilinear`: expected nearest, linear or exact"
        );
    }
}
