//! The TOML schema of a scene file, as written (SI at the edges). Every table
//! rejects unknown keys; values are checked when compiled into a `Model`.

use serde::Deserialize;

use crate::model::NormalForce;
use crate::model::OdeSettings;
use crate::rigid::EngineSettings;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
/// A scene file as parsed, before validation.
pub struct SceneFile {
    /// Scene name, shown in reports and traces.
    pub name: String,
    #[serde(default)]
    /// Free text describing the scene.
    pub description: String,
    #[serde(default)]
    /// `[params]`: the robot and friction parameters.
    pub params: ParamsTable,
    #[serde(default)]
    /// `[initial]`: the initial state.
    pub initial: InitialTable,
    #[serde(default)]
    /// `[run]`: duration and output interval.
    pub run: RunTable,
    #[serde(default)]
    /// `[model]`: choices of the analytic model.
    pub model: ModelTable,
    #[serde(default)]
    /// `[ode]`: settings of the ODE engine.
    pub ode: OdeSettings,
    #[serde(default)]
    /// `[engine]`: settings of the rigid-body engine.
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
    /// Derivative gain, 1/s (default 40).
    pub kd_per_s: Option<f64>,
    /// Motor torque bound |T|, N m; none if absent.
    pub torque_limit_nm: Option<f64>,
}

/// `[sweep]`: the parameter range a scene is meant to be swept over.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepTable {
    /// Dotted scene key, e.g. "params.rho".
    pub param: String,
    /// First value of the sweep.
    pub from: f64,
    /// Last value of the sweep.
    pub to: f64,
    /// Number of sweep values.
    pub steps: usize,
}

/// Either the SI set or the dimensionless set (with an optional scale).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct ParamsTable {
    // SI only
    /// Cart + shell mass M, kg.
    pub M_kg: Option<f64>,
    /// Torsional stiffness k, N m/rad.
    pub k_nm_per_rad: Option<f64>,
    /// Torsional damping c, N m s/rad.
    pub c_nms_per_rad: Option<f64>,
    /// Torque amplitude A, N m.
    pub A_nm: Option<f64>,
    /// Torque frequency Ω, rad/s.
    pub Omega_rad_s: Option<f64>,
    // dimensionless only
    /// λ = M/m (dimensionless).
    pub lambda: Option<f64>,
    /// ρ = k/(m g l) (dimensionless).
    pub rho: Option<f64>,
    /// v = c/(m l² ω_n) (dimensionless).
    pub v: Option<f64>,
    /// h = A/(m g l) (dimensionless).
    pub h: Option<f64>,
    /// ω = Ω/ω_n (dimensionless).
    pub omega: Option<f64>,
    // both: the SI set's masses and lengths, or the dimensionless set's scale
    /// Ball mass m, kg.
    pub m_kg: Option<f64>,
    /// Rod length l, m.
    pub l_m: Option<f64>,
    /// Gravity g, m/s².
    pub g_m_s2: Option<f64>,
    /// Coulomb friction coefficient μ (dimensionless), for every coefficient unless refined.
    pub mu: Option<f64>,
    // friction laws (either set): static above kinetic, or by direction
    /// Static friction coefficient, both directions (dimensionless).
    pub mu_static: Option<f64>,
    /// Kinetic friction coefficient, both directions (dimensionless).
    pub mu_kinetic: Option<f64>,
    /// Friction coefficient for forward sliding, static = kinetic (dimensionless).
    pub mu_forward: Option<f64>,
    /// Friction coefficient for backward sliding, static = kinetic (dimensionless).
    pub mu_backward: Option<f64>,
}

impl SceneFile {
    /// Every number the scene gives, with its dotted key (the settings of
    /// the engines included), for the one magnitude check all of them pass.
    pub fn numbers(&self) -> Vec<(std::borrow::Cow<'static, str>, f64)> {
        let p = &self.params;
        let mut v: Vec<(std::borrow::Cow<'static, str>, Option<f64>)> = [
            ("params.M_kg", p.M_kg),
            ("params.k_nm_per_rad", p.k_nm_per_rad),
            ("params.c_nms_per_rad", p.c_nms_per_rad),
            ("params.A_nm", p.A_nm),
            ("params.Omega_rad_s", p.Omega_rad_s),
            ("params.lambda", p.lambda),
            ("params.rho", p.rho),
            ("params.v", p.v),
            ("params.h", p.h),
            ("params.omega", p.omega),
            ("params.m_kg", p.m_kg),
            ("params.l_m", p.l_m),
            ("params.g_m_s2", p.g_m_s2),
            ("params.mu", p.mu),
            ("params.mu_static", p.mu_static),
            ("params.mu_kinetic", p.mu_kinetic),
            ("params.mu_forward", p.mu_forward),
            ("params.mu_backward", p.mu_backward),
            ("initial.theta_rad", self.initial.theta_rad),
            ("initial.theta_dot_rad_s", self.initial.theta_dot_rad_s),
            ("initial.x_m", self.initial.x_m),
            ("initial.x_dot_m_s", self.initial.x_dot_m_s),
            ("run.duration_periods", self.run.duration_periods),
            ("run.duration_s", self.run.duration_s),
            ("run.output_interval_s", self.run.output_interval_s),
            ("ode.rtol", Some(self.ode.rtol)),
            ("ode.atol", Some(self.ode.atol)),
            ("ode.max_step", Some(self.ode.max_step)),
            ("engine.dt_s", Some(self.engine.dt_s)),
            ("engine.contact_hz", Some(self.engine.contact_hz)),
            ("engine.contact_damping_ratio", Some(self.engine.contact_damping_ratio)),
            ("engine.joint_hz", Some(self.engine.joint_hz)),
            ("engine.pendulum_inertia_kgm2", Some(self.engine.pendulum_inertia_kgm2)),
            ("engine.patch_half_width_m", Some(self.engine.patch_half_width_m)),
            ("engine.stick_speed_m_s", Some(self.engine.stick_speed_m_s)),
        ]
        .into_iter()
        .map(|(k, x)| (k.into(), x))
        .collect();
        if let Some(c) = &self.control {
            v.extend(
                c.t_s
                    .iter()
                    .enumerate()
                    .map(|(i, &t)| (format!("control.t_s[{i}]").into(), Some(t))),
            );
            for (k, x) in [
                ("control.theta0_rad", Some(c.theta0_rad)),
                ("control.p2_over_p1", c.p2_over_p1),
                ("control.kp_per_s2", c.kp_per_s2),
                ("control.kd_per_s", c.kd_per_s),
                ("control.torque_limit_nm", c.torque_limit_nm),
            ] {
                v.push((k.into(), x));
            }
        }
        if let Some(s) = &self.sweep {
            v.push(("sweep.from".into(), Some(s.from)));
            v.push(("sweep.to".into(), Some(s.to)));
        }
        v.into_iter().filter_map(|(k, x)| x.map(|x| (k, x))).collect()
    }
}

impl ParamsTable {
    /// The SI-only keys that are set.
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

    /// The dimensionless-only keys that are set.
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
/// `[initial]`: the initial state; unset values are zero (θ starts on the profile in a tracking scene).
pub struct InitialTable {
    /// Initial pendulum angle, rad.
    pub theta_rad: Option<f64>,
    /// Initial pendulum rate, rad/s.
    pub theta_dot_rad_s: Option<f64>,
    /// Initial cart position, m.
    pub x_m: Option<f64>,
    /// Initial cart velocity, m/s.
    pub x_dot_m_s: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
/// `[run]`: how long to run and how often to sample.
pub struct RunTable {
    /// Duration in periods of the input (2π/Ω, or the tracking profile's period); exclusive with `duration_s`.
    pub duration_periods: Option<f64>,
    /// Duration, s (exclusive with `duration_periods`).
    pub duration_s: Option<f64>,
    /// Sampling interval of the trace, s.
    pub output_interval_s: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
/// `[model]`: choices of the analytic model.
pub struct ModelTable {
    /// Which normal force the friction law sees (default `rigid`).
    pub normal_force: Option<NormalForce>,
}
