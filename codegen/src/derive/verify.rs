//! Property verification of a derived model before anything is emitted.
//!
//! Identities (M symmetric, Mdot - 2C skew, d/dt(Mbar) - 2Cbar skew, A S = 0) are first
//! tried exactly with the trig normal form; when that exceeds its limits (or a
//! floating coefficient leaves a rounding residue) they are checked numerically at
//! seeded random states to a relative tolerance. Positive definiteness of M and Mbar
//! (Cholesky) and full column rank of B and Bbar (SVD) are checked at the same states.

use super::sample::Sampler;
use super::{Derived, coordinate_names, reduce, velocity_names};
use crate::Error;
use crate::expr::count::dag_ops;
use crate::expr::eval::Evaluator;
use crate::expr::nf::{self, NfLimits, Zero};
use crate::expr::{Arena, Id, Matrix};
use nalgebra::DMatrix;
use std::collections::BTreeMap;
use std::fmt;

/// Knobs of [`verify_with`].
#[derive(Clone, Debug)]
pub struct VerifyOptions {
    /// Random states for the numeric checks.
    pub states: usize,
    /// Seed of the state generator.
    pub seed: u64,
    /// Relative tolerance of the numeric identity checks.
    pub tolerance: f64,
    /// Normal-form limits of the exact checks.
    pub limits: NfLimits,
    /// Residuals whose DAG has more distinct operations than this skip the exact attempt.
    pub exact_max_ops: u64,
}

impl Default for VerifyOptions {
    fn default() -> Self {
        VerifyOptions {
            states: 1000,
            seed: 0x5eed_2023,
            tolerance: 1e-10,
            // Small enough that a hopeless expansion gives up in milliseconds.
            limits: NfLimits { max_terms: 2_000 },
            exact_max_ops: 3000,
        }
    }
}

/// How a property was established.
#[derive(Clone, Debug, PartialEq)]
pub enum Method {
    /// Every entry proven zero in the normal form, every coefficient cancelling exactly.
    Exact,
    /// Every entry proven zero in the normal form, some coefficients cancelling only to
    /// `tolerance` of the magnitudes summed into them (rounding of the description's numbers).
    ExactToRounding {
        /// The normal form's cancellation tolerance, relative.
        tolerance: f64,
    },
    /// Checked at `states` random states; the worst relative error seen.
    Numeric {
        /// Number of states.
        states: usize,
        /// Worst relative residual.
        max_rel_error: f64,
    },
    /// A property without a residual (definiteness, rank), tested at `states` random states.
    Sampled {
        /// Number of states.
        states: usize,
        /// The test applied at each state, e.g. `Cholesky factorisation succeeds`.
        test: &'static str,
    },
}

/// One verified property.
#[derive(Clone, Debug, PartialEq)]
pub struct PropertyCheck {
    /// Property name, e.g. `Mdot - 2C skew`.
    pub property: String,
    /// Exact or numeric.
    pub method: Method,
}

/// The outcome of [`verify`]: every property held.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VerifyReport {
    /// One entry per property, in a fixed order.
    pub checks: Vec<PropertyCheck>,
    /// Relative tolerance the [`Method::Numeric`] checks were held to.
    pub tolerance: f64,
    /// Seed of the random states.
    pub seed: u64,
}

impl fmt::Display for VerifyReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for c in &self.checks {
            match c.method {
                Method::Exact => writeln!(f, "{}: proven exactly", c.property)?,
                Method::ExactToRounding { tolerance } => writeln!(
                    f,
                    "{}: proven up to rounding ({tolerance:e} of the terms)",
                    c.property
                )?,
                Method::Numeric {
                    states,
                    max_rel_error,
                } => writeln!(
                    f,
                    "{}: checked at {states} random states (max relative error {max_rel_error:.1e})",
                    c.property
                )?,
                Method::Sampled { states, test } => {
                    writeln!(f, "{}: {test} at {states} random states", c.property)?
                }
            }
        }
        Ok(())
    }
}

/// The definiteness test of M and Mbar at each state.
const CHOLESKY: &str = "Cholesky factorisation succeeds";

/// The rank test of B and Bbar at each state (the threshold below).
const RANK: &str = "every singular value above 1e-9 of the largest";

/// Singular values at most this fraction of the largest count as zero in the rank test.
const RANK_THRESHOLD: f64 = 1e-9;

/// [`verify_with`] with the default options (1000 states, 1e-10 relative).
pub fn verify(d: &mut Derived) -> Result<VerifyReport, Error> {
    verify_with(d, &VerifyOptions::default())
}

/// An identity residual R = 0 over a matrix: entries (i, j) and their residual expressions.
struct Identity {
    property: &'static str,
    residuals: Vec<((usize, usize), Id)>,
}

fn sym_residuals(a: &mut Arena, m: &Matrix) -> Vec<((usize, usize), Id)> {
    let mut out = Vec::new();
    for i in 0..m.rows {
        for j in i + 1..m.cols {
            out.push(((i, j), a.sub(m.get(i, j), m.get(j, i))));
        }
    }
    out
}

/// Entries of N + N^T with N = Mdot - 2C, upper triangle with the diagonal.
fn skew_residuals(a: &mut Arena, mdot: &Matrix, c: &Matrix) -> Vec<((usize, usize), Id)> {
    let m2 = a.num(-2.0);
    let mut out = Vec::new();
    for i in 0..c.rows {
        for j in i..c.cols {
            let t = [
                mdot.get(i, j),
                mdot.get(j, i),
                a.mul(&[m2, c.get(i, j)]),
                a.mul(&[m2, c.get(j, i)]),
            ];
            out.push(((i, j), a.add(&t)));
        }
    }
    out
}

/// Whether every residual is proven zero in the normal form within the limits, and how
/// (`ToRounding` when any one cancels only to rounding level); `None` when one is not.
fn proven(a: &Arena, id: &Identity, o: &VerifyOptions) -> Option<Zero> {
    let mut kind = Zero::Exact;
    for &(_, r) in &id.residuals {
        if a.as_num(r) == Some(0.0) {
            continue;
        }
        if dag_ops(a, &[r]).total > o.exact_max_ops {
            return None;
        }
        match nf::zero_kind(a, r, &o.limits) {
            Ok(Some(Zero::Exact)) => {}
            Ok(Some(Zero::ToRounding)) => kind = Zero::ToRounding,
            Ok(None) | Err(_) => return None,
        }
    }
    Some(kind)
}

/// The method of an identity: proven (as `proven` found), else the numeric check's result.
fn method_of(proof: Option<Zero>, numeric: Method) -> Method {
    match proof {
        Some(Zero::Exact) => Method::Exact,
        Some(Zero::ToRounding) => Method::ExactToRounding {
            tolerance: nf::CANCEL_REL_TOL,
        },
        None => numeric,
    }
}

fn failed(d: &Derived, property: &str, entry: String, detail: String) -> Error {
    Error::PropertyFailed {
        path: d.robot.source.clone(),
        property: property.to_owned(),
        entry,
        detail,
    }
}

/// The matrices of `mats` from one evaluation of their joint tape (row-major entries).
fn split(vals: &[f64], mats: &[&Matrix]) -> Vec<DMatrix<f64>> {
    let mut off = 0;
    mats.iter()
        .map(|m| {
            let x = DMatrix::from_row_slice(m.rows, m.cols, &vals[off..off + m.data.len()]);
            off += m.data.len();
            x
        })
        .collect()
}

/// The largest |qd| and |nu| of a state.
fn rate_scales(d: &Derived, env: &BTreeMap<Id, f64>) -> (f64, f64) {
    let qd_max = d.qd.iter().map(|s| env[s].abs()).fold(0.0, f64::max);
    let nu_max = d.nu.iter().map(|s| env[s].abs()).fold(0.0, f64::max);
    (qd_max, nu_max)
}

/// The four identity residuals and their scales from the matrices (M, Mdot, C, Mbar, Mbar_dot,
/// Cbar, A, S, B, Bbar): M - M^T against |M|; N + N^T with N = Mdot - 2C against
/// max(|Mdot|, 2|C|, |M| |qd|), since velocity terms are sums of M-sized entries times rates whose
/// rounding scales so even where they cancel; the same for Mbar; A S against |A| |S| n. Each scale
/// is the entry scale of the matrices involved, so the tolerance holds whatever the link masses.
fn identity_residuals(v: &[DMatrix<f64>], qd_max: f64, nu_max: f64) -> [(DMatrix<f64>, f64); 4] {
    let (m, mdot, c, mbar, mbar_dot, cbar, am, sm) =
        (&v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7]);
    let n1 = mdot - c * 2.0;
    let n2 = mbar_dot - cbar * 2.0;
    [
        (m - m.transpose(), m.amax()),
        (
            &n1 + n1.transpose(),
            mdot.amax().max(2.0 * c.amax()).max(m.amax() * qd_max),
        ),
        (
            &n2 + n2.transpose(),
            mbar_dot
                .amax()
                .max(2.0 * cbar.amax())
                .max(mbar.amax() * nu_max),
        ),
        (am * sm, am.amax() * sm.amax() * sm.nrows() as f64),
    ]
}

/// The quantities that make up residual entry (i, j) of identity `k`, as text.
fn entry_terms(v: &[DMatrix<f64>], k: usize, i: usize, j: usize) -> String {
    let (m, mdot, c, mbar_dot, cbar) = (&v[0], &v[1], &v[2], &v[4], &v[5]);
    match k {
        0 => format!(
            "M[{i}][{j}] = {:.6e}, M[{j}][{i}] = {:.6e}",
            m[(i, j)],
            m[(j, i)]
        ),
        1 => format!(
            "Mdot[{i}][{j}] = {:.6e}, 2 C[{i}][{j}] = {:.6e}, 2 C[{j}][{i}] = {:.6e}",
            mdot[(i, j)],
            2.0 * c[(i, j)],
            2.0 * c[(j, i)]
        ),
        2 => format!(
            "d/dt(Mbar)[{i}][{j}] = {:.6e}, 2 Cbar[{i}][{j}] = {:.6e}, 2 Cbar[{j}][{i}] = {:.6e}",
            mbar_dot[(i, j)],
            2.0 * cbar[(i, j)],
            2.0 * cbar[(j, i)]
        ),
        _ => "A times S, whose rows are the rolling constraints".to_owned(),
    }
}

/// Which body dominates residual entry `at` of identity `k`. M, C and their reductions are sums
/// of one term per body, each carrying that body's mass and inertia, so the body's share is the
/// change of the residual when its mass and inertia parameters are set to zero. Needs symbolic
/// parameters (numeric models have the numbers folded into every entry).
#[allow(clippy::too_many_arguments)]
fn dominant_body(
    d: &Derived,
    ev: &Evaluator,
    mats: &[&Matrix],
    env: &BTreeMap<Id, f64>,
    k: usize,
    at: (usize, usize),
    qd_max: f64,
    nu_max: f64,
) -> String {
    if k == 3 {
        return "A S involves only the wheel geometry (radius, axle), no body".to_owned();
    }
    if d.params.is_empty() {
        return "the dominant body cannot be named for a model with numeric parameters (set parameters: symbolic to see it)".to_owned();
    }
    let entry = |env: &BTreeMap<Id, f64>| -> Option<f64> {
        let vals = ev.eval_map(env).ok()?;
        let r = identity_residuals(&split(&vals, mats), qd_max, nu_max);
        Some(r[k].0[at])
    };
    let Some(full) = entry(env) else {
        return "the dominant body could not be evaluated".to_owned();
    };
    let mut shares: Vec<(f64, &str)> = Vec::new();
    for link in &d.robot.links {
        let s = super::params::sanitize(&link.name);
        let mut cut = env.clone();
        for p in &d.params {
            let f = p.field.as_str();
            if f == format!("m_{s}") || (f.starts_with('i') && f.ends_with(&format!("_{s}"))) {
                cut.insert(p.symbol, 0.0);
            }
        }
        if let Some(without) = entry(&cut) {
            shares.push(((full - without).abs(), link.name.as_str()));
        }
    }
    let total: f64 = shares.iter().map(|s| s.0).sum();
    match shares.iter().max_by(|a, b| a.0.total_cmp(&b.0)) {
        Some(&(share, name)) if total > 0.0 => format!(
            "link '{name}' carries {:.0}% of the residual (its mass and inertia alone give {share:.3e})",
            100.0 * share / total
        ),
        _ => "no single body carries the residual (it remains with every body removed)".to_owned(),
    }
}

/// Where a symmetric matrix that should be positive definite is not: its smallest eigenvalue
/// against its largest entry, and the coordinate that dominates the eigenvector (the motion that
/// costs no kinetic energy: a coordinate moving no mass, or two coordinates moving the same).
fn weakest_direction(mat: &DMatrix<f64>, coords: &[String]) -> String {
    let e = nalgebra::SymmetricEigen::new(mat.clone());
    let Some((k, low)) = e
        .eigenvalues
        .iter()
        .copied()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(&b.1))
    else {
        return "empty matrix".to_owned();
    };
    let v = e.eigenvectors.column(k);
    let (c, share) =
        v.iter().enumerate().fold(
            (0, 0.0),
            |acc, (i, x)| if x * x > acc.1 { (i, x * x) } else { acc },
        );
    format!(
        "smallest eigenvalue {low:.3e} against the entry scale {:.3e}, its eigenvector {:.0}% along '{}',",
        mat.amax(),
        100.0 * share,
        coords.get(c).map_or("?", String::as_str)
    )
}

/// The state's coordinates and rates by name, e.g. `q.x = 0.1, ..., nu.omega = -1.2`.
fn state_text(d: &Derived, env: &BTreeMap<Id, f64>) -> String {
    let names = d.q.iter().chain(&d.qd).chain(&d.nu);
    let parts: Vec<String> = names
        .map(|&s| format!("{} = {:.6}", d.arena.symbol_name(s).unwrap_or("?"), env[&s]))
        .collect();
    parts.join(", ")
}

/// Verifies every property of docs/design.md; the error names the property and the entry.
pub fn verify_with(d: &mut Derived, o: &VerifyOptions) -> Result<VerifyReport, Error> {
    let a = &mut d.arena;
    let rates: BTreeMap<Id, Id> = d.q.iter().copied().zip(d.qd.iter().copied()).collect();
    let mdot = Matrix {
        rows: d.m.rows,
        cols: d.m.cols,
        data: a.time_derivative(&d.m.data, &rates),
    };
    let qd_sub = reduce::qd_of_nu(a, &d.s, &d.qd, &d.nu);
    let q_rates: BTreeMap<Id, Id> = d.q.iter().map(|&x| (x, qd_sub[&rates[&x]])).collect();
    let mbar_dot = Matrix {
        rows: d.mbar.rows,
        cols: d.mbar.cols,
        data: a.time_derivative(&d.mbar.data, &q_rates),
    };
    let a_s = d.a.mul(a, &d.s);
    let identities = [
        Identity {
            property: "M symmetric",
            residuals: sym_residuals(a, &d.m),
        },
        Identity {
            property: "Mdot - 2C skew",
            residuals: skew_residuals(a, &mdot, &d.c),
        },
        Identity {
            property: "d/dt(Mbar) - 2Cbar skew",
            residuals: skew_residuals(a, &mbar_dot, &d.cbar),
        },
        Identity {
            property: "A S = 0",
            residuals: a_s
                .data
                .iter()
                .enumerate()
                .map(|(k, &r)| ((k / a_s.cols, k % a_s.cols), r))
                .collect(),
        },
    ];
    // The reduced terms were evaluated at theta = 0 (yaw symmetry): compare with the general ones.
    let reduced: Vec<Id> = [&d.mbar, &d.cbar, &d.gbar, &d.bbar]
        .iter()
        .flat_map(|m| m.data.iter().copied())
        .collect();
    let yaw = Identity {
        property: "Mbar, Cbar, Gbar, Bbar independent of the base yaw",
        residuals: d
            .reduced_with_yaw
            .iter()
            .zip(&reduced)
            .enumerate()
            .map(|(k, (&g, &r))| ((k, 0), a.sub(g, r)))
            .collect(),
    };
    let mut yaw_pair = d.reduced_with_yaw.clone();
    yaw_pair.extend_from_slice(&reduced);
    let exact: Vec<Option<Zero>> = identities
        .iter()
        .map(|id| proven(&d.arena, id, o))
        .collect();

    // One tape for every matrix the numeric checks need.
    let mats = [
        &d.m, &mdot, &d.c, &d.mbar, &mbar_dot, &d.cbar, &d.a, &d.s, &d.b, &d.bbar,
    ];
    let outputs: Vec<Id> = mats.iter().flat_map(|m| m.data.iter().copied()).collect();
    let ev = Evaluator::new(&d.arena, &outputs);
    let yaw_exact = proven(&d.arena, &yaw, o);
    let yaw_ev = Evaluator::new(&d.arena, &yaw_pair);
    let mut yaw_worst = 0.0f64;
    let mut sampler = Sampler::new(d, o.seed);
    let mut worst = [0.0f64; 4];
    let (qn, vn) = (coordinate_names(&d.robot), velocity_names(&d.robot));
    for _ in 0..o.states {
        let env = sampler.next_state();
        let vals = ev.eval_map(&env)?;
        let v = split(&vals, &mats);
        let (m, mbar, b, bbar) = (&v[0], &v[3], &v[8], &v[9]);
        let (qd_max, nu_max) = rate_scales(d, &env);
        let checks = identity_residuals(&v, qd_max, nu_max);
        let names: [(&[String], &[String]); 4] = [(&qn, &qn), (&qn, &qn), (&vn, &vn), (&vn, &vn)];
        for (k, (res, scale)) in checks.iter().enumerate() {
            let scale = scale.max(f64::MIN_POSITIVE);
            let (idx, err) = res.iter().enumerate().fold((0, 0.0), |acc, (i, &x)| {
                if x.abs() > acc.1 { (i, x.abs()) } else { acc }
            });
            let rel = err / scale;
            worst[k] = worst[k].max(rel);
            if rel > o.tolerance {
                let (rn, cn) = names[k];
                let (i, j) = (idx % res.nrows(), idx / res.nrows());
                // The symmetric residuals are reported by their upper-triangle entry.
                let (i, j) = if k < 3 { (i.min(j), i.max(j)) } else { (i, j) };
                let row = if k == 3 {
                    format!("row {i}")
                } else {
                    rn[i].clone()
                };
                let terms = entry_terms(&v, k, i, j);
                let cause = dominant_body(d, &ev, &mats, &env, k, (i, j), qd_max, nu_max);
                return Err(failed(
                    d,
                    identities[k].property,
                    format!("({row}, {})", cn[j]),
                    format!(
                        "relative residual {rel:.3e} > tolerance {:.1e} (residual {err:.3e} against the entry scale {scale:.3e}; {terms}); {cause}; at {}",
                        o.tolerance,
                        state_text(d, &env)
                    ),
                ));
            }
        }
        if yaw_exact.is_none() {
            let y = yaw_ev.eval_map(&env)?;
            let (general, at_zero) = y.split_at(y.len() / 2);
            let scale = general
                .iter()
                .fold(f64::MIN_POSITIVE, |s, x| s.max(x.abs()))
                .max(mbar.amax() * nu_max);
            let (k, err) = general
                .iter()
                .zip(at_zero)
                .map(|(g, z)| (g - z).abs())
                .enumerate()
                .fold((0, 0.0), |acc, (i, e)| if e > acc.1 { (i, e) } else { acc });
            let rel = err / scale;
            yaw_worst = yaw_worst.max(rel);
            if rel > o.tolerance {
                return Err(failed(
                    d,
                    yaw.property,
                    format!("entry {k} of (Mbar, Cbar, Gbar, Bbar)"),
                    format!(
                        "relative difference {rel:.3e} > {:.1e} at {}",
                        o.tolerance,
                        state_text(d, &env)
                    ),
                ));
            }
        }
        for (name, mat, coords) in [
            ("M positive definite", m, &qn),
            ("Mbar positive definite", mbar, &vn),
        ] {
            if mat.clone().cholesky().is_none() {
                return Err(failed(
                    d,
                    name,
                    "all".to_owned(),
                    format!(
                        "cholesky fails; {} at {}",
                        weakest_direction(mat, coords),
                        state_text(d, &env)
                    ),
                ));
            }
        }
        for (name, mat) in [("B full column rank", b), ("Bbar full column rank", bbar)] {
            let sv = mat.singular_values();
            let top = sv.max();
            if sv.iter().filter(|&&x| x > RANK_THRESHOLD * top).count() < mat.ncols() {
                return Err(failed(
                    d,
                    name,
                    "all".to_owned(),
                    format!("singular values {sv:.3e}"),
                ));
            }
        }
    }
    let mut checks: Vec<PropertyCheck> = identities
        .iter()
        .zip(exact)
        .zip(worst)
        .map(|((id, ex), w)| PropertyCheck {
            property: id.property.to_owned(),
            method: method_of(
                ex,
                Method::Numeric {
                    states: o.states,
                    max_rel_error: w,
                },
            ),
        })
        .collect();
    checks.push(PropertyCheck {
        property: yaw.property.to_owned(),
        method: method_of(
            yaw_exact,
            Method::Numeric {
                states: o.states,
                max_rel_error: yaw_worst,
            },
        ),
    });
    for (name, test) in [
        ("M positive definite", CHOLESKY),
        ("Mbar positive definite", CHOLESKY),
        ("B full column rank", RANK),
        ("Bbar full column rank", RANK),
    ] {
        checks.push(PropertyCheck {
            property: name.to_owned(),
            method: Method::Sampled {
                states: o.states,
                test,
            },
        });
    }
    Ok(VerifyReport {
        checks,
        tolerance: o.tolerance,
        seed: o.seed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rank_test_states_the_threshold_it_applies() {
        assert!(
            RANK.contains(&format!("{RANK_THRESHOLD:e}")),
            "{RANK} vs {RANK_THRESHOLD:e}"
        );
    }
}
