//! `capsim sweep` flag values, checked before any work (exit 2 with the
//! flag, what was typed and what would be valid).

use super::CliError;

// The limits live in the library, shared with the Python package.
pub use capsim::analysis::sweep::{
    BOUNDED, MAX_MAP_POINTS, MAX_RECORD, MAX_STEPS, MAX_TRANSIENT, bounded,
};

/// A whole number `min..=max` given to `flag`.
pub fn count(flag: &str, text: &str, min: usize, max: usize) -> Result<usize, CliError> {
    let t = text.trim();
    let valid = format!("a whole number from {min} to {max}");
    match t.parse::<u128>() {
        Ok(n) if (min as u128..=max as u128).contains(&n) => Ok(n as usize),
        Ok(n) if n < min as u128 => Err(CliError::usage(format!("{flag} {text}: must be {valid}"))),
        Ok(_) => Err(CliError::usage(format!("{flag} {text}: too large; must be {valid}"))),
        Err(_) => match t.parse::<f64>() {
            Ok(x) if x.is_finite() && x.fract() == 0.0 && x > max as f64 => Err(CliError::usage(
                format!("{flag} {text}: {} is too large; must be {valid}", super::error::num(x)),
            )),
            _ => Err(CliError::usage(format!("{flag} {text}: must be {valid}"))),
        },
    }
}

/// FROM:TO with finite ends.
pub fn range(flag: &str, s: &str) -> Result<(f64, f64), CliError> {
    let usage = |m: String| CliError::usage(format!("{flag} {s}: {m}"));
    let (a, b) = s.split_once(':').ok_or_else(|| {
        let hint = if s.starts_with('-') {
            format!(" (a negative FROM is read as a flag: write {flag}={s}:TO)")
        } else {
            String::new()
        };
        usage(format!("takes FROM:TO, e.g. 0.1:5.1{hint}"))
    })?;
    let num = |v: &str| -> Result<f64, CliError> {
        v.trim().parse::<f64>().map_err(|_| usage(format!("`{v}` is not a number")))
    };
    let (a, b) = (num(a)?, num(b)?);
    if !(bounded(a) && bounded(b)) {
        return Err(usage(format!("FROM and TO must be {BOUNDED}")));
    }
    Ok((a, b))
}

/// A finite number in [1e-300, 1].
pub fn period_tol(text: &str) -> Result<f64, CliError> {
    match text.trim().parse::<f64>() {
        Ok(x) if capsim::analysis::sweep::valid_period_tol(x) => Ok(x),
        _ => Err(CliError::usage(format!(
            "--period-tol {text}: must be a number from 1e-300 to 1 (dimensionless, e.g. 1e-6)"
        ))),
    }
}

/// `--transient N`, `auto` (cap [`capsim::analysis::poincare::AUTO_TRANSIENT_CAP`])
/// or `auto:CAP`: (periods or cap, auto).
pub fn transient(text: &str) -> Result<(usize, bool), CliError> {
    let t = text.trim();
    let cap = capsim::analysis::poincare::AUTO_TRANSIENT_CAP;
    if t == "auto" {
        return Ok((cap, true));
    }
    if let Some(c) = t.strip_prefix("auto:") {
        return Ok((count("--transient auto:CAP", c, 1, MAX_TRANSIENT)?, true));
    }
    count("--transient", t, 0, MAX_TRANSIENT).map_err(|_| {
        CliError::usage(format!(
            "--transient {text}: must be a whole number from 0 to {MAX_TRANSIENT}, `auto` or `auto:CAP`"
        ))
    })
    .map(|n| (n, false))
}

/// `--shard I/N`: the linear point indices of slice I of N.
pub fn shard(
    s: &str,
    n_points: usize,
) -> Result<((usize, usize), std::ops::Range<usize>), CliError> {
    let usage = |m: String| CliError::usage(format!("--shard {s}: {m}"));
    let (i, n) = s.split_once('/').ok_or_else(|| usage("takes I/N, e.g. 0/10".into()))?;
    let n = count("--shard I/N: N", n, 1, n_points.max(1)).map_err(|_| {
        usage(format!("N must be a whole number from 1 to {} (the points)", n_points.max(1)))
    })?;
    let i = count("--shard I/N: I", i, 0, n - 1)
        .map_err(|_| usage(format!("I must be a whole number from 0 to {}", n - 1)))?;
    let r = capsim::analysis::sweep::shard_range(i, n, n_points)
        .ok_or_else(|| usage(format!("I must be below N, and N at most {}", n_points.max(1))))?;
    Ok(((i, n), r))
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_bound_message_names_the_bound() {
        assert!(super::BOUNDED.contains(&format!("±{:e}", capsim::analysis::sweep::MAX_ABS_VALUE)));
        assert!(
            super::bounded(-1e12) && !super::bounded(1.0000001e12) && !super::bounded(f64::NAN)
        );
    }
}
