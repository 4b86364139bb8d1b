//! Physical (SI) and dimensionless parameter sets, and the one place where
//! they are converted into each other (paper Sec. 2).
//!
//! The scale is (m, l, g): time is measured in 1/ω_n with ω_n = √(g/l),
//! length in l, force in m g, torque and energy in m g l.

use serde::Serialize;

use crate::error::ParamError;

/// Table 1 of the paper: the default robot.
pub const TABLE1_M_KG: f64 = 0.5;
/// Table 1 ball mass m, kg.
pub const TABLE1_SMALL_M_KG: f64 = 0.138;
/// Table 1 rod length l, m.
pub const TABLE1_L_M: f64 = 0.3;
/// Table 1 gravity g, m/s².
pub const TABLE1_G: f64 = 9.81;

/// The units in which the dimensionless model is written.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Scale {
    /// Pendulum (ball) mass m, kg.
    pub m_kg: f64,
    /// Rod length l, m.
    pub l_m: f64,
    /// Gravity g, m/s².
    pub g_m_s2: f64,
}

impl Default for Scale {
    fn default() -> Self {
        Self { m_kg: TABLE1_SMALL_M_KG, l_m: TABLE1_L_M, g_m_s2: TABLE1_G }
    }
}

impl Scale {
    /// ω_n = √(g/l), rad/s.
    pub fn omega_n(&self) -> f64 {
        (self.g_m_s2 / self.l_m).sqrt()
    }
    /// Dimensionless time τ → seconds.
    pub fn t_s(&self, tau: f64) -> f64 {
        tau / self.omega_n()
    }
    /// Seconds → dimensionless time τ.
    pub fn tau(&self, t_s: f64) -> f64 {
        t_s * self.omega_n()
    }
    /// Dimensionless length X → metres.
    pub fn length_m(&self, x_dimless: f64) -> f64 {
        x_dimless * self.l_m
    }
    /// Metres → dimensionless length X = x/l.
    pub fn length_dimless(&self, x_m: f64) -> f64 {
        x_m / self.l_m
    }
    /// A rate d/dτ in SI (1/s): multiply by ω_n.
    pub fn rate(&self, per_tau: f64) -> f64 {
        per_tau * self.omega_n()
    }
    /// Velocity: dX/dτ → dx/dt in m/s.
    pub fn velocity_m_s(&self, v_dimless: f64) -> f64 {
        v_dimless * self.l_m * self.omega_n()
    }
    /// Force unit m g, N.
    pub fn force_n(&self, f_dimless: f64) -> f64 {
        f_dimless * self.m_kg * self.g_m_s2
    }
    /// Torque and energy unit m g l (N·m, J).
    pub fn torque_nm(&self, t_dimless: f64) -> f64 {
        t_dimless * self.m_kg * self.g_m_s2 * self.l_m
    }
    /// Energy unit m g l, J.
    pub fn energy_j(&self, e_dimless: f64) -> f64 {
        self.torque_nm(e_dimless)
    }
    /// Power unit m g l ω_n, W.
    pub fn power_w(&self, p_dimless: f64) -> f64 {
        self.torque_nm(p_dimless) * self.omega_n()
    }

    /// Check that m, l and g are finite and positive.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("m_kg", self.m_kg)?;
        positive("l_m", self.l_m)?;
        positive("g_m_s2", self.g_m_s2)
    }
}

/// The paper's dimensionless parameters (eqs. 5–6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Dimensionless {
    /// λ = M/m.
    pub lambda: f64,
    /// ρ = k/(m l² ω_n²).
    pub rho: f64,
    /// v = c/(m l² ω_n).
    pub v: f64,
    /// h = A/(m l² ω_n²).
    pub h: f64,
    /// ω = Ω/ω_n.
    pub omega: f64,
}

impl Default for Dimensionless {
    /// Table 1.
    fn default() -> Self {
        Self { lambda: 3.6, rho: 0.9, v: 0.6, h: 1.0, omega: 1.7 }
    }
}

impl Dimensionless {
    /// Check that every parameter is finite and all but h are non-negative.
    pub fn validate(&self) -> Result<(), ParamError> {
        non_negative("lambda", self.lambda)?;
        non_negative("rho", self.rho)?;
        non_negative("v", self.v)?;
        finite("h", self.h)?;
        non_negative("omega", self.omega)
    }

    /// The SI parameters of this set on scale `s`.
    pub fn to_physical(&self, s: &Scale) -> Physical {
        let mgl = s.m_kg * s.g_m_s2 * s.l_m; // = m l² ω_n²
        Physical {
            big_m_kg: self.lambda * s.m_kg,
            m_kg: s.m_kg,
            l_m: s.l_m,
            g_m_s2: s.g_m_s2,
            k_nm_per_rad: self.rho * mgl,
            c_nms_per_rad: self.v * mgl / s.omega_n(),
            a_nm: self.h * mgl,
            omega_rad_s: self.omega * s.omega_n(),
        }
    }
}

/// The robot in SI units (paper eqs. 2–4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Physical {
    /// Cart + shell mass M, kg.
    pub big_m_kg: f64,
    /// Ball mass m, kg.
    pub m_kg: f64,
    /// Rod length l, m.
    pub l_m: f64,
    /// Gravity g, m/s².
    pub g_m_s2: f64,
    /// Torsional stiffness k, N·m/rad.
    pub k_nm_per_rad: f64,
    /// Torsional damping c, N·m·s/rad.
    pub c_nms_per_rad: f64,
    /// Torque amplitude A, N·m.
    pub a_nm: f64,
    /// Torque frequency Ω, rad/s.
    pub omega_rad_s: f64,
}

impl Default for Physical {
    fn default() -> Self {
        Dimensionless::default().to_physical(&Scale::default())
    }
}

impl Physical {
    /// Check that all are finite, m, l and g positive, and M, k, c and Ω non-negative.
    pub fn validate(&self) -> Result<(), ParamError> {
        non_negative("M_kg", self.big_m_kg)?;
        positive("m_kg", self.m_kg)?;
        positive("l_m", self.l_m)?;
        positive("g_m_s2", self.g_m_s2)?;
        non_negative("k_nm_per_rad", self.k_nm_per_rad)?;
        non_negative("c_nms_per_rad", self.c_nms_per_rad)?;
        finite("A_nm", self.a_nm)?;
        non_negative("Omega_rad_s", self.omega_rad_s)
    }

    /// The unit scale (m, l, g) of this robot.
    pub fn scale(&self) -> Scale {
        Scale { m_kg: self.m_kg, l_m: self.l_m, g_m_s2: self.g_m_s2 }
    }

    /// The dimensionless parameters and the scale they are measured in.
    pub fn to_dimensionless(&self) -> (Dimensionless, Scale) {
        let s = self.scale();
        let mgl = self.m_kg * self.g_m_s2 * self.l_m;
        let d = Dimensionless {
            lambda: self.big_m_kg / self.m_kg,
            rho: self.k_nm_per_rad / mgl,
            v: self.c_nms_per_rad * s.omega_n() / mgl,
            h: self.a_nm / mgl,
            omega: self.omega_rad_s / s.omega_n(),
        };
        (d, s)
    }
}

fn finite(key: &'static str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ParamError { key, value, rule: "must be a finite number" })
    }
}

fn positive(key: &'static str, value: f64) -> Result<(), ParamError> {
    finite(key, value)?;
    if value > 0.0 { Ok(()) } else { Err(ParamError { key, value, rule: "must be > 0" }) }
}

fn non_negative(key: &'static str, value: f64) -> Result<(), ParamError> {
    finite(key, value)?;
    if value >= 0.0 { Ok(()) } else { Err(ParamError { key, value, rule: "must be >= 0" }) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-14 * a.abs().max(b.abs()).max(1.0)
    }

    #[test]
    fn table1_omega_n_matches_paper() {
        assert!((Scale::default().omega_n() - 5.7184).abs() < 5e-5);
    }

    #[test]
    fn round_trip_dimensionless_physical() {
        let scales = [Scale::default(), Scale { m_kg: 2.0, l_m: 0.05, g_m_s2: 1.62 }];
        let sets = [
            Dimensionless::default(),
            Dimensionless { lambda: 0.0, rho: 5.1, v: 0.01, h: -2.0, omega: 0.3 },
        ];
        for s in &scales {
            for d in &sets {
                let p = d.to_physical(s);
                let (d2, s2) = p.to_dimensionless();
                assert_eq!(s2, *s);
                for (a, b) in [
                    (d.lambda, d2.lambda),
                    (d.rho, d2.rho),
                    (d.v, d2.v),
                    (d.h, d2.h),
                    (d.omega, d2.omega),
                ] {
                    assert!(close(a, b), "{a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn table1_in_si() {
        // c for v = 0.6 is quoted in the paper as 0.0426 kg m² s⁻¹ rad⁻¹.
        let p = Dimensionless::default().to_physical(&Scale::default());
        assert!((p.c_nms_per_rad - 0.0426).abs() < 5e-5);
        assert!((p.big_m_kg - 0.4968).abs() < 1e-12); // λ m = 3.6 · 0.138
    }

    #[test]
    fn scale_conversions_invert() {
        let s = Scale::default();
        assert!(close(s.tau(s.t_s(3.7)), 3.7));
        assert!(close(s.length_dimless(s.length_m(0.42)), 0.42));
    }

    #[test]
    fn rejects_bad_values() {
        let p = Physical { m_kg: 0.0, ..Default::default() };
        assert_eq!(p.validate().unwrap_err().key, "m_kg");
        let p = Physical { k_nm_per_rad: f64::NAN, ..Default::default() };
        assert_eq!(p.validate().unwrap_err().key, "k_nm_per_rad");
        let d = Dimensionless { v: -0.1, ..Default::default() };
        assert_eq!(d.validate().unwrap_err().key, "v");
    }
}
