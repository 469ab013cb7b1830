//! Base parameters: the identifiable linear combinations of the standard inertial parameters.
//!
//! Y (NV x NTH) stacked over seeded random states (positions within the joint limits, rates and
//! accelerations in [-2, 2], the kinematic parameters at the description's values) is W
//! (rows x NTH). Its columns are scaled to unit norm, so that the decisions do not depend on the
//! parameters' units, and taken in the order of the standard parameters (link by link, parents
//! first): a column whose norm is below [`ZERO_TOL`] of the largest is zero (that parameter does
//! not act on the reduced dynamics at all); a column whose component orthogonal to the columns
//! kept so far is below [`DEPENDENT_TOL`] of its norm is dependent; every other column is kept.
//! The kept columns are the base columns W_b (full column rank), the dependent ones W_d, and the
//! grouping coefficients K solve W_b K = W_d (least squares by SVD, exact at the solution because
//! the dependence is exact), so that
//!
//!     Y theta = Y_b (theta_b + K theta_d) = Y_b beta.
//!
//! K depends only on kinematic constants: the joint geometry (numbers in the model) and the wheel
//! radius, which is taken at the description's value. Each coefficient is replaced by its rounding
//! to the fewest significant digits (at most 12) within [`SNAP_TOL`] of it (so that products of
//! the description's decimals, which the least-squares solve returns to about 1e-13, print and
//! act as they would be written), and dropped when its contribution
//! relative to the column norms is below [`DEPENDENT_TOL`]. The rank of W (by SVD) must equal the
//! number of base columns, and the grouping is checked at fresh states (the residual
//! W_d - W_b K relative to |W_d|), or generation fails.

use super::Derived;
use super::regressor::{Regressor, uniform};
use super::sample::Sampler;
use crate::Error;
use crate::expr::{Arena, Evaluator};
use nalgebra::DMatrix;
use rand_chacha::ChaCha8Rng;
use rand_core::SeedableRng;

/// A column is zero when its norm is below this fraction of the largest column norm.
pub const ZERO_TOL: f64 = 1e-10;
/// A (unit) column is dependent when its part outside the kept columns' span is below this.
pub const DEPENDENT_TOL: f64 = 1e-8;
/// Relative distance within which a coefficient is replaced by a rounding to fewer digits.
pub const SNAP_TOL: f64 = 1e-11;
/// The grouping must reproduce the dependent columns at fresh states to this relative accuracy.
const CHECK_TOL: f64 = 1e-10;

/// The base-parameter structure of a regressor.
#[derive(Clone, Debug)]
pub struct BaseParameters {
    /// Indices (into the standard parameters) of the base columns, increasing.
    pub base: Vec<usize>,
    /// Indices of the zero columns (unidentifiable parameters).
    pub zero: Vec<usize>,
    /// Indices of the dependent nonzero columns (regrouped into the base parameters).
    pub dependent: Vec<usize>,
    /// For each base column, the coefficients of the dependent parameters grouped into it:
    /// (index of the dependent parameter, coefficient), nonzero coefficients only.
    pub groups: Vec<Vec<(usize, f64)>>,
    /// Rows of the stacked regressor used to find the structure.
    pub rows: usize,
    /// Singular values of the column-scaled stacked regressor, largest first.
    pub singular_values: Vec<f64>,
    /// The worst residual of the grouping at the check states, relative to the columns' norms.
    pub check_residual: f64,
}

/// The regressor stacked over `states` random states drawn from `seed`.
fn stacked(
    a: &Arena,
    d: &Derived,
    r: &Regressor,
    states: usize,
    seed: u64,
) -> Result<DMatrix<f64>, Error> {
    let ev = Evaluator::new(a, &r.y.data);
    let mut sampler = Sampler::new(d, seed);
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xACC);
    let (nv, nth) = (r.y.rows, r.y.cols);
    let mut w = DMatrix::zeros(states * nv, nth);
    for s in 0..states {
        let mut env = sampler.next_state();
        for &x in &r.nudot {
            env.insert(x, uniform(&mut rng, -2.0, 2.0));
        }
        let v = ev.eval_map(&env)?;
        for i in 0..nv {
            for j in 0..nth {
                w[(s * nv + i, j)] = v[i * nth + j];
            }
        }
    }
    Ok(w)
}

/// `x` rounded to the fewest significant digits (at most 12) within [`SNAP_TOL`] of it, or `x`.
fn snap(x: f64) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    for digits in 0..12 {
        let rounded: f64 = format!("{x:.digits$e}").parse().unwrap_or(x);
        if (rounded - x).abs() <= SNAP_TOL * x.abs() {
            return rounded;
        }
    }
    x
}

/// Finds the base parameters of `r` (see the module documentation).
///
/// # Errors
/// An evaluation error, or [`Error::Generate`] when the rank of the stacked regressor differs
/// from the number of base columns or the grouping does not reproduce the dependent columns.
pub fn base_parameters(a: &Arena, d: &Derived, r: &Regressor) -> Result<BaseParameters, Error> {
    let (nv, nth) = (r.y.rows, r.y.cols);
    // At least four rows per parameter.
    let states = (4 * nth).div_ceil(nv).max(32);
    let w = stacked(a, d, r, states, 0xBA5E_0001)?;
    let norms: Vec<f64> = (0..nth).map(|j| w.column(j).norm()).collect();
    let max_norm = norms.iter().copied().fold(0.0, f64::max);
    let fail = |element: &str, problem: String| Error::Generate {
        path: d.robot.source.clone(),
        element: element.to_owned(),
        problem,
    };
    if max_norm == 0.0 || !max_norm.is_finite() {
        return Err(fail(
            "regressor",
            "the stacked regressor is zero or not finite".into(),
        ));
    }
    let (mut base, mut zero, mut dependent) = (Vec::new(), Vec::new(), Vec::new());
    let mut basis: Vec<nalgebra::DVector<f64>> = Vec::new();
    for j in 0..nth {
        // Symbolically zero columns are zero without a tolerance.
        let symbolic_zero = (0..nv).all(|i| a.as_num(r.y.get(i, j)) == Some(0.0));
        if symbolic_zero || norms[j] <= ZERO_TOL * max_norm {
            zero.push(j);
            continue;
        }
        let mut u = w.column(j) / norms[j];
        // Modified Gram-Schmidt, twice, for an orthogonal residual to rounding.
        for _ in 0..2 {
            for b in &basis {
                let c = b.dot(&u);
                u -= b * c;
            }
        }
        let res = u.norm();
        if res > DEPENDENT_TOL {
            basis.push(u / res);
            base.push(j);
        } else {
            dependent.push(j);
        }
    }
    // The grouping: W_b K = W_d with W_b's columns scaled to unit norm (then unscaled).
    let scaled = |cols: &[usize]| {
        DMatrix::from_fn(w.nrows(), cols.len(), |i, k| {
            w[(i, cols[k])] / norms[cols[k]]
        })
    };
    let wb = scaled(&base);
    let svd = wb.clone().svd(true, true);
    let mut groups: Vec<Vec<(usize, f64)>> = vec![Vec::new(); base.len()];
    for &j in &dependent {
        let rhs = DMatrix::from_fn(w.nrows(), 1, |i, _| w[(i, j)] / norms[j]);
        let k = svd
            .solve(&rhs, 1e-12)
            .map_err(|e| fail("regressor", format!("grouping solve failed: {e}")))?;
        for (bi, &b) in base.iter().enumerate() {
            // k is in scaled units: theta_j's coefficient in beta_b is k norms[j] / norms[b].
            if k[bi].abs() <= DEPENDENT_TOL {
                continue;
            }
            groups[bi].push((j, snap(k[bi] * norms[j] / norms[b])));
        }
    }
    let mut sv = DMatrix::from_fn(w.nrows(), nth, |i, j| {
        if norms[j] > 0.0 {
            w[(i, j)] / norms[j]
        } else {
            0.0
        }
    })
    .singular_values()
    .as_slice()
    .to_vec();
    sv.sort_by(|x, y| y.total_cmp(x));
    let rank = sv.iter().filter(|&&s| s > DEPENDENT_TOL * sv[0]).count();
    if rank != base.len() {
        return Err(fail(
            "base parameters",
            format!(
                "the stacked regressor has rank {rank} but {} base columns were found",
                base.len()
            ),
        ));
    }
    // Fresh states: W theta = W_b beta for the grouping as rounded, column by column.
    let check = stacked(a, d, r, 16.max(nth.div_ceil(nv)), 0xBA5E_0002)?;
    let mut worst = 0.0f64;
    for &j in &dependent {
        let mut res = check.column(j).clone_owned();
        let scale = res.norm();
        for (bi, g) in groups.iter().enumerate() {
            if let Some(&(_, c)) = g.iter().find(|(dj, _)| *dj == j) {
                res -= check.column(base[bi]) * c;
            }
        }
        worst = worst.max(res.norm() / scale);
    }
    if worst > CHECK_TOL {
        return Err(fail(
            "base parameters",
            format!("the grouping reproduces the dependent columns only to {worst:e} relative"),
        ));
    }
    Ok(BaseParameters {
        base,
        zero,
        dependent,
        groups,
        rows: w.nrows(),
        singular_values: sv,
        check_residual: worst,
    })
}
