//! Weighted least squares by the singular value decomposition, with the statistics of the estimate.
//!
//! The observation matrix W (m x n) stacks, sample by sample, the NV equations of the reduced
//! dynamics; row i of every sample belongs to equation (coordinate) i. The fit is Gautier's two-step
//! weighted least squares: an ordinary least-squares solution gives each equation's residual standard
//! deviation sigma_i = ||r_i|| / sqrt(m_i - n) (m_i rows of equation i), then every row of equation i
//! is divided by sigma_i and the system solved again. Both solves use nalgebra's SVD
//! W = U S V^T: x = V S^-1 U^T y, the condition number is s_max / s_min of the weighted W, and the
//! covariance of x is sigma^2 (W^T W)^-1 = sigma^2 V S^-2 V^T with sigma^2 = ||r_w||^2 / (m - n) the
//! weighted residual variance.

use nalgebra::{DMatrix, DVector};

/// The result of [`weighted_least_squares`].
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// The estimate x, n.
    pub x: DVector<f64>,
    /// Standard deviation of each entry of x: sqrt of the diagonal of sigma^2 (W^T W)^-1.
    pub std: DVector<f64>,
    /// Condition number s_max / s_min of the weighted observation matrix.
    pub condition_number: f64,
    /// Residual standard deviation of each equation after the first (unweighted) solve: the weights'
    /// inverses, in the equations' own units.
    pub equation_sigma: Vec<f64>,
    /// RMS of the unweighted residual y - W x of each equation at the final estimate.
    pub residual_rms: Vec<f64>,
    /// The singular values of the weighted matrix, largest first.
    pub singular_values: Vec<f64>,
}

/// Why a fit failed.
#[derive(Clone, Debug, PartialEq)]
pub enum FitError {
    /// Fewer rows than unknowns.
    TooFewRows {
        /// Rows.
        rows: usize,
        /// Unknowns.
        unknowns: usize,
    },
    /// The observation matrix has a (numerically) zero singular value: some combination of the
    /// unknowns is not excited; the unknown with the largest share in it is named by index.
    RankDeficient {
        /// The unknown with the largest component in the null direction.
        unknown: usize,
        /// s_max / s_min.
        condition_number: f64,
    },
    /// The SVD did not converge or produced non-finite values.
    Numerical,
}

/// x, the singular values and V of a solve.
type Solved = (DVector<f64>, DVector<f64>, DMatrix<f64>);

/// Solves min ||y - W x|| by the SVD; returns x, the SVD's singular values and V.
fn svd_solve(w: &DMatrix<f64>, y: &DVector<f64>) -> Result<Solved, FitError> {
    let svd = w
        .clone()
        .try_svd(true, true, f64::EPSILON, 200)
        .ok_or(FitError::Numerical)?;
    let (Some(u), Some(vt)) = (svd.u.as_ref(), svd.v_t.as_ref()) else {
        return Err(FitError::Numerical);
    };
    let s = svd.singular_values.clone();
    let smax = s.max();
    let smin = s.min();
    let v = vt.transpose();
    if smin.is_nan() || smin <= smax * 1e-13 || !smax.is_finite() {
        // The right singular vector of the smallest singular value names the unexcited direction.
        let k = s.imin();
        let col = v.column(k);
        return Err(FitError::RankDeficient {
            unknown: col.iamax(),
            condition_number: smax / smin,
        });
    }
    let uty = u.transpose() * y;
    let z = DVector::from_iterator(s.len(), uty.iter().zip(s.iter()).map(|(a, b)| a / b));
    let x = &v * z;
    if x.iter().any(|v| !v.is_finite()) {
        return Err(FitError::Numerical);
    }
    Ok((x, s, v))
}

/// Two-step weighted least squares of y = W x, rows tagged by their equation `eq[row]` in
/// 0..equations.
pub fn weighted_least_squares(
    w: &DMatrix<f64>,
    y: &DVector<f64>,
    eq: &[usize],
    equations: usize,
) -> Result<Fit, FitError> {
    let (m, n) = w.shape();
    if m <= n {
        return Err(FitError::TooFewRows {
            rows: m,
            unknowns: n,
        });
    }
    let (x0, _, _) = svd_solve(w, y)?;
    let r0 = y - w * &x0;
    let mut ss = vec![0.0; equations];
    let mut count = vec![0usize; equations];
    for (row, e) in eq.iter().enumerate() {
        ss[*e] += r0[row] * r0[row];
        count[*e] += 1;
    }
    let sigma: Vec<f64> = ss
        .iter()
        .zip(&count)
        .map(|(s, c)| {
            let dof = (*c as f64 - n as f64).max(1.0);
            (s / dof).sqrt()
        })
        .collect();
    // An equation the model explains exactly (zero residual) keeps unit weight rather than infinite.
    let floor = sigma.iter().copied().fold(0.0, f64::max) * 1e-12;
    let weight: Vec<f64> = sigma
        .iter()
        .map(|s| if *s > floor { 1.0 / s } else { 1.0 })
        .collect();
    let mut ww = w.clone();
    let mut yw = y.clone();
    for (row, e) in eq.iter().enumerate() {
        ww.row_mut(row).scale_mut(weight[*e]);
        yw[row] *= weight[*e];
    }
    let (x, s, v) = svd_solve(&ww, &yw)?;
    let rw = &yw - &ww * &x;
    let var = rw.norm_squared() / (m - n) as f64;
    let std = DVector::from_iterator(
        n,
        (0..n).map(|j| {
            let c: f64 = (0..n).map(|k| (v[(j, k)] / s[k]).powi(2)).sum();
            (var * c).sqrt()
        }),
    );
    let r = y - w * &x;
    let residual_rms = (0..equations)
        .map(|e| {
            let (sum, c) = eq
                .iter()
                .enumerate()
                .filter(|(_, k)| **k == e)
                .fold((0.0, 0usize), |(s, c), (row, _)| {
                    (s + r[row] * r[row], c + 1)
                });
            (sum / c.max(1) as f64).sqrt()
        })
        .collect();
    let mut singular_values: Vec<f64> = s.iter().copied().collect();
    singular_values.sort_by(|a, b| b.total_cmp(a));
    Ok(Fit {
        x,
        std,
        condition_number: s.max() / s.min(),
        equation_sigma: sigma,
        residual_rms,
        singular_values,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_known_solution_and_its_noise_level() {
        // Two equations with different noise levels; x = (1, -2, 0.5).
        let m = 4000;
        let mut w = DMatrix::zeros(m, 3);
        let mut y = DVector::zeros(m);
        let mut eq = Vec::new();
        let mut s: u64 = 7;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for i in 0..m {
            let row = [rnd(), rnd(), rnd()];
            let e = i % 2;
            let noise = if e == 0 { 1e-3 } else { 1e-1 } * rnd();
            for (j, r) in row.iter().enumerate() {
                w[(i, j)] = *r;
            }
            y[i] = row[0] - 2.0 * row[1] + 0.5 * row[2] + noise;
            eq.push(e);
        }
        let fit = weighted_least_squares(&w, &y, &eq, 2).expect("fit");
        for (x, t) in fit.x.iter().zip([1.0, -2.0, 0.5]) {
            assert!((x - t).abs() < 1e-3, "{x} vs {t}");
        }
        // Uniform noise of width a has standard deviation a / sqrt(12). The first, unweighted solve
        // spreads the noisy equation's error into the quiet one's residual, so only the noisy one's
        // level is the noise's, and the quiet one comes out well below it.
        assert!((fit.equation_sigma[1] / (1e-1 / 12f64.sqrt()) - 1.0).abs() < 0.1);
        assert!(fit.equation_sigma[0] < 0.1 * fit.equation_sigma[1]);
        // Weighted, the quiet equation pins the solution: its residual is its noise.
        assert!((fit.residual_rms[0] / (1e-3 / 12f64.sqrt()) - 1.0).abs() < 0.1);
        assert!(fit.std.iter().all(|s| *s > 0.0 && *s < 1e-3));
    }

    #[test]
    fn names_the_unexcited_unknown() {
        let w = DMatrix::from_row_slice(4, 2, &[1.0, 0.0, 2.0, 0.0, 3.0, 0.0, 4.0, 0.0]);
        let y = DVector::from_row_slice(&[1.0, 2.0, 3.0, 4.0]);
        let e = weighted_least_squares(&w, &y, &[0, 0, 0, 0], 1).expect_err("rank deficient");
        assert!(matches!(e, FitError::RankDeficient { unknown: 1, .. }));
    }
}
