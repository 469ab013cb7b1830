//! Results on disk (`log.csv`, `metrics.json`) and the terminal summary table.
//!
//! Both files are byte-for-byte reproducible: values are printed with Rust's shortest round-trip float
//! formatting, columns and keys are in a fixed order, and nothing depends on the wall clock.

use super::error::Error;
use super::fault_metrics::FaultReport;
use super::metrics::Metrics;
use super::run::{Row, RunResult};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// The CSV header for NA arm joints.
pub fn csv_header(na: usize) -> String {
    let mut h = String::from(
        "controller,t,x_ref,y_ref,theta_ref,x,y,theta,x_est,y_est,theta_est,e_position,e_heading,e_c_v,e_c_omega",
    );
    for j in 0..na {
        let _ = write!(h, ",q{j}_ref,q{j},r{j}");
    }
    h.push_str(",tau_wheel_r,tau_wheel_l");
    for j in 0..na {
        let _ = write!(h, ",tau_arm{j}");
    }
    h.push_str(",friction_v,friction_omega");
    for j in 0..na {
        let _ = write!(h, ",friction_arm{j}");
    }
    h.push_str(",nn_v,nn_omega");
    for j in 0..na {
        let _ = write!(h, ",nn_arm{j}");
    }
    h.push_str(",w1_norm,w2_norm,v4,e_norm,e_bound,fault\n");
    h
}

fn push_row(out: &mut String, controller: &str, r: &Row) {
    let mut v: Vec<f64> = vec![r.t];
    v.extend(r.reference);
    v.extend(r.pose);
    v.extend(r.estimate);
    v.extend(r.errors);
    v.extend(r.e_c);
    for j in 0..r.arm.len() {
        v.extend([r.arm_reference[j], r.arm[j], r.r[j]]);
    }
    v.extend(&r.torque);
    v.extend(&r.friction);
    v.extend(&r.nn);
    v.extend(r.weight_norms);
    v.extend(r.lyapunov);
    out.push_str(controller);
    for x in v {
        let _ = write!(out, ",{x}");
    }
    let _ = writeln!(out, ",{}", r.fault);
}

/// The whole CSV log of a scenario: one block of rows per controller run.
pub fn csv(runs: &[RunResult]) -> String {
    let na = runs
        .first()
        .and_then(|r| r.rows.first())
        .map_or(0, |r| r.arm.len());
    let mut out = csv_header(na);
    for run in runs {
        for row in &run.rows {
            push_row(&mut out, &run.metrics.controller, row);
        }
    }
    out
}

/// `metrics.json`: the scenario's name and description and one metrics object per run.
#[derive(Debug, Serialize)]
pub struct MetricsFile<'a> {
    /// Scenario name (file stem), or the robot's name for its default scenario.
    pub scenario: &'a str,
    /// Generated robot module the scenario ran on.
    pub robot: &'a str,
    /// Scenario description.
    pub description: &'a str,
    /// Simulated time, s.
    pub duration: f64,
    /// Plant and controller rates, Hz.
    pub plant_rate: f64,
    /// Controller rate, Hz.
    pub controller_rate: f64,
    /// Per controller run.
    pub runs: Vec<RunMetrics<'a>>,
}

/// One run's entry of `metrics.json`: the tracking metrics, then the fault metrics.
#[derive(Debug, Serialize)]
pub struct RunMetrics<'a> {
    /// Tracking metrics.
    #[serde(flatten)]
    pub metrics: &'a Metrics,
    /// Per-fault metrics and command checks.
    #[serde(flatten)]
    pub faults: &'a FaultReport,
}

impl<'a> From<&'a RunResult> for RunMetrics<'a> {
    fn from(r: &'a RunResult) -> Self {
        Self {
            metrics: &r.metrics,
            faults: &r.faults,
        }
    }
}

/// Writes `text` to `path`, creating parent directories.
pub fn write(path: &Path, text: &str) -> Result<(), Error> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| Error::Io {
            path: dir.to_path_buf(),
            reason: e.to_string(),
        })?;
    }
    std::fs::write(path, text).map_err(|e| Error::Io {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })
}

/// The metrics JSON text (pretty, stable key order).
pub fn metrics_json(file: &MetricsFile<'_>) -> String {
    let mut s =
        serde_json::to_string_pretty(file).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    s.push('\n');
    s
}

/// The summary table's header line.
pub fn table_header() -> String {
    format!(
        "{:<28} {:<20} {:>11} {:>11} {:>11} {:>10} {:>9} {:>9} {:>8}",
        "scenario",
        "controller",
        "rms pos 2h",
        "rms hdg 2h",
        "rms arm 2h",
        "max pos",
        "peak tau",
        "||W1||",
        "wall"
    )
}

/// One line of the summary table (units: m, rad, rad, m, N m, -, ms).
pub fn table_line(scenario: &str, m: &Metrics, wall_ms: f64) -> String {
    format!(
        "{:<28} {:<20} {:>11.3e} {:>11.3e} {:>11.3e} {:>10.3} {:>9.3} {:>9.3} {:>6.0}ms",
        scenario,
        m.controller,
        m.rms_position_second_half,
        m.rms_heading_second_half,
        m.rms_arm_second_half,
        m.max_position_error,
        m.peak_wheel_torque,
        m.final_weight_norm_vehicle,
        wall_ms
    )
}
