//! The two-stage motion profile of the paper's Sec. 4.1 (eq. 8), rebuilt so
//! that it keeps the stated intent and boundary conditions.
//!
//! Eq. (8) as printed is not self-consistent (its phase IV is zero at τ3,
//! where the velocity should be P2; phases V and VII use the wrong origins;
//! eqs. 19–32 mix τ and ωτ). capsim's profile prescribes the pendulum rate
//! with the same seven phases and levels:
//!
//! | phase | interval | θ̇ |
//! | I   | [0, t1)  | 0 → P1 (cosine blend) |
//! | II  | [t1, t2) | P1 |
//! | III | [t2, t3) | P1 → P2 |
//! | IV  | [t3, t4) | P2 → 0 |
//! | V   | [t4, t5) | 0 → −P3 |
//! | VI  | [t5, t6) | −P3 |
//! | VII | [t6, t7) | −P3 → 0 |
//!
//! Cosine blends make θ̇ C¹, so θ is C² and θ̈ is continuous and zero at
//! every phase boundary; θ(0) = −θ0, θ(t3) = θ0, θ(t7) = −θ0, θ̇(0) = θ̇(t7)
//! = 0, periodic with period t7. Given θ0, the times and the ratio r = P2/P1,
//! the levels follow from the two displacement conditions:
//! ∫₀^t3 θ̇ = 2θ0 and ∫_t3^t7 θ̇ = −2θ0.

use serde::Serialize;

#[derive(Debug, Clone, PartialEq, Serialize)]
/// The seven-phase periodic pendulum trajectory θ(t) that the tracking controller follows.
pub struct Profile {
    /// Phase end times t1 … t7 (any time unit; the period is t7).
    pub t: [f64; 7],
    /// Amplitude θ0, rad: θ swings from −θ0 to θ0 and back.
    pub theta0: f64,
    /// Rate level P1 of phase II, rad per time unit of `t`.
    pub p1: f64,
    /// Rate level P2 at the end of phase III (P2 = r P1), rad per time unit of `t`.
    pub p2: f64,
    /// Magnitude P3 of the return rate in phase VI, rad per time unit of `t`.
    pub p3: f64,
}

/// One phase: rate blends from `a` to `b` over [t_start, t_end].
#[derive(Debug, Clone, Copy)]
struct Phase {
    t0: f64,
    t1: f64,
    a: f64,
    b: f64,
    theta_start: f64,
}

impl Profile {
    /// Build from the phase ends, θ0 and r = P2/P1. Errors say what is wrong.
    pub fn new(t: [f64; 7], theta0: f64, p2_over_p1: f64) -> Result<Profile, String> {
        if t[0] <= 0.0 || t.windows(2).any(|w| w[1] <= w[0]) || t.iter().any(|v| !v.is_finite()) {
            return Err(format!("phase ends must increase strictly from > 0: {t:?}"));
        }
        if !(theta0.is_finite() && theta0 > 0.0) {
            return Err(format!("theta0 = {theta0} must be > 0"));
        }
        if !(p2_over_p1.is_finite() && (0.0..=1.0).contains(&p2_over_p1)) {
            return Err(format!("P2/P1 = {} must be in [0, 1]", crate::error::num(p2_over_p1)));
        }
        let d = |i: usize| if i == 0 { t[0] } else { t[i] - t[i - 1] };
        // ∫ over I–III with P1 = 1: ½d1 + d2 + ½(1 + r)d3.
        let unit = 0.5 * d(0) + d(1) + 0.5 * (1.0 + p2_over_p1) * d(2);
        let p1 = 2.0 * theta0 / unit;
        let p2 = p2_over_p1 * p1;
        // IV adds ½P2 d4; V–VII must bring θ back by 2θ0 + ½P2 d4.
        let p3 = (2.0 * theta0 + 0.5 * p2 * d(3)) / (0.5 * d(4) + d(5) + 0.5 * d(6));
        // θ'' in units of ω_n²: beyond the scene's bound on any number the
        // phases are too short for the swing (and the run's state overflows).
        let most = crate::model::MAX_MAGNITUDE;
        if !(p1.abs() <= most && p3.abs() <= most) {
            return Err(format!(
                "the phases are too short for theta0 = {}: the profile's accelerations would be P1 = {p1:.3e}, P3 = {p3:.3e} (theta'' in units of omega_n^2, at most {most:e}); lengthen the phases",
                crate::error::num(theta0)
            ));
        }
        Ok(Profile { t, theta0, p1, p2, p3 })
    }

    /// The period t7, in the time unit of `t`.
    pub fn period(&self) -> f64 {
        self.t[6]
    }

    fn phases(&self) -> [Phase; 7] {
        let (p1, p2, p3) = (self.p1, self.p2, self.p3);
        let lv = [(0.0, p1), (p1, p1), (p1, p2), (p2, 0.0), (0.0, -p3), (-p3, -p3), (-p3, 0.0)];
        let mut out = [Phase { t0: 0.0, t1: 0.0, a: 0.0, b: 0.0, theta_start: 0.0 }; 7];
        let mut th = -self.theta0;
        let mut start = 0.0;
        for i in 0..7 {
            out[i] = Phase { t0: start, t1: self.t[i], a: lv[i].0, b: lv[i].1, theta_start: th };
            th += 0.5 * (lv[i].0 + lv[i].1) * (self.t[i] - start);
            start = self.t[i];
        }
        out
    }

    /// (θ, θ̇, θ̈) at time `t` (wrapped into one period).
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let t = t.rem_euclid(self.period());
        let ph = self.phases();
        let p = ph.iter().find(|p| t < p.t1).unwrap_or(&ph[6]);
        let dur = p.t1 - p.t0;
        let s = ((t - p.t0) / dur).clamp(0.0, 1.0);
        let pi = std::f64::consts::PI;
        let (a, b) = (p.a, p.b);
        let rate = a + (b - a) * 0.5 * (1.0 - (pi * s).cos());
        let acc = (b - a) * 0.5 * pi / dur * (pi * s).sin();
        let theta = p.theta_start + dur * (a * s + (b - a) * 0.5 * (s - (pi * s).sin() / pi));
        (theta, rate, acc)
    }

    /// Which phase (1–7) holds at `t`.
    pub fn phase_at(&self, t: f64) -> usize {
        let t = t.rem_euclid(self.period());
        self.t.iter().position(|&e| t < e).map_or(7, |i| i + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table1() -> Profile {
        Profile::new([0.133, 0.195, 0.275, 0.9, 1.7, 5.8, 6.6], 1.0, 0.3).unwrap()
    }

    #[test]
    fn boundary_conditions_hold() {
        let p = table1();
        let (th0, w0, a0) = p.eval(0.0);
        assert!((th0 + 1.0).abs() < 1e-12 && w0.abs() < 1e-12 && a0.abs() < 1e-12);
        let (th3, w3, _) = p.eval(0.275 - 1e-12);
        assert!((th3 - 1.0).abs() < 1e-9 && (w3 - p.p2).abs() < 1e-9);
        let (th7, w7, a7) = p.eval(6.6 - 1e-12);
        assert!((th7 + 1.0).abs() < 1e-9 && w7.abs() < 1e-9 && a7.abs() < 1e-8);
    }

    #[test]
    fn theta_rate_and_acceleration_are_continuous() {
        let p = table1();
        let eps = 1e-9;
        for &tb in &p.t[..6] {
            let (a, b) = (p.eval(tb - eps), p.eval(tb + eps));
            assert!(
                (a.0 - b.0).abs() < 1e-7 && (a.1 - b.1).abs() < 1e-6 && (a.2 - b.2).abs() < 1e-5,
                "at {tb}: {a:?} {b:?}"
            );
        }
        // θ̇ is the derivative of θ (finite differences).
        for i in 1..600 {
            let t = i as f64 * 0.011;
            let fd = (p.eval(t + 1e-6).0 - p.eval(t - 1e-6).0) / 2e-6;
            assert!((fd - p.eval(t).1).abs() < 1e-5, "at {t}");
        }
    }

    #[test]
    fn bad_profiles_are_rejected() {
        assert!(Profile::new([0.1, 0.05, 0.3, 0.4, 0.5, 0.6, 0.7], 1.0, 0.3).is_err());
        assert!(Profile::new([0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7], -1.0, 0.3).is_err());
    }
}

/// The rate of eq. (8) exactly as printed, for comparison: τ in the paper's
/// dimensionless time, `t` = [τ1 … τ7], levels P1, P2, P3 and ω.
pub fn paper_eq8_rate(tau: f64, t: &[f64; 7], p1: f64, p2: f64, p3: f64, omega: f64) -> f64 {
    let [t1, t2, t3, t4, t5, t6, _t7] = *t;
    if tau < t1 {
        p1 * omega * (omega * tau).sin()
    } else if tau < t2 {
        p1 * omega
    } else if tau < t3 {
        p1 * omega * (omega * tau - t2).sin()
    } else if tau < t4 {
        (t3 - tau) / (t3 - t2) * p2
    } else if tau < t5 {
        (t3 - tau) / (t4 - t3) * p3
    } else if tau < t6 {
        -p3
    } else {
        (t6 - tau) / (t5 - t6) * p3
    }
}

/// Jumps of eq. (8)'s rate at the phase boundaries τ1 … τ6 (right minus left).
pub fn paper_eq8_jumps(t: &[f64; 7], p1: f64, p2: f64, p3: f64, omega: f64) -> [f64; 6] {
    let mut j = [0.0; 6];
    for (i, &b) in t[..6].iter().enumerate() {
        let e = 1e-9 * b.max(1.0);
        j[i] = paper_eq8_rate(b + e, t, p1, p2, p3, omega)
            - paper_eq8_rate(b - e, t, p1, p2, p3, omega);
    }
    j
}

#[cfg(test)]
mod paper_tests {
    use super::*;

    /// Eq. (8) as printed, on Table 1's timings (τ = ω_n t) with the levels of
    /// capsim's Table 1 profile: the rate jumps at every boundary but τ5 and
    /// phase IV starts at 0 where the rate is P2 (docs/profile.md).
    #[test]
    fn paper_eq8_is_discontinuous_on_table1_timings() {
        let wn = (9.81f64 / 0.3).sqrt();
        let t = [0.133, 0.195, 0.275, 0.9, 1.7, 5.8, 6.6].map(|x| x * wn);
        let ours = Profile::new(t, 0.59, 0.3).unwrap();
        let omega = 1.7;
        let j = paper_eq8_jumps(&t, ours.p1 / omega, ours.p2, ours.p3, omega);
        assert!(j[2].abs() > 0.1 * ours.p2, "phase IV starts at 0, not P2: jump {}", j[2]);
        assert!(j.iter().filter(|x| x.abs() > 1e-6).count() >= 4, "{j:?}");
        // At τ3 eq. (8) gives 0 for phase IV where the boundary condition wants P2.
        assert_eq!(paper_eq8_rate(t[2], &t, ours.p1 / omega, ours.p2, ours.p3, omega), 0.0);
    }
}
