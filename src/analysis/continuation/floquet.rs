//! Floquet multipliers of a periodic orbit (the eigenvalues of the map's
//! Jacobian), stability, and the test functions whose sign changes mark
//! bifurcations along a branch.

use nalgebra::linalg::Schur;
use nalgebra::{Complex, Matrix3};
use serde::Serialize;

/// One multiplier, as (re, im).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Multiplier {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Multiplier {
    /// |λ|.
    pub fn abs(&self) -> f64 {
        self.re.hypot(self.im)
    }

    fn c(&self) -> Complex<f64> {
        Complex::new(self.re, self.im)
    }
}

impl std::fmt::Display for Multiplier {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.im == 0.0 {
            write!(f, "{:.6}", self.re)
        } else {
            let s = if self.im < 0.0 { '-' } else { '+' };
            write!(f, "{:.6}{s}{:.6}i", self.re, self.im.abs())
        }
    }
}

/// QR sweeps the Schur decomposition may take. A 3×3 matrix needs a few
/// tens; nalgebra's own `complex_eigenvalues` has no limit, and on a matrix
/// within 1e-11 of the identity (the map over a period of 6e-11, at
/// ω = 1e11 on `paper-fig3`) it never converged: `capsim continue` hung.
const SCHUR_SWEEPS: usize = 1000;

/// The eigenvalues of `m`, largest modulus first (ties: larger real part,
/// then positive imaginary part first). NaN if `m` is not finite, or if the
/// QR iteration converges neither on `m` nor on `m` shifted by its mean
/// eigenvalue (tr m / 3, which is how the near-identity matrices above
/// converge; the shift is tried only then, so that every other result is
/// the same to the bit).
pub fn multipliers(m: &[[f64; 3]; 3]) -> [Multiplier; 3] {
    let nan = [Multiplier { re: f64::NAN, im: f64::NAN }; 3];
    if m.iter().flatten().any(|v| !v.is_finite()) {
        return nan;
    }
    let a = Matrix3::from_fn(|r, c| m[r][c]);
    let schur = |a: Matrix3<f64>| Schur::try_new(a, f64::EPSILON, SCHUR_SWEEPS);
    let shift = a.trace() / 3.0;
    let ev = match schur(a) {
        Some(s) => s.complex_eigenvalues(),
        None => match schur(a - Matrix3::identity() * shift) {
            Some(s) => s.complex_eigenvalues().map(|z| z + shift),
            None => return nan,
        },
    };
    let mut out: Vec<Multiplier> = ev.iter().map(|z| Multiplier { re: z.re, im: z.im }).collect();
    out.sort_by(|x, y| {
        y.abs().total_cmp(&x.abs()).then(y.re.total_cmp(&x.re)).then(y.im.total_cmp(&x.im))
    });
    [out[0], out[1], out[2]]
}

/// Largest |λ|.
pub fn spectral_radius(mu: &[Multiplier; 3]) -> f64 {
    mu.iter().map(Multiplier::abs).fold(0.0, f64::max)
}

/// Asymptotically stable: every |λ| < 1.
pub fn is_stable(mu: &[Multiplier; 3]) -> bool {
    spectral_radius(mu) < 1.0
}

/// Π(λ − 1): changes sign where a real multiplier crosses +1 (a fold, or a
/// branch point where the branch does not turn).
pub fn branch_point_test(mu: &[Multiplier; 3]) -> f64 {
    mu.iter().map(|m| m.c() - 1.0).product::<Complex<f64>>().re
}

/// Π(λ + 1): changes sign where a real multiplier crosses −1 (period doubling).
pub fn period_doubling_test(mu: &[Multiplier; 3]) -> f64 {
    mu.iter().map(|m| m.c() + 1.0).product::<Complex<f64>>().re
}

/// Π_{i<j}(λ_i λ_j − 1): changes sign where a complex pair crosses the unit
/// circle (torus; also at a neutral saddle λ_i λ_j = 1 with real λ, which the
/// caller rejects).
pub fn torus_test(mu: &[Multiplier; 3]) -> f64 {
    let c: Vec<Complex<f64>> = mu.iter().map(Multiplier::c).collect();
    ((c[0] * c[1] - 1.0) * (c[0] * c[2] - 1.0) * (c[1] * c[2] - 1.0)).re
}

/// A complex pair in this set of multipliers (imaginary part above `tol`).
pub fn has_complex_pair(mu: &[Multiplier; 3], tol: f64) -> bool {
    mu.iter().any(|m| m.im.abs() > tol)
}

/// "a, b, c" for reports.
pub fn list(mu: &[Multiplier; 3]) -> String {
    mu.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A monodromy matrix within 1e-11 of the identity (`paper-fig3` at
    /// ω = 1e11, where the period is 6e-11): nalgebra's unbounded QR
    /// iteration never converged on it; shifted by its mean eigenvalue it
    /// does, to three multipliers at 1 within 3e-11.
    #[test]
    fn a_matrix_next_to_the_identity_has_its_multipliers() {
        let bits: [u64; 9] = [
            4607182418800017408,
            4448799236343010969,
            0,
            13668874249201876562,
            4607182418799821676,
            0,
            4406319184126883472,
            13652643295439631450,
            4607182418800017408,
        ];
        let m: [[f64; 3]; 3] =
            std::array::from_fn(|r| std::array::from_fn(|c| f64::from_bits(bits[3 * r + c])));
        assert!(
            Schur::try_new(Matrix3::from_fn(|r, c| m[r][c]), f64::EPSILON, SCHUR_SWEEPS).is_none()
        );
        for mu in multipliers(&m) {
            assert!((mu.c() - 1.0).norm() < 3e-11, "{mu:?}");
        }
    }

    /// A matrix with the complex pair r e^{±iφ} and the real multiplier `q`.
    fn pair_and(r: f64, phi: f64, q: f64) -> [[f64; 3]; 3] {
        let (c, s) = (r * phi.cos(), r * phi.sin());
        [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, q]]
    }

    fn crosses(test: fn(&[Multiplier; 3]) -> f64, a: [[f64; 3]; 3], b: [[f64; 3]; 3]) -> bool {
        test(&multipliers(&a)).signum() != test(&multipliers(&b)).signum()
    }

    #[test]
    fn each_test_function_changes_sign_at_its_own_crossing_only() {
        // A complex pair through the unit circle: torus only.
        let (inside, outside) = (pair_and(0.99, 0.7, 0.3), pair_and(1.01, 0.7, 0.3));
        assert!(crosses(torus_test, inside, outside));
        assert!(!crosses(period_doubling_test, inside, outside));
        assert!(!crosses(branch_point_test, inside, outside));
        assert!(has_complex_pair(&multipliers(&outside), 1e-9));
        // A real multiplier through −1: period doubling only.
        let (a, b) = (pair_and(0.5, 0.7, -0.99), pair_and(0.5, 0.7, -1.01));
        assert!(crosses(period_doubling_test, a, b));
        assert!(!crosses(branch_point_test, a, b) && !crosses(torus_test, a, b));
        // A real multiplier through +1: a fold or branch point only.
        let (a, b) = (pair_and(0.5, 0.7, 0.99), pair_and(0.5, 0.7, 1.01));
        assert!(crosses(branch_point_test, a, b));
        assert!(!crosses(period_doubling_test, a, b) && !crosses(torus_test, a, b));
    }

    #[test]
    fn multipliers_are_sorted_by_modulus_and_keep_the_pair() {
        let mu = multipliers(&pair_and(0.8, 1.1, -0.9));
        assert!((mu[0].re + 0.9).abs() < 1e-12 && mu[0].im == 0.0);
        assert!((mu[1].abs() - 0.8).abs() < 1e-12 && mu[1].im > 0.0);
        assert!((mu[2].im + mu[1].im).abs() < 1e-12);
        assert!(is_stable(&mu) && (spectral_radius(&mu) - 0.9).abs() < 1e-12);
    }
}
