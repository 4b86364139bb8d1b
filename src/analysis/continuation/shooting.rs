//! Newton's method on the stroboscopic section: F(z, p) = Pⁿ(z; p) − z.

use super::flow::{Flow, MapImage};
use super::{ContError, Problem};

/// Residual ‖F‖∞ below which a section point is a fixed point (dimensionless).
pub const NEWTON_TOL: f64 = 1e-10;
const MAX_NEWTON: usize = 16;

/// The map at (z, p) with its Jacobian and ∂Pⁿ/∂p (central differences in p).
#[derive(Debug, Clone)]
pub struct Eval {
    /// Pⁿ(z) with Φ.
    pub image: MapImage,
    /// F = Pⁿ(z) − z.
    pub residual: [f64; 3],
    /// ∂Pⁿ/∂p.
    pub dp: [f64; 3],
}

impl Problem {
    /// Pⁿ at (z, p), with its Jacobian when `var`.
    pub fn image(&self, z: [f64; 3], p: f64, var: bool) -> Result<MapImage, ContError> {
        let model = self.model_at(p)?;
        super::check_length(&model, p, self.period)?;
        let flow = Flow::new(&model, self.rtol, self.atol).ok_or(ContError::NoPeriod)?;
        let image = flow.map_until(z, self.period, var, self.cancel_flag());
        image.map_err(|source| ContError::Flow { value: p, source })
    }

    /// The map, residual and parameter derivative at (z, p).
    pub fn eval(&self, z: [f64; 3], p: f64) -> Result<Eval, ContError> {
        let image = self.image(z, p, true)?;
        let residual = [0, 1, 2].map(|i| image.z[i] - z[i]);
        let h = self.dp_step * p.abs().max(1.0);
        // Central, or one-sided where p ± h is no valid value of the key (at
        // the edge of its range: rho - h at rho = 0 is no scene).
        let side = |q: f64| match self.image(z, q, false) {
            Ok(img) => Ok(Ok((q, img.z))),
            Err(e @ ContError::Scene(_)) => Ok(Err(e)),
            Err(e) => Err(e),
        };
        let (a, b) = match (side(p + h)?, side(p - h)?) {
            (Ok(a), Ok(b)) => (a, b),
            (Ok(a), Err(_)) => (a, (p, image.z)),
            (Err(_), Ok(b)) => ((p, image.z), b),
            (Err(e), Err(_)) => return Err(e),
        };
        let dp = [0, 1, 2].map(|i| (a.1[i] - b.1[i]) / (a.0 - b.0));
        Ok(Eval { image, residual, dp })
    }

    /// Newton at fixed p from z0: a fixed point of Pⁿ.
    pub fn newton(&self, z0: [f64; 3], p: f64) -> Result<(Vec<f64>, MapImage), ContError> {
        let mut z = z0;
        for _ in 0..MAX_NEWTON {
            let img = self.image(z, p, true)?;
            let f = [0, 1, 2].map(|i| img.z[i] - z[i]);
            let norm = f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            if norm < NEWTON_TOL {
                return Ok((z.to_vec(), img));
            }
            let a = nalgebra::Matrix3::from_fn(|r, c| img.jac[r][c] - f64::from(u8::from(r == c)));
            let rhs = nalgebra::Vector3::new(-f[0], -f[1], -f[2]);
            let dz = a.lu().solve(&rhs).ok_or(ContError::Singular { value: p })?;
            for i in 0..3 {
                z[i] += dz[i];
            }
            if z[2].abs() < 1e-14 {
                // A stick section point: X' is exactly zero there.
                z[2] = 0.0;
            }
        }
        Err(ContError::NoConvergence { value: p })
    }
}
