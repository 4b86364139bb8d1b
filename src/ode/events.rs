//! Scalar root and minimum finders used to locate switching instants on the
//! dense interpolant.

/// Brent's method (as in Numerical Recipes' `zbrent`) on [a, b] with
/// g(a) > 0 ≥ g(b). Returns a point on the `g ≤ 0` side within `xtol` of the
/// root, so the new mode starts where its condition already holds.
pub fn locate_crossing(
    mut g: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    ga: f64,
    gb: f64,
    xtol: f64,
) -> f64 {
    debug_assert!(ga > 0.0 && gb <= 0.0);
    let pos = |v: f64| v > 0.0;
    let (mut a, mut b, mut fa, mut fb) = (a, b, ga, gb);
    let (mut c, mut fc) = (b, fb);
    let (mut d, mut e) = (b - a, b - a);
    for _ in 0..300 {
        if pos(fb) == pos(fc) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            break;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            let min1 = 3.0 * xm * q - (tol1 * q).abs();
            let min2 = (e * q).abs();
            if 2.0 * p < min1.min(min2) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = g(b);
    }
    if pos(fb) { c } else { b }
}

/// Golden-section search for a minimum of g on [a, b], to `xtol` or to a
/// few units in the last place of a and b, whichever is wider (a finer
/// `xtol` never ended: a stiff run's steps of 1e-5 at τ ≈ 100 asked for
/// 1e-15, below the 1.4e-14 between doubles there).
pub fn minimize(mut g: impl FnMut(f64) -> f64, mut a: f64, mut b: f64, xtol: f64) -> (f64, f64) {
    const R: f64 = 0.618_033_988_749_894_8;
    let xtol = xtol.max(4.0 * f64::EPSILON * a.abs().max(b.abs()));
    let mut x1 = b - R * (b - a);
    let mut x2 = a + R * (b - a);
    let (mut g1, mut g2) = (g(x1), g(x2));
    // A cap besides, so that no input (a NaN from g) loops for ever.
    for _ in 0..200 {
        if (b - a).abs() <= xtol {
            break;
        }
        if g1 <= 0.0 {
            return (x1, g1);
        }
        if g2 <= 0.0 {
            return (x2, g2);
        }
        if g1 < g2 {
            b = x2;
            x2 = x1;
            g2 = g1;
            x1 = b - R * (b - a);
            g1 = g(x1);
        } else {
            a = x1;
            x1 = x2;
            g1 = g2;
            x2 = a + R * (b - a);
            g2 = g(x2);
        }
    }
    if g1 < g2 { (x1, g1) } else { (x2, g2) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_minimum_asked_finer_than_the_doubles_there_ends() {
        // Asked for 1e-15 at 103.4 (doubles 1.4e-14 apart): it looped for ever.
        let mut calls = 0;
        let g = |t: f64| {
            calls += 1;
            assert!(calls < 10_000, "no end");
            (t - 103.447_839_2).powi(2) + 1.0
        };
        let (t, _) = minimize(g, 103.447_83, 103.447_85, 1e-15);
        assert!((t - 103.447_839_2).abs() < 1e-7, "{t}");
        let (t, _) = minimize(|_| f64::NAN, 0.0, 1.0, 1e-12);
        assert!((0.0..=1.0).contains(&t));
    }

    #[test]
    fn crossing_of_cosine() {
        let r = locate_crossing(f64::cos, 0.0, 3.0, 1.0, 3f64.cos(), 1e-13);
        assert!((r - std::f64::consts::FRAC_PI_2).abs() < 2e-13);
        assert!(r.cos() <= 0.0);
    }

    #[test]
    fn crossing_of_steep_function() {
        let g = |t: f64| 1e-9 - (t - 0.3).powi(3);
        let root = 0.3 + 1e-3;
        let r = locate_crossing(g, 0.0, 1.0, g(0.0), g(1.0), 1e-13);
        assert!((r - root).abs() < 1e-12, "{r} vs {root}");
    }

    #[test]
    fn minimum_finds_a_narrow_dip() {
        let g = |t: f64| (t - 0.41).powi(2) * 100.0 - 1e-4;
        let (t, gm) = minimize(g, 0.0, 1.0, 1e-12);
        assert!(gm <= 0.0 && (t - 0.41).abs() < 1e-3);
    }
}
