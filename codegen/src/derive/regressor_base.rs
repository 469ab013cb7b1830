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
//! the dependence is exact), so that Y theta = Y_b (theta_b + K theta_d) = Y_b beta.
//!
//! K depends only on kinematic constants: the joint geometry (numbers in the model) and the wheel
//! radius r, a parameter. To state it for every r, K is computed at the same states at six radii
//! ([`RADII`] times the description's) and each coefficient is fitted by the Laurent polynomial in
//! r with the fewest terms among the powers [`POWERS`] that reproduces it to 1e-10 (a wheel's spin
//! rate is v / r, so its parameters enter with 1, 1 / r and 1 / r^2); a coefficient that no such
//! polynomial fits is kept as its value at the description's radius and marked. Each number is
//! replaced by its rounding to the fewest significant digits (at most 10) within [`SNAP_TOL`] of it,
//! so that products of the description's decimals, which the least-squares solve returns to about
//! 1e-13, print and act as they would be written; a coefficient whose contribution relative to the
//! column norms is below [`DEPENDENT_TOL`] at every radius is dropped. The rank of W (by SVD) must
//! equal the number of base columns, and the grouping is checked at fresh states at the
//! description's radius and at 1.7 times it (the residual W_d - W_b K relative to |W_d|), or
//! generation fails.

use super::Derived;
use super::regressor::{Regressor, uniform};
use super::sample::Sampler;
use crate::Error;
use crate::expr::{Arena, Evaluator, Id};
use nalgebra::{DMatrix, DVector};
use rand_chacha::ChaCha8Rng;
use rand_core::SeedableRng;

/// A column is zero when its norm is below this fraction of the largest column norm.
pub const ZERO_TOL: f64 = 1e-10;
/// A (unit) column is dependent when its part outside the kept columns' span is below this.
pub const DEPENDENT_TOL: f64 = 1e-8;
/// Relative distance within which a coefficient is replaced by a rounding to fewer digits.
pub const SNAP_TOL: f64 = 1e-12;
/// The grouping must reproduce the dependent columns at fresh states to this relative accuracy.
const CHECK_TOL: f64 = 1e-10;

/// Wheel radii, as multiples of the description's, at which the grouping is computed to find
/// how each coefficient depends on the radius; the last one only checks the fit.
pub const RADII: [f64; 6] = [1.0, 0.5, 0.7, 1.4, 2.0, 2.9];
/// Powers of the wheel radius a coefficient may contain (the rolling map is v / r and the
/// velocities enter the energy quadratically).
pub const POWERS: [i32; 5] = [0, -1, -2, 1, 2];

/// A grouping coefficient as a Laurent polynomial in the wheel radius: sum of c r^k over
/// `terms` = (k, c).
#[derive(Clone, Debug, PartialEq)]
pub struct Coefficient {
    /// (power of r, coefficient), powers distinct.
    pub terms: Vec<(i32, f64)>,
    /// Whether the dependence on r was recognised; when false `terms` is the single number at the
    /// description's radius.
    pub exact_in_radius: bool,
}

impl Coefficient {
    /// Its value at wheel radius `r`.
    pub fn at(&self, r: f64) -> f64 {
        self.terms.iter().map(|&(k, c)| c * r.powi(k)).sum()
    }
}

/// The base-parameter structure of a regressor.
#[derive(Clone, Debug)]
pub struct BaseParameters {
    /// Indices (into the standard parameters) of the base columns, increasing.
    pub base: Vec<usize>,
    /// Indices of the zero columns (unidentifiable parameters).
    pub zero: Vec<usize>,
    /// Indices of the dependent nonzero columns (regrouped into the base parameters).
    pub dependent: Vec<usize>,
    /// For each base column, the dependent parameters grouped into it with their coefficients.
    pub groups: Vec<Vec<(usize, Coefficient)>>,
    /// Rows of the stacked regressor used to find the structure.
    pub rows: usize,
    /// Singular values of the column-scaled stacked regressor, largest first.
    pub singular_values: Vec<f64>,
    /// The worst residual of the grouping at the check states, relative to the columns' norms.
    pub check_residual: f64,
}

/// The regressor stacked over `states` random states drawn from `seed`, with the wheel radius
/// `radius` (symbol, value) when given.
fn stacked(
    a: &Arena,
    d: &Derived,
    r: &Regressor,
    states: usize,
    seed: u64,
    radius: Option<(Id, f64)>,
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
        if let Some((sym, value)) = radius {
            env.insert(sym, value);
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

/// `x` rounded to the fewest significant digits (at most 10) within [`SNAP_TOL`] of it, or `x`.
fn snap(x: f64) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    for digits in 0..10 {
        let rounded: f64 = format!("{x:.digits$e}").parse().unwrap_or(x);
        if (rounded - x).abs() <= SNAP_TOL * x.abs() {
            return rounded;
        }
    }
    x
}

/// Column structure of `w` in the order of its columns: (base, zero, dependent) indices.
fn structure(
    a: &Arena,
    r: &Regressor,
    w: &DMatrix<f64>,
    norms: &[f64],
) -> (Vec<usize>, Vec<usize>, Vec<usize>) {
    let nv = r.y.rows;
    let max_norm = norms.iter().copied().fold(0.0, f64::max);
    let (mut base, mut zero, mut dependent) = (Vec::new(), Vec::new(), Vec::new());
    let mut basis: Vec<DVector<f64>> = Vec::new();
    for (j, &norm) in norms.iter().enumerate() {
        // Symbolically zero columns are zero without a tolerance.
        let symbolic_zero = (0..nv).all(|i| a.as_num(r.y.get(i, j)) == Some(0.0));
        if symbolic_zero || norm <= ZERO_TOL * max_norm {
            zero.push(j);
            continue;
        }
        let mut u = w.column(j) / norm;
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
    (base, zero, dependent)
}

/// K with W_b K = W_d (rows: base columns, columns: dependent columns), solved with W_b's columns
/// scaled to unit norm and unscaled.
fn grouping(w: &DMatrix<f64>, base: &[usize], dependent: &[usize]) -> Result<DMatrix<f64>, String> {
    let norms: Vec<f64> = (0..w.ncols()).map(|j| w.column(j).norm()).collect();
    let wb = DMatrix::from_fn(w.nrows(), base.len(), |i, k| {
        w[(i, base[k])] / norms[base[k]]
    });
    let wd = DMatrix::from_fn(w.nrows(), dependent.len(), |i, k| w[(i, dependent[k])]);
    let k = wb.svd(true, true).solve(&wd, 1e-12)?;
    Ok(DMatrix::from_fn(base.len(), dependent.len(), |b, j| {
        k[(b, j)] / norms[base[b]]
    }))
}

/// The Laurent polynomial in r through `values` at `radii` with the fewest [`POWERS`] (up to
/// three terms) that fits them to 1e-10 relative, each coefficient snapped; None when none fits.
fn fit_radius(radii: &[f64], values: &[f64]) -> Option<Vec<(i32, f64)>> {
    let scale = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut subsets: Vec<Vec<i32>> = POWERS.iter().map(|&k| vec![k]).collect();
    for (i, &x) in POWERS.iter().enumerate() {
        for &y in &POWERS[i + 1..] {
            subsets.push(vec![x, y]);
        }
    }
    for (i, &x) in POWERS.iter().enumerate() {
        for (j, &y) in POWERS.iter().enumerate().skip(i + 1) {
            for &z in &POWERS[j + 1..] {
                subsets.push(vec![x, y, z]);
            }
        }
    }
    for ks in subsets {
        let v = DMatrix::from_fn(radii.len(), ks.len(), |i, c| radii[i].powi(ks[c]));
        let rhs = DVector::from_column_slice(values);
        let Ok(c) = v.clone().svd(true, true).solve(&rhs, 1e-14) else {
            continue;
        };
        let terms: Vec<(i32, f64)> = ks
            .iter()
            .zip(c.iter())
            .map(|(&k, &c)| (k, snap(c)))
            .collect();
        let fits = radii.iter().zip(values).all(|(&r, &y)| {
            let p: f64 = terms.iter().map(|&(k, c)| c * r.powi(k)).sum();
            (p - y).abs() <= 1e-10 * scale
        });
        if fits {
            return Some(terms);
        }
    }
    None
}

/// Finds the base parameters of `r` (see the module documentation).
///
/// # Errors
/// An evaluation error, or [`Error::Generate`] when the rank of the stacked regressor differs
/// from the number of base columns or the grouping does not reproduce the dependent columns.
pub fn base_parameters(a: &Arena, d: &Derived, r: &Regressor) -> Result<BaseParameters, Error> {
    let (nv, nth) = (r.y.rows, r.y.cols);
    let fail = |element: &str, problem: String| Error::Generate {
        path: d.robot.source.clone(),
        element: element.to_owned(),
        problem,
    };
    // At least four rows per parameter.
    let states = (4 * nth).div_ceil(nv).max(32);
    let seed = 0xBA5E_0001;
    let w = stacked(a, d, r, states, seed, None)?;
    let norms: Vec<f64> = (0..nth).map(|j| w.column(j).norm()).collect();
    let max_norm = norms.iter().copied().fold(0.0, f64::max);
    if max_norm == 0.0 || !max_norm.is_finite() {
        return Err(fail(
            "regressor",
            "the stacked regressor is zero or not finite".into(),
        ));
    }
    let (base, zero, dependent) = structure(a, r, &w, &norms);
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
    // The grouping at several wheel radii (same states), then each coefficient as a function of r.
    let radius = d
        .params
        .iter()
        .find(|p| p.symbol == d.geometry.wheel_radius);
    let r0 = radius.map_or(1.0, |p| p.default);
    let mut ks = Vec::new();
    let radii: Vec<f64> = match radius {
        Some(_) => RADII.iter().map(|f| f * r0).collect(),
        None => vec![r0],
    };
    for &rv in &radii {
        let wr = match radius {
            Some(p) => stacked(a, d, r, states, seed, Some((p.symbol, rv)))?,
            None => w.clone(),
        };
        ks.push(
            grouping(&wr, &base, &dependent)
                .map_err(|e| fail("regressor", format!("grouping solve failed: {e}")))?,
        );
    }
    let mut groups: Vec<Vec<(usize, Coefficient)>> = vec![Vec::new(); base.len()];
    for (dj, &j) in dependent.iter().enumerate() {
        for (bi, &b) in base.iter().enumerate() {
            let values: Vec<f64> = ks.iter().map(|k| k[(bi, dj)]).collect();
            // Negligible at every radius, relative to the two columns' norms: not grouped.
            if values
                .iter()
                .all(|v| (v * norms[b] / norms[j]).abs() <= DEPENDENT_TOL)
            {
                continue;
            }
            let coefficient = match fit_radius(&radii, &values) {
                Some(terms) if radius.is_some() => Coefficient {
                    terms,
                    exact_in_radius: true,
                },
                _ => Coefficient {
                    terms: vec![(0, snap(values[0]))],
                    exact_in_radius: radius.is_none(),
                },
            };
            groups[bi].push((j, coefficient));
        }
    }
    // Fresh states (and, with a symbolic radius, another radius): W theta = W_b beta for the
    // grouping as fitted and rounded, column by column.
    let mut worst = 0.0f64;
    for rv in [r0, 1.7 * r0] {
        let check = stacked(
            a,
            d,
            r,
            16.max(nth.div_ceil(nv)),
            0xBA5E_0002,
            radius.map(|p| (p.symbol, rv)),
        )?;
        for &j in &dependent {
            let mut res = check.column(j).clone_owned();
            let scale = res.norm();
            for (bi, g) in groups.iter().enumerate() {
                if let Some((_, c)) = g.iter().find(|(dj, _)| *dj == j)
                    && (c.exact_in_radius || rv == r0)
                {
                    res -= check.column(base[bi]) * c.at(rv);
                }
            }
            worst = worst.max(res.norm() / scale);
        }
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
