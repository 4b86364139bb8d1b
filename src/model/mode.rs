//! Contact modes of the capsule on the floor.

use serde::{Deserialize, Serialize};

/// What the capsule does against the floor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Mode {
    /// Sliding forward, ẋ > 0.
    #[serde(rename = "slip+")]
    SlipPos,
    /// Sliding backward, ẋ < 0.
    #[serde(rename = "slip-")]
    SlipNeg,
    /// At rest, ẋ = 0, friction inside the cone.
    #[serde(rename = "stick")]
    Stick,
}

impl Mode {
    /// sgn(ẋ) in this mode.
    pub fn sign(self) -> f64 {
        match self {
            Mode::SlipPos => 1.0,
            Mode::SlipNeg => -1.0,
            Mode::Stick => 0.0,
        }
    }

    /// The slip mode in the direction of `sign` (positive → slip+, otherwise slip−).
    pub fn slip(sign: f64) -> Mode {
        if sign > 0.0 { Mode::SlipPos } else { Mode::SlipNeg }
    }

    /// The mode's name as written in traces and scene files (`slip+`, `slip-`, `stick`).
    pub fn as_str(self) -> &'static str {
        match self {
            Mode::SlipPos => "slip+",
            Mode::SlipNeg => "slip-",
            Mode::Stick => "stick",
        }
    }
}

impl std::fmt::Display for Mode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// What a guard of a contact mode watches (see `Equations::guards`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Guard {
    /// Slip: s·X' reached zero (the capsule stops).
    Stopped,
    /// Stick: the needed friction left the cone forwards.
    BreakForward,
    /// Stick: the needed friction left the cone backwards.
    BreakBackward,
    /// The normal force reached zero (lift-off).
    Liftoff,
    /// Slip: the slip determinant reached zero (Painlevé; an error, not a mode).
    Painleve,
}

impl Guard {
    /// What the guard's value measures, for messages.
    pub fn describe(self) -> &'static str {
        match self {
            Guard::Stopped => "the slip velocity s*X' (a stop when it reaches zero)",
            Guard::BreakForward => {
                "the holding friction's margin to the static limit, forwards (break-away at zero)"
            }
            Guard::BreakBackward => {
                "the holding friction's margin to the static limit, backwards (break-away at zero)"
            }
            Guard::Liftoff => "the normal force (lift-off at zero)",
            Guard::Painleve => "the slip determinant (Painleve at zero)",
        }
    }

    /// The guards of `mode`, in the order of `Equations::guards`' values.
    pub fn of(mode: Mode) -> &'static [Guard; 3] {
        match mode {
            Mode::Stick => &[Guard::BreakForward, Guard::BreakBackward, Guard::Liftoff],
            _ => &[Guard::Stopped, Guard::Liftoff, Guard::Painleve],
        }
    }
}
