//! Pseudo-arclength continuation of fixed points of Pⁿ in (z, p), through
//! folds, with bifurcation detection and location between points.

use nalgebra::{Matrix4, Vector4};

use super::floquet::{self, Multiplier};
use super::flow::MapImage;
use super::shooting::NEWTON_TOL;
use super::{ContError, EventKind, Problem};

const MAX_CORRECTOR: usize = 12;
/// Events are located until the bracket is this narrow in the parameter.
pub const LOCATE_TOL: f64 = 1e-9;

/// One corrected point on the branch.
#[derive(Debug, Clone)]
pub struct Point {
    /// (θ, θ', X', p).
    pub u: [f64; 4],
    /// Pⁿ at the point, with its Jacobian.
    pub image: MapImage,
    /// Unit tangent of the branch, oriented along the continuation.
    pub tangent: [f64; 4],
    /// Floquet multipliers.
    pub mult: [Multiplier; 3],
}

impl Point {
    /// The parameter.
    pub fn p(&self) -> f64 {
        self.u[3]
    }
}

/// An event located between two branch points.
#[derive(Debug, Clone)]
pub struct Located {
    /// What.
    pub kind: EventKind,
    /// The two corrected points that bracket it (< `LOCATE_TOL` apart in p).
    pub before: Point,
    /// See `before`.
    pub after: Point,
    /// The event's parameter value.
    pub value: f64,
    /// How finely `value` is known from the points: the final bracket's
    /// width in p (bisection), or for a fold the largest misfit in p of the
    /// quartic fitted to p(s) (where none fits: the three best points' spread).
    pub spread: f64,
}

fn jacobian4(e: &super::shooting::Eval, t: &[f64; 4]) -> Matrix4<f64> {
    Matrix4::from_fn(|r, c| {
        if r == 3 {
            t[c]
        } else if c == 3 {
            e.dp[r]
        } else {
            e.image.jac[r][c] - f64::from(u8::from(r == c))
        }
    })
}

/// The tangent: null vector of [Pⁿ_z − I | Pⁿ_p], oriented along `prev`.
fn tangent(e: &super::shooting::Eval, prev: &[f64; 4]) -> Option<[f64; 4]> {
    let a = jacobian4(e, prev);
    let t = a.lu().solve(&Vector4::new(0.0, 0.0, 0.0, 1.0))?;
    let n = t.norm();
    let mut out = [t[0] / n, t[1] / n, t[2] / n, t[3] / n];
    if out.iter().zip(prev).map(|(a, b)| a * b).sum::<f64>() < 0.0 {
        out = out.map(|v| -v);
    }
    Some(out)
}

impl Problem {
    /// Newton on F(u) = 0, t·(u − pred) = 0 from the predictor `pred`.
    pub fn correct(&self, pred: [f64; 4], t: &[f64; 4]) -> Result<Point, ContError> {
        self.correct_to(pred, t, false)
    }

    /// [`Problem::correct`]; with `polish`, Newton goes on past `NEWTON_TOL`
    /// while the residual still falls (to 1e-14), for points whose p must
    /// be known better than the residual's conditioning gives (a fold).
    fn correct_to(&self, pred: [f64; 4], t: &[f64; 4], polish: bool) -> Result<Point, ContError> {
        let mut u = pred;
        // The converged point (residual, u, map) with the smallest residual.
        let mut best: Option<(f64, [f64; 4], super::shooting::Eval)> = None;
        for _ in 0..MAX_CORRECTOR {
            let e = self.eval([u[0], u[1], u[2]], u[3])?;
            let norm = e.residual.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let arc = (0..4).map(|i| t[i] * (u[i] - pred[i])).sum::<f64>();
            let size = norm.max(arc.abs());
            let converged = size < NEWTON_TOL;
            if converged {
                if best.as_ref().is_some_and(|b| size >= b.0) {
                    break; // polishing no longer gains
                }
                if !polish || size < 1e-14 {
                    best = Some((size, u, e));
                    break;
                }
            }
            let a = jacobian4(&e, t);
            let rhs = Vector4::new(-e.residual[0], -e.residual[1], -e.residual[2], -arc);
            let du = a.lu().solve(&rhs);
            if converged {
                best = Some((size, u, e));
            }
            let du = match du {
                Some(du) => du,
                None if converged => break,
                None => return Err(ContError::Singular { value: u[3] }),
            };
            for i in 0..4 {
                u[i] += du[i];
            }
            if u[2].abs() < 1e-14 {
                u[2] = 0.0;
            }
        }
        let (_, u, e) = best.ok_or(ContError::NoConvergence { value: u[3] })?;
        let tangent = tangent(&e, t).ok_or(ContError::Singular { value: u[3] })?;
        let mult = floquet::multipliers(&e.image.jac);
        Ok(Point { u, image: e.image, tangent, mult })
    }

    /// The point at arclength `s` from `base` along its tangent.
    fn at(&self, base: &Point, s: f64) -> Result<Point, ContError> {
        self.at_to(base, s, false)
    }

    /// [`Problem::at`], corrected with `polish` (see [`Problem::correct_to`]).
    fn at_to(&self, base: &Point, s: f64, polish: bool) -> Result<Point, ContError> {
        let t = base.tangent;
        let pred = [0, 1, 2, 3].map(|i| base.u[i] + s * t[i]);
        self.correct_to(pred, &t, polish)
    }

    /// Bisect in arclength between `a` (s = 0) and the point at `s_b` until
    /// the two sides of `side` are within `LOCATE_TOL` in p.
    pub fn locate(
        &self,
        kind: EventKind,
        a: &Point,
        b: &Point,
        s_b: f64,
        side: &dyn Fn(&Point) -> bool,
    ) -> Result<Located, ContError> {
        if kind == EventKind::Fold {
            return self.locate_fold(a, b, s_b);
        }
        let (mut lo, mut hi) = (0.0, s_b);
        let (mut p_lo, mut p_hi) = (a.clone(), b.clone());
        let side_a = side(a);
        for _ in 0..80 {
            if (p_hi.p() - p_lo.p()).abs() < LOCATE_TOL {
                break;
            }
            let mid = 0.5 * (lo + hi);
            let m = self.at(a, mid)?;
            if side(&m) == side_a {
                lo = mid;
                p_lo = m;
            } else {
                hi = mid;
                p_hi = m;
            }
        }
        let value = 0.5 * (p_lo.p() + p_hi.p());
        let spread = (p_hi.p() - p_lo.p()).abs();
        Ok(Located { kind, before: p_lo, after: p_hi, value, spread })
    }
}

impl Problem {
    /// A fold is the extremum of p along the branch: golden-section search
    /// on p(s) over [0, s_b] (not the zero of the tangent's p-component,
    /// which is ill-conditioned next to a pitchfork, where the branch's
    /// tangent space is nearly two-dimensional). Trial points are predicted
    /// on the cubic Hermite through `a` and `b` (error O(Δs⁴), so the
    /// corrector stays on this branch next to a crossing one),
    /// the search stops at 1e-4 in s, before it gets so close to a pitchfork
    /// that the corrector could land on the crossing branch. The value is
    /// the quartic's extreme value from `fitted_turn`, or where none fits,
    /// the vertex of the parabola through the three best trial points.
    fn locate_fold(&self, a: &Point, b: &Point, s_b: f64) -> Result<Located, ContError> {
        const R: f64 = 0.618_033_988_749_894_8;
        let dir = a.tangent[3].signum();
        let t = a.tangent;
        // Cubic Hermite through a and b with their tangents (chord length L).
        let l = (0..4).map(|i| (b.u[i] - a.u[i]).powi(2)).sum::<f64>().sqrt();
        let trial = |x: f64| {
            let w = x / s_b;
            let (w2, w3) = (w * w, w * w * w);
            let (h00, h10, h01, h11) =
                (2.0 * w3 - 3.0 * w2 + 1.0, w3 - 2.0 * w2 + w, -2.0 * w3 + 3.0 * w2, w3 - w2);
            let pred = [0, 1, 2, 3].map(|i| {
                h00 * a.u[i] + h10 * l * a.tangent[i] + h01 * b.u[i] + h11 * l * b.tangent[i]
            });
            self.correct(pred, &t)
        };
        let mut seen: Vec<(f64, f64)> = vec![(0.0, a.p()), (s_b, b.p())];
        let (mut lo, mut hi) = (0.0, s_b);
        let (mut x1, mut x2) = (hi - R * (hi - lo), lo + R * (hi - lo));
        let (mut q1, mut q2) = (trial(x1)?, trial(x2)?);
        seen.extend([(x1, q1.p()), (x2, q2.p())]);
        while hi - lo > 1e-4 {
            if dir * q1.p() > dir * q2.p() {
                hi = x2;
                (x2, q2) = (x1, q1);
                x1 = hi - R * (hi - lo);
                q1 = trial(x1)?;
                seen.push((x1, q1.p()));
            } else {
                lo = x1;
                (x1, q1) = (x2, q2);
                x2 = lo + R * (hi - lo);
                q2 = trial(x2)?;
                seen.push((x2, q2.p()));
            }
        }
        let best = if dir * q1.p() > dir * q2.p() { &q1 } else { &q2 };
        if let Some((value, spread)) = self.fitted_turn(best, dir) {
            return Ok(Located { kind: EventKind::Fold, before: q1, after: q2, value, spread });
        }
        seen.sort_by(|u, v| (dir * v.1).total_cmp(&(dir * u.1)));
        let value = parabola_vertex(&seen[..3]).unwrap_or(seen[0].1);
        if !is_turn(&seen, value) {
            // The tangent's p-component flipped but p(s) does not turn: the
            // tangent was wrong (the p-difference of F straddled a point
            // where the map is not smooth), not a fold.
            return Err(ContError::NoConvergence { value });
        }
        let spread = (seen[0].1 - seen[2].1).abs();
        Ok(Located { kind: EventKind::Fold, before: q1, after: q2, value, spread })
    }

    /// The extreme p of the branch next to `best` (within 1e-4 of a fold in
    /// arclength), from a quartic fitted to points at arclength
    /// ±k·`FOLD_FIT_STEP`, k = 1..4, along `best`'s tangent, each corrected
    /// to a residual of ~1e-14. Not from points next to the fold: at a
    /// pitchfork the corrector's matrix is singular, and the map's own
    /// roughness (its adaptive steps, ~1e-12) moves their p by up to 1e-9,
    /// so three of them 1e-4 apart (a p-difference of 1e-9) fix no parabola.
    /// None unless the fit shows a turn next to `best`, good to 1e-3 of the
    /// drop in p over the points (not where the map is not smooth).
    fn fitted_turn(&self, best: &Point, dir: f64) -> Option<(f64, f64)> {
        let mut pts = vec![];
        for k in [-4, -3, -2, -1, 1, 2, 3, 4] {
            let q = self.at_to(best, f64::from(k) * FOLD_FIT_STEP, true).ok()?;
            pts.push((f64::from(k), q.p()));
        }
        quartic_turn(best.p(), &pts, dir)
    }
}

/// Arclength between the points fitted at a fold (see `fitted_turn`): p
/// drops by ~γ·(4·step)² over them, γ ~ 0.2 on `paper-fig3`'s pitchfork,
/// 5e-5, far above their roughness; a quartic's error over them is
/// O(step⁵). Measured there: the fit misses its points by 1e-13 and the
/// reference (scripts/bifurcation-check) by 5e-12, where the three best
/// golden-section points gave 9e-10.
const FOLD_FIT_STEP: f64 = 4e-3;

/// The extreme value of the least-squares quartic through (w, p) points (w
/// in steps from the point, at 0, where p is `p0`) and its largest misfit,
/// if it has a turn at |w| ≤ 1 (a maximum of dir·p), above every point, and
/// fits every point to 1e-3 of the least drop from its extreme value to a
/// point.
fn quartic_turn(p0: f64, pts: &[(f64, f64)], dir: f64) -> Option<(f64, f64)> {
    let a = nalgebra::DMatrix::from_fn(pts.len(), 5, |r, c| pts[r].0.powi(c as i32));
    let y = nalgebra::DVector::from_iterator(pts.len(), pts.iter().map(|&(_, p)| dir * (p - p0)));
    let c = a.clone().svd(true, true).solve(&y, 1e-14).ok()?;
    let f = |w: f64| c[0] + w * (c[1] + w * (c[2] + w * (c[3] + w * c[4])));
    let df = |w: f64| c[1] + w * (2.0 * c[2] + w * (3.0 * c[3] + w * 4.0 * c[4]));
    let ddf = |w: f64| 2.0 * c[2] + w * (6.0 * c[3] + w * 12.0 * c[4]);
    // Newton on f' = 0 from the best point, staying where f is concave.
    let mut w = 0.0;
    for _ in 0..20 {
        let curvature = ddf(w);
        if curvature >= 0.0 || !curvature.is_finite() {
            return None;
        }
        w -= df(w) / curvature;
        if w.abs() > 1.0 || !w.is_finite() {
            return None;
        }
    }
    let least = pts.iter().map(|&(_, p)| f(w) - dir * (p - p0)).fold(f64::INFINITY, f64::min);
    let misfit = (&a * &c - &y).amax();
    let turned = ddf(w) < 0.0 && least > 0.0 && df(w).abs() <= 1e-9 * least;
    (turned && misfit <= 1e-3 * least).then(|| (p0 + dir * f(w), misfit))
}

/// Whether the (s, p) trial points, sorted best first, show a turn with its
/// extreme value at `vertex`: the vertex lies no farther beyond the best
/// point than the three best points spread (p(s) is a parabola next to a
/// fold), or within `LOCATE_TOL` of it.
fn is_turn(sorted: &[(f64, f64)], vertex: f64) -> bool {
    let spread = (sorted[0].1 - sorted[2].1).abs();
    (vertex - sorted[0].1).abs() <= spread.max(LOCATE_TOL)
}

/// The extreme value of the parabola through three (s, p) points.
fn parabola_vertex(pts: &[(f64, f64)]) -> Option<f64> {
    let [(x0, y0), (x1, y1), (x2, y2)] = [pts[0], pts[1], pts[2]];
    let d01 = (y1 - y0) / (x1 - x0);
    let d12 = (y2 - y1) / (x2 - x1);
    let c = (d12 - d01) / (x2 - x0);
    if !(c.is_finite() && c != 0.0) {
        return None;
    }
    // p = y0 + d01 (s − x0) + c (s − x0)(s − x1); dp/ds = 0 at s*.
    let s = 0.5 * (x0 + x1) - d01 / (2.0 * c);
    Some(y0 + d01 * (s - x0) + c * (s - x0) * (s - x1))
}

/// Which events happen between two neighbouring points (by sign changes of
/// the test functions and a change of the switching structure).
pub fn detect(a: &Point, b: &Point) -> Vec<EventKind> {
    let mut out = vec![];
    if a.tangent[3].signum() != b.tangent[3].signum() {
        out.push(EventKind::Fold);
    }
    let bp = |p: &Point| floquet::branch_point_test(&p.mult) > 0.0;
    if bp(a) != bp(b) && !out.contains(&EventKind::Fold) {
        out.push(EventKind::BranchPoint);
    }
    let pd = |p: &Point| floquet::period_doubling_test(&p.mult) > 0.0;
    if pd(a) != pd(b) {
        out.push(EventKind::PeriodDoubling);
    }
    let tr = |p: &Point| floquet::torus_test(&p.mult) > 0.0;
    if tr(a) != tr(b)
        && (floquet::has_complex_pair(&a.mult, 1e-9) || floquet::has_complex_pair(&b.mult, 1e-9))
    {
        out.push(EventKind::Torus);
    }
    if a.image.structure() != b.image.structure() {
        out.push(EventKind::Grazing);
    }
    out
}

/// The side-of-event indicator for `kind` (see [`detect`]).
pub fn side(kind: EventKind) -> fn(&Point) -> bool {
    match kind {
        EventKind::Fold => |p| p.tangent[3] > 0.0,
        EventKind::BranchPoint => |p| floquet::branch_point_test(&p.mult) > 0.0,
        EventKind::PeriodDoubling => |p| floquet::period_doubling_test(&p.mult) > 0.0,
        EventKind::Torus => |p| floquet::torus_test(&p.mult) > 0.0,
        EventKind::Grazing => |p| p.image.stick_phases() > 0,
    }
}

#[cfg(test)]
mod tests {
    use super::{is_turn, parabola_vertex, quartic_turn};

    #[test]
    fn a_fitted_turn_is_the_extreme_value_and_none_without_a_turn() {
        // p = 1 - 0.2 (s - 0.01)^2 + 0.05 (s - 0.01)^3 at s = ±1..4 steps of 4e-3: a fold
        // at p = 1 next to the best point; a p falling the other way has its maximum
        // for dir = -1 (a minimum of p) nowhere: None, as for a p rising without a turn.
        let step = 4e-3;
        let p = |s: f64| 1.0 - 0.2 * (s - 0.01).powi(2) + 0.05 * (s - 0.01).powi(3);
        let at = |f: &dyn Fn(f64) -> f64| -> Vec<(f64, f64)> {
            [-4.0, -3.0, -2.0, -1.0, 1.0, 2.0, 3.0, 4.0]
                .iter()
                .map(|&k| (k, f(k * step + 0.01 - 1e-3)))
                .collect()
        };
        let (v, misfit) = quartic_turn(p(0.01 - 1e-3), &at(&p), 1.0).unwrap();
        assert!((v - 1.0).abs() < 1e-15 && misfit < 1e-15, "{v} {misfit}");
        assert_eq!(quartic_turn(p(0.01 - 1e-3), &at(&p), -1.0), None);
        let rising = |s: f64| 0.9697033 - 1e-7 * (0.1 - s).abs().sqrt();
        assert_eq!(quartic_turn(rising(0.0), &at(&rising), 1.0), None);
        // A turn farther than one step from the best point is not the one bracketed.
        let far = |s: f64| p(s - 0.02);
        assert_eq!(quartic_turn(far(0.01 - 1e-3), &at(&far), 1.0), None);
    }

    #[test]
    fn a_turn_has_its_vertex_next_to_the_best_points() {
        // p = 1 - (s - 0.5)^2: a fold at p = 1, trial points around it.
        let mut pts: Vec<(f64, f64)> =
            [0.0, 0.3, 0.45, 0.52, 1.0].iter().map(|&s| (s, 1.0 - (s - 0.5) * (s - 0.5))).collect();
        pts.sort_by(|u, v| v.1.total_cmp(&u.1));
        let v = parabola_vertex(&pts[..3]).unwrap();
        assert!((v - 1.0).abs() < 1e-12 && is_turn(&pts, v));
        // p rising ever more slowly towards 0.9697033 (where the map stops
        // being smooth) with no turn: the vertex of the three best points
        // lies far beyond them, as on `sticking-mu0.1` at mu_s = 0.15.
        let mut mono: Vec<(f64, f64)> = [0.0, 0.5, 0.8, 0.9, 1.0]
            .iter()
            .map(|&s: &f64| (s, 0.9697033 - 1e-7 * (1.0 - s).powf(0.5)))
            .collect();
        mono.sort_by(|u, v| v.1.total_cmp(&u.1));
        let v = parabola_vertex(&mono[..3]).unwrap();
        assert!(!is_turn(&mono, v), "vertex {v}");
    }
}
