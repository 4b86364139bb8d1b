//! Friction laws between capsule and floor: Coulomb with a static coefficient
//! at or above the kinetic one, and direction-dependent (anisotropic)
//! coefficients for forward and backward sliding.

use serde::Serialize;

use super::mode::Mode;
use crate::error::num;

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
/// Coulomb friction coefficients (dimensionless), static and kinetic, per sliding direction.
pub struct Friction {
    /// Stick holds while the needed forward push is within static_fwd · N …
    pub static_fwd: f64,
    /// … and the needed backward push within static_bwd · N.
    pub static_bwd: f64,
    /// Sliding forward (slip+) feels kinetic_fwd · N.
    pub kinetic_fwd: f64,
    /// Sliding backward (slip−) feels kinetic_bwd · N.
    pub kinetic_bwd: f64,
}

impl Friction {
    /// The same coefficient μ for both directions, static and kinetic.
    pub fn isotropic(mu: f64) -> Friction {
        Friction { static_fwd: mu, static_bwd: mu, kinetic_fwd: mu, kinetic_bwd: mu }
    }

    /// The kinetic coefficient of a slip mode (0 in stick).
    #[inline]
    pub fn kinetic(&self, mode: Mode) -> f64 {
        match mode {
            Mode::SlipPos => self.kinetic_fwd,
            Mode::SlipNeg => self.kinetic_bwd,
            Mode::Stick => 0.0,
        }
    }

    /// Whether a held capsule stays held: −μ_s− n ≤ D ≤ μ_s+ n.
    #[inline]
    pub fn holds(&self, drive: f64, normal: f64) -> bool {
        drive <= self.static_fwd * normal && drive >= -self.static_bwd * normal
    }

    /// Build from the scene keys: `mu` means every coefficient; `mu_static` /
    /// `mu_kinetic` (isotropic) or `mu_forward` / `mu_backward` (static =
    /// kinetic per direction) refine it. Errors name the offending key.
    pub fn from_keys(
        mu: f64,
        mu_static: Option<f64>,
        mu_kinetic: Option<f64>,
        mu_forward: Option<f64>,
        mu_backward: Option<f64>,
    ) -> Result<Friction, (&'static str, String)> {
        for (k, v) in [
            ("mu", Some(mu)),
            ("mu_static", mu_static),
            ("mu_kinetic", mu_kinetic),
            ("mu_forward", mu_forward),
            ("mu_backward", mu_backward),
        ] {
            if let Some(v) = v {
                if !v.is_finite() {
                    return Err((k, format!("{} must be a finite number", num(v))));
                }
                if v < 0.0 {
                    return Err((k, format!("{} must be >= 0", num(v))));
                }
            }
        }
        let anisotropic = mu_forward.is_some() || mu_backward.is_some();
        let split = mu_static.is_some() || mu_kinetic.is_some();
        if anisotropic && split {
            return Err((
                if mu_static.is_some() { "mu_static" } else { "mu_kinetic" },
                "give mu_static/mu_kinetic or mu_forward/mu_backward, not both".into(),
            ));
        }
        if anisotropic {
            let (f, b) = (mu_forward.unwrap_or(mu), mu_backward.unwrap_or(mu));
            return Ok(Friction { static_fwd: f, static_bwd: b, kinetic_fwd: f, kinetic_bwd: b });
        }
        let (s, k) = (mu_static.unwrap_or(mu), mu_kinetic.unwrap_or(mu));
        if s < k {
            return Err((
                if mu_static.is_some() { "mu_static" } else { "mu_kinetic" },
                format!(
                    "mu_static = {} is below mu_kinetic = {}; static friction must be >= kinetic",
                    num(s),
                    num(k)
                ),
            ));
        }
        Ok(Friction { static_fwd: s, static_bwd: s, kinetic_fwd: k, kinetic_bwd: k })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_mu_means_every_coefficient() {
        assert_eq!(
            Friction::from_keys(0.2, None, None, None, None).unwrap(),
            Friction::isotropic(0.2)
        );
    }

    #[test]
    fn static_below_kinetic_is_rejected() {
        let e = Friction::from_keys(0.1, Some(0.05), Some(0.1), None, None).unwrap_err();
        assert_eq!(e.0, "mu_static");
        assert!(e.1.contains("below mu_kinetic"));
    }

    #[test]
    fn mixing_laws_and_negative_values_are_rejected() {
        assert!(Friction::from_keys(0.1, Some(0.2), None, Some(0.1), None).is_err());
        assert_eq!(
            Friction::from_keys(0.1, None, None, Some(-0.1), None).unwrap_err().0,
            "mu_forward"
        );
    }

    #[test]
    fn anisotropic_sets_both_directions() {
        let f = Friction::from_keys(0.1, None, None, None, Some(0.3)).unwrap();
        assert_eq!((f.kinetic(Mode::SlipPos), f.kinetic(Mode::SlipNeg)), (0.1, 0.3));
        assert!(f.holds(0.09, 1.0) && !f.holds(0.11, 1.0) && f.holds(-0.29, 1.0));
    }
}
