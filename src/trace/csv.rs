//! `trace.csv` and `summary.json`, written atomically (temp file + rename) so
//! that a failed run leaves nothing half-written.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::{Summary, Trace};
use crate::error::OutputError;

/// The contract columns first (issue #2), then the energy columns.
pub const COLUMNS: [&str; 19] = [
    "t_s",
    "tau",
    "theta_rad",
    "theta_dot_rad_s",
    "x_m",
    "x_dot_m_s",
    "X",
    "mode",
    "normal_force_n",
    "friction_force_n",
    "torque_nm",
    "power_w",
    "kinetic_energy_j",
    "potential_energy_j",
    "spring_energy_j",
    "motor_work_j",
    "damper_loss_j",
    "friction_loss_j",
    "abs_motor_work_j",
];

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io { path: path.to_path_buf(), source }
}

/// Write `bytes` to `path` through a temporary sibling and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    if let Some(dir) = path.parent() {
        fs::create_dir_all(dir).map_err(io(dir))?;
    }
    let tmp: PathBuf = path.with_extension("partial");
    let result = (|| {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_data()?;
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result.map_err(io(path))
}

/// Rows of strings as CSV bytes (the first row is the header).
pub fn csv_bytes<R: AsRef<[String]>>(rows: &[R]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(vec![]);
    for r in rows {
        w.write_record(r.as_ref())?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

pub fn trace_csv(trace: &Trace) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::with_capacity(trace.samples.len() * 200));
    w.write_record(COLUMNS)?;
    for s in &trace.samples {
        let nums = [s.t_s, s.tau, s.theta_rad, s.theta_dot_rad_s, s.x_m, s.x_dot_m_s, s.x_dimless];
        let rest = [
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
        ];
        let mut rec: Vec<String> = nums.iter().map(f64::to_string).collect();
        rec.push(s.mode.as_str().to_string());
        rec.extend(rest.iter().map(f64::to_string));
        w.write_record(&rec)?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// Write `DIR/trace.csv` and `DIR/summary.json`.
pub fn write_run(dir: &Path, trace: &Trace, summary: &Summary) -> Result<(), OutputError> {
    let csv_path = dir.join("trace.csv");
    let bytes =
        trace_csv(trace).map_err(|source| OutputError::Csv { path: csv_path.clone(), source })?;
    let json_path = dir.join("summary.json");
    let json = serde_json::to_vec_pretty(summary)
        .map_err(|source| OutputError::Json { path: json_path.clone(), source })?;
    write_atomic(&csv_path, &bytes)?;
    write_atomic(&json_path, &json)
}
