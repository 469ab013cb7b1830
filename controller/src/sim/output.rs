//! Results on disk (`log.csv`, `metrics.json`) and the terminal summary table.
//!
//! Both files are byte-for-byte reproducible: values are printed with Rust's shortest round-trip float
//! formatting, columns and keys are in a fixed order, and nothing depends on the wall clock.

use super::error::Error;
use super::fault_metrics::FaultReport;
use super::metrics::Metrics;
use super::run::{IdentLog, Row, RunResult};
use super::scenario::Scenario;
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
    for ((qd, q), e) in r.arm_reference().iter().zip(r.arm()).zip(r.r()) {
        v.extend([*qd, *q, *e]);
    }
    v.extend(r.torque());
    v.extend(r.friction());
    v.extend(r.nn());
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
        .map_or(0, |r| r.arm().len());
    let mut out = csv_header(na);
    for run in runs {
        for row in &run.rows {
            push_row(&mut out, &run.metrics.controller, row);
        }
    }
    out
}

/// The identification log's header for NQ coordinates and NU inputs (NV = NU): time, the measured
/// q, the encoder angles, the controller's velocity estimates, the applied torques, then the truth.
pub fn identification_header(nq: usize, nu: usize) -> String {
    let mut h = String::from("t");
    let mut group = |prefix: &str, n: usize| {
        for i in 0..n {
            let _ = write!(h, ",{prefix}{i}");
        }
    };
    group("q_meas", nq);
    h.push_str(",phi_r_meas,phi_l_meas,v_est,omega_est,w_r_est,w_l_est");
    let mut group = |prefix: &str, n: usize| {
        for i in 0..n {
            let _ = write!(h, ",{prefix}{i}");
        }
    };
    group("tau", nu);
    group("q_true", nq);
    group("nu_true", nu);
    group("nudot_true", nu);
    group("friction_true", nu);
    h.push('\n');
    h
}

/// The identification log of one run ([`IdentLog`]: a row per control step, in the header's order).
pub fn identification_csv(log: &IdentLog) -> String {
    let (nq, nu) = log.dims();
    let mut out = identification_header(nq, nu);
    for row in log.rows() {
        if let Some((t, rest)) = row.split_first() {
            let _ = write!(out, "{t}");
            for x in rest {
                let _ = write!(out, ",{x}");
            }
        }
        out.push('\n');
    }
    out
}

/// The plant's true parameters as a parameter file (`robot:`, `params:`) that a scenario's
/// `nominal_params_file` accepts and `identify` reads as the truth.
pub fn params_yaml(robot: &str, header: &str, params: &[(String, f64)]) -> String {
    let mut out = String::new();
    for line in header.lines() {
        let _ = writeln!(out, "# {line}");
    }
    let _ = writeln!(out, "robot: {robot}\nparams:");
    for (name, value) in params {
        let _ = writeln!(out, "  {name}: {value:?}");
    }
    out
}

/// Writes, for a scenario with `identification_log: true`, `identification_<run>.csv` per run,
/// `plant_params.yaml` (the plant's parameters), `nominal_params.yaml` (the controller's) and, with
/// friction, `plant_friction.yaml` (the law's
/// coefficients on every joint) into `dir`, each atomically.
pub fn write_identification(dir: &Path, s: &Scenario, runs: &[RunResult]) -> Result<(), Error> {
    for run in runs {
        let name = format!("identification_{}.csv", run.metrics.controller);
        write_atomic(&dir.join(name), &identification_csv(&run.ident))?;
    }
    if let Some(run) = runs.first() {
        let header = "The simulated plant's true parameters (written by the simulator).";
        write_atomic(
            &dir.join("plant_params.yaml"),
            &params_yaml(&s.robot, header, &run.plant_params),
        )?;
        let header = "The controller's nominal parameters in this run (written by the simulator).";
        write_atomic(
            &dir.join("nominal_params.yaml"),
            &params_yaml(&s.robot, header, &run.nominal_params),
        )?;
    }
    if let Some(f) = &s.friction {
        let text = format!(
            "# The simulated plant's friction law on every joint: (a0 + a1 exp(-a2 |w|)) sgn(w) + viscous w.\n\
             a0: {:?}\na1: {:?}\na2: {:?}\nviscous: {:?}\n",
            f.a0, f.a1, f.a2, f.viscous
        );
        write_atomic(&dir.join("plant_friction.yaml"), &text)?;
    }
    Ok(())
}

/// Writes `text` to `path` atomically: into a temporary file beside it, then renamed over it, so a
/// reader never sees a half-written file and a failed write leaves the old one.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), Error> {
    let io = |p: &Path, e: std::io::Error| Error::Io {
        path: p.to_path_buf(),
        reason: e.to_string(),
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    }
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = std::path::PathBuf::from(tmp);
    std::fs::write(&tmp, text).map_err(|e| io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(path, e)
    })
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
        "{:<28} {:<20} {:>11} {:>11} {:>11} {:>10} {:>9} {:>9} {:>8} {:>9}",
        "scenario",
        "controller",
        "rms pos 2h",
        "rms hdg 2h",
        "rms arm 2h",
        "max pos",
        "peak tau",
        "||W1||",
        "wall",
        "real time"
    )
}

/// One line of the summary table (units: m, rad, rad, m, N m, -, ms; the wall time is the whole
/// scenario's, the same on each of its lines), ending with how many times faster than real time the
/// scenario's `duration_s` seconds were simulated (a dash for a wall time of zero).
pub fn table_line(scenario: &str, m: &Metrics, wall_ms: f64, duration_s: f64) -> String {
    // A run (or its second half) without a sample in normal operation has no RMS and no largest
    // error (NaN in the metrics, null in metrics.json): the table shows a dash.
    let cell = |x: f64, scientific: bool| match (x.is_finite(), scientific) {
        (false, _) => "-".to_string(),
        (true, true) => format!("{x:.3e}"),
        (true, false) => format!("{x:.3}"),
    };
    let speed = 1e3 * duration_s / wall_ms;
    let speed = if speed.is_finite() {
        format!("{speed:.0}x")
    } else {
        "-".to_string()
    };
    format!(
        "{:<28} {:<20} {:>11} {:>11} {:>11} {:>10} {:>9.3} {:>9.3} {:>6.0}ms {:>9}",
        scenario,
        m.controller,
        cell(m.rms_position_second_half, true),
        cell(m.rms_heading_second_half, true),
        cell(m.rms_arm_second_half, true),
        cell(m.max_position_error, false),
        m.peak_wheel_torque,
        m.final_weight_norm_vehicle,
        wall_ms,
        speed
    )
}

#[cfg(test)]
mod tests {
    use super::{Metrics, table_header, table_line};

    /// A run without a normal-operation sample in its second half prints dashes, not NaN, and so does
    /// one without any (its largest error too); a run with them prints the figures as before.
    #[test]
    fn a_second_half_without_samples_prints_dashes() {
        let m = Metrics {
            controller: "nn".into(),
            rms_position_second_half: f64::NAN,
            rms_heading_second_half: f64::NAN,
            rms_arm_second_half: f64::NAN,
            max_position_error: 7.131,
            ..Metrics::default()
        };
        let line = table_line("s", &m, 1.0, 100.0);
        assert!(!line.contains("NaN"), "{line}");
        assert_eq!(
            line.split_whitespace().filter(|w| *w == "-").count(),
            3,
            "{line}"
        );
        assert!(line.contains("      7.131 "), "{line}");
        let none = Metrics {
            max_position_error: f64::NAN,
            ..m.clone()
        };
        let line = table_line("s", &none, 1.0, 100.0);
        assert!(!line.contains("NaN"), "{line}");
        assert_eq!(
            line.split_whitespace().filter(|w| *w == "-").count(),
            4,
            "{line}"
        );
        let m = Metrics {
            rms_position_second_half: 8.281e-4,
            ..m
        };
        let line = table_line("s", &m, 1.0, 100.0);
        assert!(line.contains("    8.281e-4 "), "{line}");
    }

    /// The flat identification log writes each row's parts in the header's column order.
    #[test]
    fn the_identification_csv_keeps_the_column_order() {
        let mut log = super::IdentLog::new(2, 1, 2);
        for k in 0..2 {
            let x = f64::from(k);
            log.push(
                0.5 * x,
                &[1.0 + x, 2.0],
                [3.0, 4.0],
                [5.0, 6.0, 7.0, 8.0],
                &[9.0],
                &[10.0, 11.0],
                &[12.0],
                [13.0].into_iter(),
                &[14.0],
            );
        }
        assert_eq!(log.len(), 2);
        let csv = super::identification_csv(&log);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(
            lines[0],
            "t,q_meas0,q_meas1,phi_r_meas,phi_l_meas,v_est,omega_est,w_r_est,w_l_est,tau0,\
             q_true0,q_true1,nu_true0,nudot_true0,friction_true0"
        );
        assert_eq!(lines[1], "0,1,2,3,4,5,6,7,8,9,10,11,12,13,14");
        assert_eq!(lines[2], "0.5,2,2,3,4,5,6,7,8,9,10,11,12,13,14");
        assert_eq!(lines.len(), 3);
    }

    /// The last column is the scenario's duration over the wall time: 100 s in 102 ms is 980x.
    #[test]
    fn the_last_column_is_the_real_time_factor() {
        let m = Metrics {
            controller: "nn".into(),
            ..Metrics::default()
        };
        let line = table_line("s", &m, 102.0, 100.0);
        assert!(line.ends_with("  102ms      980x"), "{line}");
        assert!(table_line("s", &m, 0.0, 100.0).ends_with(" -"));
        assert_eq!(table_header().len(), line.len(), "{line}");
    }
}
