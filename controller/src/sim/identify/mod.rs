//! Identification of a robot's base inertial parameters (and joint friction) from a logged run.
//!
//! The reduced dynamics are linear in the base parameters beta: Yb(q, nu, nudot) beta = Bbar(q)
//! (tau - f(w)), with w = Bbar(q)^T nu the joint rates and f the joint friction. From a log of the
//! measured q, the encoder angles and the applied tau ([`log::IdentLog`]):
//!
//! 1. every measured position (q and the wheel angles) is low-passed by a zero-phase 4th-order
//!    Butterworth filter ([`filter`], cut-off [`Options::cutoff`]) and differentiated by central
//!    differences; nu solves Bbar(q)^T nu = w, and nudot is nu's central difference;
//! 2. tau, shifted by half a sample ((tau_k-1 + tau_k) / 2: the central difference at t_k spans the
//!    periods of tau_k-1 and tau_k) is low-passed by the same filter, so both sides of the equation see
//!    the same filter;
//! 3. samples are decimated ([`Options::decimate`]), the filter's edges ([`Options::trim`]) dropped
//!    and, when friction is fitted, every sample with a joint slower than [`Options::stick_rate`]
//!    (where the friction may be sticking, not sliding) left out;
//! 4. the samples before the validation part (the last [`Options::validation_fraction`] of the log)
//!    are stacked into W beta = Bbar tau (with friction, the columns Bbar_i sgn(w_i) and Bbar_i w_i of
//!    each joint's Coulomb and viscous coefficients join W) and solved by weighted least squares
//!    ([`fit`]);
//! 5. the fit predicts the joint torques on the validation part, tau = Bbar^-1 (Yb beta + Bbar f),
//!    compared with the applied ones;
//! 6. the base parameters are written back as the robot's parameters: the smallest change of the
//!    nominal standard parameters theta_0 that gives the fitted beta, theta = theta_0 + P^+ (beta -
//!    P theta_0) with beta = P theta, then `params_from_standard` ([`convert`]).

pub mod convert;
pub mod filter;
pub mod fit;
pub mod generated;
pub mod log;
pub mod numeric;
pub mod report;

use super::error::Error;
use filter::{ZeroPhaseLowPass, derivative};
use log::{IdentLog, PlantTruth};
use model::Dynamics;
use nalgebra::{DMatrix, DVector, SVector};
use report::{BaseParameter, FrictionEstimate, Report};
use std::collections::BTreeMap;

/// The identification's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Cut-off of the zero-phase low-pass, Hz.
    pub cutoff: f64,
    /// Keep every `decimate`-th sample after filtering.
    pub decimate: usize,
    /// Seconds dropped at each end of the log (the filter's edges).
    pub trim: f64,
    /// The last fraction of the log's duration kept for validation, in (0, 1).
    pub validation_fraction: f64,
    /// Fit each joint's Coulomb and viscous friction.
    pub friction: bool,
    /// With friction: samples with any |w_i| below this rate (rad/s or m/s) are left out.
    pub stick_rate: f64,
    /// A base parameter counts as well conditioned when its standard deviation is below this
    /// fraction of its estimate.
    pub max_relative_std: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            cutoff: 5.0,
            decimate: 10,
            trim: 1.0,
            validation_fraction: 0.25,
            friction: false,
            stick_rate: 0.05,
            max_relative_std: 0.01,
        }
    }
}

/// Base regressor of a robot: Yb(q, nu, nudot), NV x NB.
pub type BaseRegressorFn<'a, const NQ: usize, const NV: usize> =
    Box<dyn Fn(&SVector<f64, NQ>, &SVector<f64, NV>, &SVector<f64, NV>) -> DMatrix<f64> + 'a>;
/// theta (NTH) of a set of named parameters.
pub type StandardFn<'a> = Box<dyn Fn(&BTreeMap<String, f64>) -> Result<DVector<f64>, String> + 'a>;
/// The named parameters of theta on top of a set of named parameters.
pub type ParamsFn<'a> =
    Box<dyn Fn(&DVector<f64>, &BTreeMap<String, f64>) -> Vec<(String, f64)> + 'a>;

/// What identification needs of a robot generated with symbolic parameters, built from its module by
/// [`crate::identification_model!`].
pub struct RobotModel<'a, const NQ: usize, const NV: usize> {
    /// Robot module name.
    pub robot: &'a str,
    /// Where the regressor comes from: `generated` (the module's) or `numeric` ([`numeric`]).
    pub regressor: &'static str,
    /// Names of the base parameters (NB).
    pub base_names: Vec<String>,
    /// Each base parameter as a linear combination of standard parameters, printed.
    pub base_expressions: Vec<String>,
    /// Yb(q, nu, nudot).
    pub base_regressor: BaseRegressorFn<'a, NQ, NV>,
    /// P (NB x NTH) with beta = P theta.
    pub base_map: DMatrix<f64>,
    /// theta (NTH) of a set of named parameters (fields not named keep the description's values).
    pub standard_of: StandardFn<'a>,
    /// Every named parameter after `params_from_standard(theta)` on top of the given parameters.
    pub params_of: ParamsFn<'a>,
    /// The nominal parameters (the description's, or a given file's): where the fit starts from.
    pub nominal: BTreeMap<String, f64>,
}

impl<const NQ: usize, const NV: usize> core::fmt::Debug for RobotModel<'_, NQ, NV> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("RobotModel")
            .field("robot", &self.robot)
            .field("base_names", &self.base_names)
            .finish_non_exhaustive()
    }
}

/// The filtered signals at every sample of the log.
struct Signals<const NQ: usize, const NV: usize, const NU: usize> {
    q: Vec<SVector<f64, NQ>>,
    nu: Vec<SVector<f64, NV>>,
    nudot: Vec<SVector<f64, NV>>,
    /// Joint rates w = Bbar^T nu.
    w: Vec<SVector<f64, NU>>,
    tau: Vec<SVector<f64, NU>>,
}

fn fail(log: &IdentLog, problem: String) -> Error {
    Error::Identify {
        path: log.path.clone(),
        problem,
    }
}

/// Solves the square system a x = b (NV = NU), or None when a is singular.
fn solve_square(a: DMatrix<f64>, b: DVector<f64>) -> Option<DVector<f64>> {
    a.lu().solve(&b)
}

fn signals<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize>(
    model: &D,
    log: &IdentLog,
    lp: &ZeroPhaseLowPass,
) -> Result<Signals<NQ, NV, NU>, Error>
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    let n = log.t.len();
    let dt = log.dt();
    let column = |f: &dyn Fn(usize) -> f64| lp.apply(&(0..n).map(f).collect::<Vec<_>>());
    let qf: Vec<Vec<f64>> = (0..NQ).map(|c| column(&|k| log.q[k][c])).collect();
    let phif: Vec<Vec<f64>> = (0..2)
        .map(|c| column(&|k| log.wheel_angles[k][c]))
        .collect();
    // Joint rates: the wheels' from their encoder angles, the arm's from its positions.
    let mut rates: Vec<Vec<f64>> = phif.iter().map(|p| derivative(p, dt)).collect();
    rates.extend((3..NQ).map(|c| derivative(&qf[c], dt)));
    let tauf: Vec<Vec<f64>> = (0..NU)
        .map(|i| column(&|k| 0.5 * (log.tau[k.saturating_sub(1)][i] + log.tau[k][i])))
        .collect();
    let mut out = Signals {
        q: Vec::with_capacity(n),
        nu: Vec::with_capacity(n),
        nudot: Vec::with_capacity(n),
        w: Vec::with_capacity(n),
        tau: Vec::with_capacity(n),
    };
    for k in 0..n {
        let q = SVector::<f64, NQ>::from_fn(|c, _| qf[c][k]);
        let w = SVector::<f64, NU>::from_fn(|i, _| rates[i][k]);
        let bbar = model.reduced_input_matrix(&q);
        let bt = DMatrix::from_fn(NU, NV, |i, j| bbar[(j, i)]);
        let nu =
            solve_square(bt, DVector::from_iterator(NU, w.iter().copied())).ok_or_else(|| {
                fail(
                    log,
                    format!(
                        "Bbar(q) is singular at t = {} s: no nu for the joint rates",
                        log.t[k]
                    ),
                )
            })?;
        out.q.push(q);
        out.nu.push(SVector::<f64, NV>::from_fn(|i, _| nu[i]));
        out.w.push(w);
        out.tau.push(SVector::<f64, NU>::from_fn(|i, _| tauf[i][k]));
    }
    let nud: Vec<Vec<f64>> = (0..NV)
        .map(|i| derivative(&out.nu.iter().map(|v| v[i]).collect::<Vec<_>>(), dt))
        .collect();
    out.nudot = (0..n)
        .map(|k| SVector::<f64, NV>::from_fn(|i, _| nud[i][k]))
        .collect();
    Ok(out)
}

/// The rows of one sample: [Yb | friction columns] (NV x (NB + 2 NU when friction)) and Bbar tau.
fn sample_rows<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize>(
    model: &D,
    robot: &RobotModel<'_, NQ, NV>,
    s: &Signals<NQ, NV, NU>,
    k: usize,
    friction: bool,
) -> (DMatrix<f64>, DVector<f64>)
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    let yb = (robot.base_regressor)(&s.q[k], &s.nu[k], &s.nudot[k]);
    let bbar = model.reduced_input_matrix(&s.q[k]);
    let nb = yb.ncols();
    let cols = nb + if friction { 2 * NU } else { 0 };
    let mut rows = DMatrix::zeros(NV, cols);
    rows.view_mut((0, 0), (NV, nb)).copy_from(&yb);
    if friction {
        for i in 0..NU {
            let wi = s.w[k][i];
            for r in 0..NV {
                rows[(r, nb + 2 * i)] = bbar[(r, i)] * wi.signum();
                rows[(r, nb + 2 * i + 1)] = bbar[(r, i)] * wi;
            }
        }
    }
    let y = bbar * s.tau[k];
    (rows, DVector::from_iterator(NV, y.iter().copied()))
}

/// Identifies the base parameters of `robot` (dynamics `model`, the nominal model: only its
/// kinematics, Bbar, is used) from `log`; `truth`, when given, is the simulated plant's.
pub fn identify<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize>(
    model: &D,
    robot: &RobotModel<'_, NQ, NV>,
    log: &IdentLog,
    truth: Option<&PlantTruth>,
    opts: &Options,
) -> Result<Report, Error>
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    if NU != NV {
        return Err(fail(
            log,
            format!("needs NU = NV, the robot has NU = {NU}, NV = {NV}"),
        ));
    }
    if !(opts.validation_fraction > 0.0 && opts.validation_fraction < 1.0) {
        return Err(fail(
            log,
            "the validation fraction must be in (0, 1)".into(),
        ));
    }
    let dt = log.dt();
    let lp = ZeroPhaseLowPass::new(opts.cutoff, 1.0 / dt).ok_or_else(|| {
        fail(
            log,
            format!(
                "cut-off {} Hz is not below the log's Nyquist rate {} Hz",
                opts.cutoff,
                0.5 / dt
            ),
        )
    })?;
    let s = signals::<D, NQ, NV, NU, NC>(model, log, &lp)?;
    let (t0, t1) = match (log.t.first(), log.t.last()) {
        (Some(a), Some(b)) => (*a, *b),
        _ => return Err(fail(log, "the log is empty".into())),
    };
    let split = t1 - opts.validation_fraction * (t1 - t0);
    let keep = |k: usize| {
        let t = log.t[k];
        k.is_multiple_of(opts.decimate.max(1))
            && t >= t0 + opts.trim
            && t <= t1 - opts.trim
            && (!opts.friction || s.w[k].iter().all(|w| w.abs() >= opts.stick_rate))
    };
    let (est, val): (Vec<usize>, Vec<usize>) = (0..log.t.len())
        .filter(|k| keep(*k))
        .partition(|k| log.t[*k] < split);
    let nb = robot.base_names.len();
    let unknowns = nb + if opts.friction { 2 * NU } else { 0 };
    if est.len() * NV <= unknowns || val.is_empty() {
        return Err(fail(
            log,
            format!(
                "{} estimation and {} validation samples are left after trimming {} s, decimating \
                 by {} and dropping slow joints: too few for {unknowns} unknowns",
                est.len(),
                val.len(),
                opts.trim,
                opts.decimate
            ),
        ));
    }
    let mut w = DMatrix::zeros(est.len() * NV, unknowns);
    let mut y = DVector::zeros(est.len() * NV);
    let mut eq = Vec::with_capacity(est.len() * NV);
    for (i, k) in est.iter().enumerate() {
        let (rows, rhs) = sample_rows::<D, NQ, NV, NU, NC>(model, robot, &s, *k, opts.friction);
        w.view_mut((i * NV, 0), (NV, unknowns)).copy_from(&rows);
        y.rows_mut(i * NV, NV).copy_from(&rhs);
        eq.extend(0..NV);
    }
    let fit = fit::weighted_least_squares(&w, &y, &eq, NV).map_err(|e| {
        let name = |j: usize| {
            robot.base_names.get(j).cloned().unwrap_or_else(|| {
                let i = (j - nb) / 2;
                format!(
                    "{} friction of input {i}",
                    if (j - nb).is_multiple_of(2) {
                        "Coulomb"
                    } else {
                        "viscous"
                    }
                )
            })
        };
        fail(
            log,
            match e {
                fit::FitError::TooFewRows { rows, unknowns } => {
                    format!("{rows} equations for {unknowns} unknowns")
                }
                fit::FitError::RankDeficient {
                    unknown,
                    condition_number,
                } => format!(
                    "the excitation leaves {} unexcited (condition number {condition_number:.3e})",
                    name(unknown)
                ),
                fit::FitError::Numerical => "the SVD failed".into(),
            },
        )
    })?;
    // Validation: predicted joint torques against the applied ones (filtered as the fit saw them, and
    // raw).
    // The joint torques the fit predicts at sample j of `sig` (log sample k):
    // tau = Bbar^-1 (Yb beta + Bbar f).
    let predict = |sig: &Signals<NQ, NV, NU>, j: usize, k: usize| {
        let (rows, _) = sample_rows::<D, NQ, NV, NU, NC>(model, robot, sig, j, opts.friction);
        let pred = &rows * &fit.x;
        let bbar = model.reduced_input_matrix(&sig.q[j]);
        let b = DMatrix::from_fn(NV, NU, |i, c| bbar[(i, c)]);
        solve_square(b, pred)
            .ok_or_else(|| fail(log, format!("Bbar(q) is singular at t = {} s", log.t[k])))
    };
    let (mut err2, mut ref2) = (vec![0.0; NU], vec![0.0; NU]);
    let (mut raw_err2, mut raw2) = (0.0, 0.0);
    for k in &val {
        let tau = predict(&s, *k, *k)?;
        for i in 0..NU {
            err2[i] += (tau[i] - s.tau[*k][i]).powi(2);
            ref2[i] += s.tau[*k][i].powi(2);
            let raw = log.tau[*k][i];
            raw_err2 += (tau[i] - raw).powi(2);
            raw2 += raw * raw;
        }
    }
    // In simulation, the same fit along the plant's true motion (q, nu and the mean nudot over each
    // control period, over which the applied torque is held) against the raw applied torque: what
    // the fitted parameters predict when the motion is known, apart from the filter's estimates.
    let prediction_rms_rel_true_motion = match log.truth.as_ref() {
        Some(tr) => {
            let n = val.len();
            let mut t = Signals::<NQ, NV, NU> {
                q: Vec::with_capacity(n),
                nu: Vec::with_capacity(n),
                nudot: Vec::with_capacity(n),
                w: Vec::with_capacity(n),
                tau: Vec::with_capacity(n),
            };
            let column = |x: &[f64], i: usize| x.get(i).copied().unwrap_or(0.0);
            for k in &val {
                let q = SVector::<f64, NQ>::from_fn(|i, _| column(&tr.q[*k], i));
                let nu = SVector::<f64, NV>::from_fn(|i, _| column(&tr.nu[*k], i));
                let bbar = model.reduced_input_matrix(&q);
                t.w.push(bbar.transpose() * nu);
                t.q.push(q);
                t.nu.push(nu);
                t.nudot
                    .push(SVector::from_fn(|i, _| column(&tr.nudot[*k], i)));
                t.tau.push(SVector::from_fn(|i, _| log.tau[*k][i]));
            }
            let (mut e2, mut r2) = (0.0, 0.0);
            for (j, k) in val.iter().enumerate() {
                let tau = predict(&t, j, *k)?;
                for i in 0..NU {
                    e2 += (tau[i] - t.tau[j][i]).powi(2);
                    r2 += t.tau[j][i].powi(2);
                }
            }
            Some((e2 / r2).sqrt())
        }
        None => None,
    };
    let prediction_rms_rel = (err2.iter().sum::<f64>() / ref2.iter().sum::<f64>()).sqrt();
    let per_joint: Vec<f64> = err2
        .iter()
        .zip(&ref2)
        .map(|(e, r)| (e / r).sqrt())
        .collect();
    let base_true = truth
        .map(|t| (robot.standard_of)(&t.params.params).map(|th| &robot.base_map * th))
        .transpose()
        .map_err(|e| fail(log, format!("the plant's parameters: {e}")))?;
    let theta_nominal = (robot.standard_of)(&robot.nominal)
        .map_err(|e| fail(log, format!("the nominal parameters: {e}")))?;
    let base_nominal = &robot.base_map * &theta_nominal;
    let base_parameters: Vec<BaseParameter> = (0..nb)
        .map(|j| {
            let estimate = fit.x[j];
            let std = fit.std[j];
            let t = base_true.as_ref().map(|b| b[j]);
            BaseParameter {
                name: robot.base_names[j].clone(),
                expression: robot.base_expressions.get(j).cloned().unwrap_or_default(),
                estimate,
                std,
                truth: t,
                rel_error: t.and_then(|t| (t != 0.0).then(|| ((estimate - t) / t).abs())),
                abs_error: t.map(|t| (estimate - t).abs()),
                nominal: base_nominal[j],
                relative_std: std / estimate.abs(),
                well_conditioned: std < opts.max_relative_std * estimate.abs(),
            }
        })
        .collect();
    let friction = if opts.friction {
        (0..NU)
            .map(|i| FrictionEstimate {
                input: i,
                coulomb: fit.x[nb + 2 * i],
                coulomb_std: fit.std[nb + 2 * i],
                viscous: fit.x[nb + 2 * i + 1],
                viscous_std: fit.std[nb + 2 * i + 1],
                true_breakaway: truth.and_then(|t| t.friction).map(|f| f.a0 + f.a1),
                true_viscous: truth.and_then(|t| t.friction).map(|f| f.viscous),
            })
            .collect()
    } else {
        Vec::new()
    };
    let beta = fit.x.rows(0, nb).into_owned();
    let (params, consistency) =
        convert::write_back(robot, &theta_nominal, &beta).map_err(|e| fail(log, e))?;
    let derivative_errors = log
        .truth
        .as_ref()
        .map(|tr| report::derivative_errors(&s.nu, &s.nudot, tr, &est));
    Ok(Report {
        robot: robot.robot.to_string(),
        regressor: robot.regressor.to_string(),
        log: log.path.display().to_string(),
        condition_number: fit.condition_number,
        prediction_rms_rel,
        prediction_rms_rel_per_input: per_joint,
        prediction_rms_rel_raw: (raw_err2 / raw2).sqrt(),
        prediction_rms_rel_true_motion,
        residual_rms: fit.residual_rms.clone(),
        equation_sigma: fit.equation_sigma.clone(),
        estimation_samples: est.len(),
        validation_samples: val.len(),
        validation_from: split,
        cutoff_hz: opts.cutoff,
        decimate: opts.decimate,
        base_parameters,
        friction,
        derivative_errors,
        physical_consistency: consistency,
        params,
    })
}
