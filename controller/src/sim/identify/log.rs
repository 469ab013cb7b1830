//! Reading an identification log (`identification_<run>.csv`, [`crate::sim::output::identification_csv`])
//! and the plant's truth beside it (`plant_params.yaml`, `plant_friction.yaml`).
//!
//! Columns are found by name, so a robot's own logger may order them freely and omit the truth; a
//! missing column, a field that is not a number, a row of the wrong length or a time step that is not
//! uniform is an error naming the file, the line and the column.

use super::super::error::Error;
use super::super::models::NominalParamsFile;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The plant's truth, when the log is a simulation's.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Truth {
    /// q (NQ), nu (NV), nudot (NV) per sample.
    pub q: Vec<Vec<f64>>,
    /// True nu per sample.
    pub nu: Vec<Vec<f64>>,
    /// Mean true nudot over the control period from each sample.
    pub nudot: Vec<Vec<f64>>,
}

/// An identification log in memory, one entry per sample.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct IdentLog {
    /// The file it was read from (for errors).
    pub path: PathBuf,
    /// Sample times, s (uniform).
    pub t: Vec<f64>,
    /// Measured q (NQ) per sample.
    pub q: Vec<Vec<f64>>,
    /// Measured wheel angles (right, left), rad.
    pub wheel_angles: Vec<[f64; 2]>,
    /// Applied joint torques (NU) per sample.
    pub tau: Vec<Vec<f64>>,
    /// The truth, when every truth column is present.
    pub truth: Option<Truth>,
}

fn log_error(path: &Path, line: usize, column: usize, problem: String) -> Error {
    Error::Log {
        path: path.to_path_buf(),
        line,
        column,
        problem,
    }
}

impl IdentLog {
    /// Reads `path`; `nq` and `nu` are the robot's dimensions (NV = NU).
    pub fn load(path: &Path, nq: usize, nu: usize) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        Self::parse(&text, path, nq, nu)
    }

    /// Parses log text; `path` names it in errors.
    pub fn parse(text: &str, path: &Path, nq: usize, nu: usize) -> Result<Self, Error> {
        let mut lines = text.lines().enumerate();
        let Some((_, header)) = lines.next() else {
            return Err(log_error(path, 1, 1, "the log is empty".into()));
        };
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let index: BTreeMap<&str, usize> = names.iter().enumerate().map(|(i, n)| (*n, i)).collect();
        let find = |name: String| -> Result<usize, Error> {
            index.get(name.as_str()).copied().ok_or_else(|| {
                log_error(
                    path,
                    1,
                    names.len() + 1,
                    format!(
                        "the header has no column '{name}' (a robot with NQ = {nq}, NU = {nu})"
                    ),
                )
            })
        };
        let group = |prefix: &str, n: usize| -> Result<Vec<usize>, Error> {
            (0..n).map(|i| find(format!("{prefix}{i}"))).collect()
        };
        let t_col = find("t".into())?;
        let q_cols = group("q_meas", nq)?;
        let phi_cols = [find("phi_r_meas".into())?, find("phi_l_meas".into())?];
        let tau_cols = group("tau", nu)?;
        let truth_cols = match (
            group("q_true", nq),
            group("nu_true", nu),
            group("nudot_true", nu),
        ) {
            (Ok(a), Ok(b), Ok(c)) => Some((a, b, c)),
            _ => None,
        };
        // A q_meas column beyond NQ means the log is of a bigger robot.
        if index.contains_key(format!("q_meas{nq}").as_str()) {
            return Err(log_error(
                path,
                1,
                1,
                format!(
                    "the log has more than NQ = {nq} coordinates (q_meas{nq}): another robot's log?"
                ),
            ));
        }
        let mut log = IdentLog {
            path: path.to_path_buf(),
            truth: truth_cols.as_ref().map(|_| Truth::default()),
            ..IdentLog::default()
        };
        for (i, line) in lines {
            let lineno = i + 1;
            if line.trim().is_empty() {
                continue;
            }
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != names.len() {
                return Err(log_error(
                    path,
                    lineno,
                    fields.len().min(names.len()) + 1,
                    format!("{} fields, the header has {}", fields.len(), names.len()),
                ));
            }
            let num = |c: usize| -> Result<f64, Error> {
                let f = fields[c].trim();
                match f.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(log_error(
                        path,
                        lineno,
                        c + 1,
                        format!("column '{}': '{f}' is not a finite number", names[c]),
                    )),
                }
            };
            let nums = |cols: &[usize]| cols.iter().map(|c| num(*c)).collect::<Result<Vec<_>, _>>();
            log.t.push(num(t_col)?);
            log.q.push(nums(&q_cols)?);
            log.wheel_angles
                .push([num(phi_cols[0])?, num(phi_cols[1])?]);
            log.tau.push(nums(&tau_cols)?);
            if let (Some(tr), Some((a, b, c))) = (log.truth.as_mut(), truth_cols.as_ref()) {
                tr.q.push(nums(a)?);
                tr.nu.push(nums(b)?);
                tr.nudot.push(nums(c)?);
            }
        }
        if log.t.len() < 3 {
            return Err(log_error(
                path,
                log.t.len() + 1,
                1,
                format!("{} samples: too few to identify anything", log.t.len()),
            ));
        }
        // Every step must be the first one: the filter and the differences assume a uniform rate.
        let dt = log.t[1] - log.t[0];
        if dt.is_nan() || dt <= 0.0 {
            return Err(log_error(
                path,
                3,
                t_col + 1,
                "time does not increase".into(),
            ));
        }
        for (k, w) in log.t.windows(2).enumerate() {
            if ((w[1] - w[0]) - dt).abs() > 1e-6 * dt {
                return Err(log_error(
                    path,
                    k + 3,
                    t_col + 1,
                    format!(
                        "time step {} s differs from the log's first step {dt} s: the filter needs \
                         uniform samples",
                        w[1] - w[0]
                    ),
                ));
            }
        }
        Ok(log)
    }

    /// The sample period: the mean step over the log, s.
    pub fn dt(&self) -> f64 {
        match (self.t.first(), self.t.last()) {
            (Some(a), Some(b)) if self.t.len() > 1 => (b - a) / (self.t.len() - 1) as f64,
            _ => 0.0,
        }
    }
}

/// The friction law's coefficients (`plant_friction.yaml`).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FrictionTruth {
    /// Coulomb level a0.
    pub a0: f64,
    /// Exponential amplitude a1.
    pub a1: f64,
    /// Exponential decay a2.
    pub a2: f64,
    /// Viscous coefficient.
    pub viscous: f64,
}

/// The truth written beside a simulated log: the plant's parameters and, with friction, its law.
#[derive(Clone, Debug, PartialEq)]
pub struct PlantTruth {
    /// `plant_params.yaml`.
    pub params: NominalParamsFile,
    /// `plant_friction.yaml`, when present.
    pub friction: Option<FrictionTruth>,
}

/// Reads `plant_params.yaml` (and `plant_friction.yaml` when present) from the log's folder; None
/// when there is no `plant_params.yaml` (a robot's own log).
pub fn plant_truth(log: &Path) -> Result<Option<PlantTruth>, Error> {
    let dir = log.parent().unwrap_or(Path::new("."));
    let params = dir.join("plant_params.yaml");
    if !params.is_file() {
        return Ok(None);
    }
    let params = NominalParamsFile::load(&params)?;
    let fpath = dir.join("plant_friction.yaml");
    let friction = if fpath.is_file() {
        let text = std::fs::read_to_string(&fpath).map_err(|e| Error::Io {
            path: fpath.clone(),
            reason: e.to_string(),
        })?;
        Some(yaml_serde::from_str(&text).map_err(|e| Error::Scenario {
            path: fpath.clone(),
            element: "yaml".into(),
            problem: e.to_string(),
        })?)
    } else {
        None
    };
    Ok(Some(PlantTruth { params, friction }))
}
