//! The float type at the rapier boundary: f64 by default, f32 with
//! `--features f32` (to measure what single precision would cost; capsim
//! itself computes in f64 either way).

use super::rapier::math::{Real, Vector};

/// An f64 as rapier's float type `Real` (rounded under `--features f32`).
#[allow(clippy::unnecessary_cast)]
#[inline]
pub fn re(x: f64) -> Real {
    x as Real
}

/// A rapier `Real` back as an f64 (exact).
#[allow(clippy::unnecessary_cast)]
#[inline]
pub fn fe(x: Real) -> f64 {
    x as f64
}

/// A rapier 2-D `Vector` from f64 components (x, y).
#[inline]
pub fn vec2(x: f64, y: f64) -> Vector {
    Vector::new(re(x), re(y))
}
