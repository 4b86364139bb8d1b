//! The TOML schema of a scene file, as written (SI at the edges). Every table
//! rejects unknown keys; values are checked when compiled into a `Model`.

use serde::Deserialize;

use crate::model::NormalForce;
use crate::model::OdeSettings;
use crate::rigid::EngineSettings;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    pub name: String,
    #[serde(default)]
    pub description: String,
    #[serde(default)]
    pub params: ParamsTable,
    #[serde(default)]
    pub initial: InitialTable,
    #[serde(default)]
    pub run: RunTable,
    #[serde(default)]
    pub model: ModelTable,
    #[serde(default)]
    pub ode: OdeSettings,
    #[serde(default)]
    pub engine: EngineSettings,
    /// Defaults for `capsim sweep` on this scene.
    pub sweep: Option<SweepTable>,
    /// A tracking controller instead of the harmonic torque.
    pub control: Option<ControlTable>,
}

/// `[control]`: the two-stage profile (SI times) and the tracking law.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlTable {
    /// Phase end times t1 … t7, s.
    pub t_s: Vec<f64>,
    /// The profile starts and ends at −θ0 and passes θ0 at t3, rad.
    pub theta0_rad: f64,
    /// P2/P1: the rate left at the end of the progressive stage. Default 0.3.
    pub p2_over_p1: Option<f64>,
    /// PD gains on (θ_d − θ, θ̇_d − θ̇). Defaults 400 1/s², 40 1/s.
    pub kp_per_s2: Option<f64>,
    pub kd_per_s: Option<f64>,
    pub torque_limit_nm: Option<f64>,
}

/// `[sweep]`: the parameter range a scene is meant to be swept over.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepTable {
    /// Dotted scene key, e.g. "params.rho".
    pub param: String,
    pub from: f64,
    pub to: f64,
    pub steps: usize,
}

/// Either the SI set or the dimensionless set (with an optional scale).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct ParamsTable {
    // SI only
    pub M_kg: Option<f64>,
    pub k_nm_per_rad: Option<f64>,
    pub c_nms_per_rad: Option<f64>,
    pub A_nm: Option<f64>,
    pub Omega_rad_s: Option<f64>,
    // dimensionless only
    pub lambda: Option<f64>,
    pub rho: Option<f64>,
    pub v: Option<f64>,
    pub h: Option<f64>,
    pub omega: Option<f64>,
    // both: the SI set's masses and lengths, or the dimensionless set's scale
    pub m_kg: Option<f64>,
    pub l_m: Option<f64>,
    pub g_m_s2: Option<f64>,
    pub mu: Option<f64>,
    // friction laws (either set): static above kinetic, or by direction
    pub mu_static: Option<f64>,
    pub mu_kinetic: Option<f64>,
    pub mu_forward: Option<f64>,
    pub mu_backward: Option<f64>,
}

impl ParamsTable {
    pub fn si_keys(&self) -> Vec<&'static str> {
        let mut k = vec![];
        for (name, v) in [
            ("M_kg", self.M_kg),
            ("k_nm_per_rad", self.k_nm_per_rad),
            ("c_nms_per_rad", self.c_nms_per_rad),
            ("A_nm", self.A_nm),
            ("Omega_rad_s", self.Omega_rad_s),
        ] {
            if v.is_some() {
                k.push(name);
            }
        }
        k
    }

    pub fn dimensionless_keys(&self) -> Vec<&'static str> {
        let mut k = vec![];
        for (name, v) in [
            ("lambda", self.lambda),
            ("rho", self.rho),
            ("v", self.v),
            ("h", self.h),
            ("omega", self.omega),
        ] {
            if v.is_some() {
                k.push(name);
            }
        }
        k
    }
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialTable {
    pub theta_rad: Option<f64>,
    pub theta_dot_rad_s: Option<f64>,
    pub x_m: Option<f64>,
    pub x_dot_m_s: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunTable {
    pub duration_periods: Option<f64>,
    pub duration_s: Option<f64>,
    pub output_interval_s: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelTable {
    pub normal_force: Option<NormalForce>,
}
