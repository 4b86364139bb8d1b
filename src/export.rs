//! Plain-data views of library types for bindings and scripts (the Python
//! package): a trace's `trace.csv` columns as one `Vec<f64>` each, and a model's
//! resolved parameters as one JSON document. Nothing here computes physics;
//! every number is read from the same fields the CSV writer reads.

use serde_json::{Value, json};

use crate::control::Input;
use crate::model::{Mode, Model};
use crate::trace::{Sample, Trace};

/// The one column of `trace.csv` that is not a number.
pub const MODE_COLUMN: &str = "mode";

/// The numeric columns of `crate::trace::csv::COLUMNS` (every one but `mode`), in order.
pub const NUMERIC_COLUMNS: [&str; 18] = {
    // COLUMNS without `mode` (index 7), computed so the two cannot drift.
    let all = crate::trace::csv::COLUMNS;
    let mut out = [""; 18];
    let (mut i, mut j) = (0, 0);
    while i < all.len() {
        if i != 7 {
            out[j] = all[i];
            j += 1;
        }
        i += 1;
    }
    out
};

/// One sample's numbers in [`NUMERIC_COLUMNS`] order.
#[inline]
pub fn numeric_row(s: &Sample) -> [f64; 18] {
    [
        s.t_s,
        s.tau,
        s.theta_rad,
        s.theta_dot_rad_s,
        s.x_m,
        s.x_dot_m_s,
        s.x_dimless,
        s.normal_force_n,
        s.friction_force_n,
        s.torque_nm,
        s.power_w,
        s.kinetic_energy_j,
        s.potential_energy_j,
        s.spring_energy_j,
        s.motor_work_j,
        s.damper_loss_j,
        s.friction_loss_j,
        s.abs_motor_work_j,
    ]
}

/// The numeric columns, one `Vec` each in [`NUMERIC_COLUMNS`] order. Samples
/// are transposed in blocks that stay in L1 cache (writing all 18 columns
/// sample by sample was the slowest part of a Python `run`).
pub fn numeric_columns(trace: &Trace) -> Vec<Vec<f64>> {
    const BLOCK: usize = 64;
    let n = trace.samples.len();
    let mut cols: Vec<Vec<f64>> =
        (0..NUMERIC_COLUMNS.len()).map(|_| Vec::with_capacity(n)).collect();
    let mut rows = [[0.0; NUMERIC_COLUMNS.len()]; BLOCK];
    for chunk in trace.samples.chunks(BLOCK) {
        for (row, s) in rows.iter_mut().zip(chunk) {
            *row = numeric_row(s);
        }
        for (j, col) in cols.iter_mut().enumerate() {
            col.extend(rows[..chunk.len()].iter().map(|r| r[j]));
        }
    }
    cols
}

/// The integer code of a mode: its sliding direction sgn(ẋ) (slip− −1,
/// stick 0, slip+ +1).
pub fn mode_code(mode: Mode) -> i8 {
    match mode {
        Mode::SlipNeg => -1,
        Mode::Stick => 0,
        Mode::SlipPos => 1,
    }
}

/// The `mode` column as [`mode_code`]s.
pub fn mode_codes(trace: &Trace) -> Vec<i8> {
    trace.samples.iter().map(|s| mode_code(s.mode)).collect()
}

/// A model's resolved parameters: dimensionless (λ, ρ, v, h, ω), SI (the
/// scene keys' names), the scale, the friction law, the normal force, the
/// initial state (both unit systems), run length, solver and engine settings.
pub fn model_json(model: &Model) -> Value {
    let (p, s, ini) = (model.params(), model.scale(), model.initial());
    let ph = model.physical();
    json!({
        "name": model.name(),
        "description": model.description(),
        "dimensionless": {
            "lambda": p.lambda, "rho": p.rho, "v": p.v, "h": p.h, "omega": p.omega,
        },
        "si": {
            "M_kg": ph.big_m_kg, "m_kg": ph.m_kg, "l_m": ph.l_m, "g_m_s2": ph.g_m_s2,
            "k_nm_per_rad": ph.k_nm_per_rad, "c_nms_per_rad": ph.c_nms_per_rad,
            "A_nm": ph.a_nm, "Omega_rad_s": ph.omega_rad_s,
        },
        "scale": { "m_kg": s.m_kg, "l_m": s.l_m, "g_m_s2": s.g_m_s2, "omega_n_rad_s": s.omega_n() },
        "friction": model.friction(),
        "normal_force": model.normal_force(),
        "input": match model.input() {
            Input::Harmonic => json!("harmonic"),
            Input::Tracking(t) => json!({ "tracking": t }),
        },
        "initial": {
            "theta_rad": ini.theta,
            "theta_dot_rad_s": s.rate(ini.theta_d),
            "x_m": s.length_m(ini.x),
            "x_dot_m_s": s.velocity_m_s(ini.x_d),
            "theta": ini.theta, "theta_d": ini.theta_d, "X": ini.x, "X_d": ini.x_d,
        },
        "duration_tau": model.duration_tau(),
        "duration_s": model.duration_s(),
        "output_interval_tau": model.output_interval_tau(),
        "output_interval_s": s.t_s(model.output_interval_tau()),
        "period_tau": model.period_tau(),
        "ode": model.ode(),
        "engine": model.engine(),
        "sweep": model.sweep().map(|d| json!({
            "param": d.param, "from": d.from, "to": d.to, "steps": d.steps,
        })),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::csv::COLUMNS;

    /// The columns are the CSV's numbers, bit for bit: parsing `trace.csv`
    /// back gives the same f64 (Rust writes the shortest round-trip form).
    #[test]
    fn columns_are_the_csv_values() {
        let model = crate::scene::load(
            "paper-fig6-rho0.9",
            &["run.duration_periods=3".into(), "run.output_interval_s=0.05".into()],
        )
        .unwrap();
        let trace = crate::ode::run(&model).unwrap();
        let bytes = crate::trace::csv::trace_csv(&trace).unwrap();
        let mut r = ::csv::Reader::from_reader(bytes.as_slice());
        let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
        assert_eq!(header, COLUMNS);
        let rows: Vec<::csv::StringRecord> = r.records().map(Result::unwrap).collect();
        assert_eq!(rows.len(), trace.samples.len());
        let names: Vec<&str> = COLUMNS.iter().copied().filter(|c| *c != MODE_COLUMN).collect();
        assert_eq!(names, NUMERIC_COLUMNS);
        let cols = numeric_columns(&trace);
        for (k, name) in NUMERIC_COLUMNS.iter().enumerate() {
            let j = COLUMNS.iter().position(|c| c == name).unwrap();
            assert_eq!(cols[k].len(), rows.len());
            for (i, row) in rows.iter().enumerate() {
                let v = cols[k][i];
                assert_eq!(row[j].parse::<f64>().unwrap().to_bits(), v.to_bits(), "{name}");
            }
        }
        let j = COLUMNS.iter().position(|c| *c == MODE_COLUMN).unwrap();
        for (row, s) in rows.iter().zip(&trace.samples) {
            assert_eq!(&row[j], s.mode.as_str());
            assert_eq!(f64::from(mode_code(s.mode)), s.mode.sign());
        }
    }
}
