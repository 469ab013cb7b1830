//! Finite-difference derivatives (central differences with Richardson extrapolation) and the Christoffel
//! Coriolis matrix built from derivatives of the mass matrix.
//!
//! A central difference D(h) = (f(q + h u) - f(q - h u)) / 2h has an error series in even powers of h;
//! two Richardson steps over h, h/2, h/4 cancel the h^2 and h^4 terms, leaving O(h^6) truncation. With
//! h = 1e-2 the truncation is ~1e-13 relative for the trigonometric entries of these models, and the
//! rounding error ~eps / (h/4) ~ 1e-13, so results are good to ~1e-11 relative.

use nalgebra::DMatrix;

/// Base step of the central differences (radians or metres along a unit direction).
pub const STEP: f64 = 1e-2;

/// Richardson-extrapolated derivative d/dt g(t) at t = 0 of a matrix-valued function, from central
/// differences at steps h, h/2, h/4: R1(h) = (4 D(h/2) - D(h)) / 3, result = (16 R1(h/2) - R1(h)) / 15.
pub fn richardson<F: FnMut(f64) -> DMatrix<f64>>(mut g: F, h: f64) -> DMatrix<f64> {
    let mut central = |s: f64| (g(s) - g(-s)) / (2.0 * s);
    let d0 = central(h);
    let d1 = central(h / 2.0);
    let d2 = central(h / 4.0);
    let r0 = (&d1 * 4.0 - d0) / 3.0;
    let r1 = (&d2 * 4.0 - d1) / 3.0;
    (r1 * 16.0 - r0) / 15.0
}

/// Directional derivative of f at q along `dir`: sum_k (df/dq_k) dir_k (same shape as f). The step is taken
/// along the unit direction and rescaled by |dir|, so large rates do not enlarge the step.
pub fn directional<F: Fn(&[f64]) -> DMatrix<f64>>(f: F, q: &[f64], dir: &[f64]) -> DMatrix<f64> {
    let norm = dir.iter().map(|d| d * d).sum::<f64>().sqrt();
    if norm == 0.0 {
        let shape = f(q);
        return DMatrix::zeros(shape.nrows(), shape.ncols());
    }
    let mut point = q.to_vec();
    let derivative = richardson(
        |t| {
            for ((p, &q0), &d) in point.iter_mut().zip(q).zip(dir) {
                *p = q0 + t * d / norm;
            }
            f(&point)
        },
        STEP,
    );
    derivative * norm
}

/// Christoffel Coriolis matrix from the mass matrix function `mass` (n x n):
/// C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k, which makes Mdot - 2C skew.
pub fn coriolis<F: Fn(&[f64]) -> DMatrix<f64>>(mass: F, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
    let n = q.len();
    let mut unit = vec![0.0; n];
    let dm: Vec<DMatrix<f64>> = (0..n)
        .map(|k| {
            unit.fill(0.0);
            unit[k] = 1.0;
            directional(&mass, q, &unit)
        })
        .collect();
    DMatrix::from_fn(n, n, |i, j| {
        (0..n)
            .map(|k| 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]) * qd[k])
            .sum()
    })
}

#[cfg(test)]
mod unit {
    use super::*;

    /// The extrapolated derivative of sin(3t) cos(2t) at t = 0.4 matches the closed form to 1e-11.
    #[test]
    fn richardson_is_accurate() {
        let f = |t: f64| (3.0 * t).sin() * (2.0 * t).cos();
        let df = |t: f64| {
            3.0 * (3.0 * t).cos() * (2.0 * t).cos() - 2.0 * (3.0 * t).sin() * (2.0 * t).sin()
        };
        let got = richardson(|t| DMatrix::from_element(1, 1, f(0.4 + t)), STEP)[(0, 0)];
        assert!(
            (got - df(0.4)).abs() < 1e-11,
            "error {}",
            (got - df(0.4)).abs()
        );
    }
}
