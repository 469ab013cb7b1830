//! The identification's results: the report, its JSON object and text summary, and the parameter file.

use super::log::Truth;
use nalgebra::SVector;
use serde::Serialize;
use std::fmt::Write as _;

/// One base parameter's estimate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BaseParameter {
    /// Name (`BASE_PARAMETERS`).
    pub name: String,
    /// The exact linear combination of standard parameters it stands for.
    pub expression: String,
    /// The estimate.
    pub estimate: f64,
    /// Its standard deviation from the residual variance and (W^T W)^-1.
    pub std: f64,
    /// The plant's value, when the log carries the truth.
    #[serde(rename = "true")]
    pub truth: Option<f64>,
    /// |estimate - true| / |true| (null when the truth is unknown or zero).
    pub rel_error: Option<f64>,
    /// |estimate - true| (null when the truth is unknown).
    pub abs_error: Option<f64>,
    /// The nominal model's value.
    pub nominal: f64,
    /// std / |estimate|.
    pub relative_std: f64,
    /// Whether std is below the set fraction of |estimate| (`Options::max_relative_std`).
    pub well_conditioned: bool,
}

/// One input's friction estimate: f = coulomb sgn(w) + viscous w.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrictionEstimate {
    /// Input index (right wheel, left wheel, arm joints).
    pub input: usize,
    /// Coulomb level.
    pub coulomb: f64,
    /// Its standard deviation.
    pub coulomb_std: f64,
    /// Viscous coefficient.
    pub viscous: f64,
    /// Its standard deviation.
    pub viscous_std: f64,
    /// The plant's a0 + a1 (its law's level at w = 0), when known.
    pub true_breakaway: Option<f64>,
    /// The plant's viscous coefficient, when known.
    pub true_viscous: Option<f64>,
}

/// One link's physical consistency after the write-back.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Consistency {
    /// Link name.
    pub link: String,
    /// Mass, kg.
    pub mass: f64,
    /// Principal moments of the inertia about the centre of mass, ascending, kg m^2.
    pub principal_moments: Vec<f64>,
    /// m > 0.
    pub mass_positive: bool,
    /// Every principal moment positive.
    pub positive_definite: bool,
    /// I_1 + I_2 >= I_3.
    pub triangle_inequality: bool,
}

/// The RMS errors of the filtered estimates against the simulated truth, relative to the truth's RMS.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DerivativeErrors {
    /// ||nu_est - nu_true|| / ||nu_true|| per coordinate (RMS over the estimation samples).
    pub nu_rms_rel: Vec<f64>,
    /// The same for nudot (against the mean acceleration over each control period).
    pub nudot_rms_rel: Vec<f64>,
}

/// Everything `identify` reports; `--json` prints it as one object.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// Robot module.
    pub robot: String,
    /// `generated` (the module's regressor) or `numeric` (found from the dynamics alone).
    pub regressor: String,
    /// The log file.
    pub log: String,
    /// s_max / s_min of the weighted observation matrix.
    pub condition_number: f64,
    /// RMS of predicted minus applied joint torques over the RMS of the applied ones, on the
    /// validation part (the applied torques filtered as the fit saw them).
    pub prediction_rms_rel: f64,
    /// The same per input.
    pub prediction_rms_rel_per_input: Vec<f64>,
    /// The same against the raw (unfiltered) applied torques.
    pub prediction_rms_rel_raw: f64,
    /// In simulation: the fit's torque along the plant's true motion (q, nu and each control
    /// period's mean nudot) against the raw applied torque, on the validation part.
    pub prediction_rms_rel_true_motion: Option<f64>,
    /// RMS of the fit's residual per equation (nu coordinate), estimation part.
    pub residual_rms: Vec<f64>,
    /// Residual standard deviation per equation after the unweighted solve (the inverse weights).
    pub equation_sigma: Vec<f64>,
    /// Samples in the fit.
    pub estimation_samples: usize,
    /// Samples in the validation.
    pub validation_samples: usize,
    /// Time from which the log is validation, s.
    pub validation_from: f64,
    /// The low-pass cut-off, Hz.
    pub cutoff_hz: f64,
    /// Decimation factor.
    pub decimate: usize,
    /// The base parameters.
    pub base_parameters: Vec<BaseParameter>,
    /// Friction estimates (empty when not fitted).
    pub friction: Vec<FrictionEstimate>,
    /// Errors of the filtered nu and nudot, when the log carries the truth.
    pub derivative_errors: Option<DerivativeErrors>,
    /// Each link's consistency after the write-back.
    pub physical_consistency: Vec<Consistency>,
    /// The written-back parameters.
    #[serde(skip)]
    pub params: Vec<(String, f64)>,
}

/// RMS errors of the filtered nu, nudot against the truth over the samples `at`.
pub fn derivative_errors<const NV: usize>(
    nu: &[SVector<f64, NV>],
    nudot: &[SVector<f64, NV>],
    truth: &Truth,
    at: &[usize],
) -> DerivativeErrors {
    let rel = |est: &dyn Fn(usize, usize) -> f64, tru: &dyn Fn(usize, usize) -> f64| -> Vec<f64> {
        (0..NV)
            .map(|i| {
                let (mut e, mut r) = (0.0, 0.0);
                for k in at {
                    let t = tru(*k, i);
                    e += (est(*k, i) - t).powi(2);
                    r += t * t;
                }
                (e / r).sqrt()
            })
            .collect()
    };
    DerivativeErrors {
        nu_rms_rel: rel(&|k, i| nu[k][i], &|k, i| truth.nu[k][i]),
        nudot_rms_rel: rel(&|k, i| nudot[k][i], &|k, i| truth.nudot[k][i]),
    }
}

impl Report {
    /// The one JSON object of `--json`.
    pub fn json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self)
            .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
        s.push('\n');
        s
    }

    /// The human-readable summary.
    pub fn text(&self) -> String {
        let mut o = String::new();
        let _ = writeln!(
            o,
            "identify {} ({} regressor): {} ({} estimation samples, {} validation samples from t = {:.2} s; \
             zero-phase 4th-order Butterworth at {} Hz, decimated by {})",
            self.robot,
            self.regressor,
            self.log,
            self.estimation_samples,
            self.validation_samples,
            self.validation_from,
            self.cutoff_hz,
            self.decimate
        );
        let _ = writeln!(o, "condition number {:.3e}", self.condition_number);
        let _ = writeln!(
            o,
            "residual RMS per equation: {}",
            fmt_list(&self.residual_rms)
        );
        let _ = writeln!(
            o,
            "validation: torque prediction RMS {:.3} % of the applied torque (per input {}; {:.3} % \
             against the unfiltered torque)",
            100.0 * self.prediction_rms_rel,
            self.prediction_rms_rel_per_input
                .iter()
                .map(|v| format!("{:.2} %", 100.0 * v))
                .collect::<Vec<_>>()
                .join(", "),
            100.0 * self.prediction_rms_rel_raw
        );
        if let Some(t) = self.prediction_rms_rel_true_motion {
            let _ = writeln!(
                o,
                "validation along the plant's true motion: torque prediction RMS {:.3} % of the \
                 applied (unfiltered) torque",
                100.0 * t
            );
        }
        if let Some(d) = &self.derivative_errors {
            let _ = writeln!(
                o,
                "filtered estimates against the truth (RMS relative): nu {}, nudot {}",
                fmt_list(&d.nu_rms_rel),
                fmt_list(&d.nudot_rms_rel)
            );
        }
        let _ = writeln!(
            o,
            "{:<24} {:>12} {:>10} {:>12} {:>9} {:>12}  expression",
            "base parameter", "estimate", "std %", "true", "error %", "nominal"
        );
        for b in &self.base_parameters {
            let _ = writeln!(
                o,
                "{:<24} {:>12.5e} {:>10.3} {:>12} {:>9} {:>12.5e}  {}{}",
                b.name,
                b.estimate,
                100.0 * b.relative_std,
                b.truth.map_or("-".into(), |t| format!("{t:.5e}")),
                b.rel_error
                    .map_or("-".into(), |e| format!("{:.3}", 100.0 * e)),
                b.nominal,
                b.expression,
                if b.well_conditioned {
                    ""
                } else {
                    "  (poorly conditioned)"
                }
            );
        }
        for f in &self.friction {
            let _ = writeln!(
                o,
                "friction of input {}: Coulomb {:.4} +- {:.4} (plant a0 + a1 {}), viscous {:.4} +- {:.4} (plant {})",
                f.input,
                f.coulomb,
                f.coulomb_std,
                f.true_breakaway.map_or("-".into(), |v| format!("{v}")),
                f.viscous,
                f.viscous_std,
                f.true_viscous.map_or("-".into(), |v| format!("{v}")),
            );
        }
        for c in &self.physical_consistency {
            let ok = c.mass_positive && c.positive_definite && c.triangle_inequality;
            let _ = writeln!(
                o,
                "link {}: m = {:.4} kg, principal moments {} kg m^2: {}",
                c.link,
                c.mass,
                fmt_list(&c.principal_moments),
                if ok {
                    "consistent".to_string()
                } else {
                    format!(
                        "NOT consistent (m > 0: {}, positive definite: {}, triangle inequality: {})",
                        c.mass_positive, c.positive_definite, c.triangle_inequality
                    )
                }
            );
        }
        o
    }

    /// The parameter file (`robot:`, `params:`) a scenario's `nominal_params_file` accepts.
    pub fn params_yaml(&self) -> String {
        let header = format!(
            "Fitted by `identify --robot {}` from {}: condition number {:.3e}, validation torque RMS \
             {:.3} %.\nThe base parameters are the fit's; every other direction of the standard \
             parameters keeps the nominal value.",
            self.robot,
            self.log,
            self.condition_number,
            100.0 * self.prediction_rms_rel
        );
        super::super::output::params_yaml(&self.robot, &header, &self.params)
    }
}

fn fmt_list(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.3e}"))
        .collect::<Vec<_>>()
        .join(", ")
}
