//! Per-fault metrics of a run (the `faults` list of metrics.json) and the run's command checks, computed
//! from a compact record of every control step.
//!
//! For a fault covering control steps [s, e) and followed by the next fault at step n (or the end of
//! the run), all measured on the plant's true state:
//! - `detected_after_periods`: periods from s to the first step in [s, min(e + R + 2, n)) whose fault
//!   code is not `None` (R = the controller's recovery samples), null if there is none;
//! - `safe_steps`: steps in [s, n) on which the controller wrote its safe command;
//! - pre-fault level: the largest position error over the law's steps in the second before s, at least
//!   1e-3 wheel radii (so that a perfect simulation does not ask for an error of zero);
//! - `recovery_s`: time from e to the first step k in [e, n) from which the return lasts: on every
//!   step of [k, min(k + 1 s, n)) the law ran with the position error within twice the pre-fault
//!   level (held for a second, or up to the next fault or the end of the run when that comes first);
//!   null if there is no such step. An error that only passes through the band on its way elsewhere
//!   (the odometry error of a long freeze, growing through zero) is not a recovery;
//! - `peak_position_error`: the largest position error over [s, recovery step] (or [s, n));
//! - `max_command_jump`: the largest change of one command between consecutive controller outputs over
//!   [e, min(e + 2 s, n)), relative to its limit (duty limit, effort limit): 1 is a full-range jump;
//! - `weight_norm_before` / `weight_norm_after`: sqrt(||W1||^2 + ||W2||^2) at step s - 1 and n - 1.

use super::faults::Fault;
use crate::config::Limits;
use crate::hardware::Commands;
use serde::Serialize;

/// Fault code recorded for a period the controller missed (an overrun).
pub const SKIPPED: u8 = u8::MAX;

/// What the metrics need of one control step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepRecord {
    /// Time, s (true).
    pub t: f64,
    /// True position error, m.
    pub position_error: f64,
    /// The controller's fault code, or [`SKIPPED`].
    pub code: u8,
    /// Largest relative change of a command since the previous controller output.
    pub jump: f64,
    /// sqrt(||W1||^2 + ||W2||^2).
    pub weights: f64,
}

/// The metrics of one injected fault.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FaultMetrics {
    /// Fault kind.
    pub kind: String,
    /// Start, s.
    pub at: f64,
    /// Length, s.
    pub duration: f64,
    /// Periods from the start to the first faulted step (null: not observed).
    pub detected_after_periods: Option<u64>,
    /// The fault code of that step (null: not observed).
    pub detected_as: Option<String>,
    /// Steps with the safe command.
    pub safe_steps: u64,
    /// Time from the end of the fault until the position error is back within 2x its pre-fault level
    /// and stays there for a second (or up to the next fault or the end of the run), s.
    pub recovery_s: Option<f64>,
    /// The pre-fault level of the position error, m.
    pub pre_fault_position_error: f64,
    /// Largest position error from the start to the recovery, m.
    pub peak_position_error: f64,
    /// Largest relative command jump after the fault ends.
    pub max_command_jump: f64,
    /// Network weight norm before the fault.
    pub weight_norm_before: f64,
    /// Network weight norm at the end of the fault's window.
    pub weight_norm_after: f64,
}

/// The fault part of a run's metrics.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct FaultReport {
    /// One entry per injected fault, in time order.
    pub faults: Vec<FaultMetrics>,
    /// Controller outputs with a non-finite command (must be 0).
    pub non_finite_commands: u64,
    /// Controller outputs with a command beyond its limit (must be 0).
    pub out_of_limit_commands: u64,
    /// What the controller did with the absolute pose fixes, when the scenario has a pose sensor.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pose_fixes: Option<PoseFixReport>,
}

/// The pose fixes of a run: how many the sensor delivered and what the controller did with them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PoseFixReport {
    /// Fixes delivered to the controller.
    pub delivered: u64,
    /// Fused into the estimate.
    pub fused: u64,
    /// Rejected as outliers.
    pub outliers: u64,
    /// Dropped: older than the controller's pose history, or not finite.
    pub dropped: u64,
}

impl FaultReport {
    /// Counts a controller output that is not finite or beyond a limit (|duty| <= limits.duty,
    /// |effort_j| <= limits.arm_effort_j, compared exactly: the controller clamps exactly).
    pub fn count<const NA: usize>(&mut self, c: &Commands<f64, NA>, lim: &Limits<f64, NA>) {
        if !c
            .wheel_duty
            .iter()
            .chain(c.arm_effort.iter())
            .all(|x| x.is_finite())
        {
            self.non_finite_commands += 1;
        }
        let over = c.wheel_duty.iter().any(|d| d.abs() > lim.duty)
            || c.arm_effort
                .iter()
                .zip(lim.arm_effort.iter())
                .any(|(e, l)| e.abs() > *l);
        if over {
            self.out_of_limit_commands += 1;
        }
    }
}

/// The largest change of one command between two controller outputs, relative to its limit.
pub fn command_jump<const NA: usize>(
    before: &Commands<f64, NA>,
    now: &Commands<f64, NA>,
    lim: &Limits<f64, NA>,
) -> f64 {
    let rel = |a: f64, b: f64, l: f64| {
        if l.is_finite() && l > 0.0 {
            (a - b).abs() / l
        } else {
            0.0
        }
    };
    let wheels = before
        .wheel_duty
        .iter()
        .zip(now.wheel_duty.iter())
        .map(|(a, b)| rel(*a, *b, lim.duty));
    let arm = before
        .arm_effort
        .iter()
        .zip(now.arm_effort.iter())
        .zip(lim.arm_effort.iter())
        .map(|((a, b), l)| rel(*a, *b, *l));
    wheels.chain(arm).fold(0.0, f64::max)
}

/// The per-fault metrics of `faults` with windows `windows` over the step record `steps` (one per control
/// step), at control period `period`, for a robot of wheel radius `radius` and a controller that needs
/// `recovery_samples` sane samples; `code_name` names a fault code.
pub fn compute(
    faults: &[Fault],
    windows: &[(u64, u64)],
    steps: &[StepRecord],
    period: f64,
    radius: f64,
    recovery_samples: u32,
    code_name: &dyn Fn(u8) -> String,
) -> Vec<FaultMetrics> {
    let n_steps = steps.len() as u64;
    let get = |k: u64| steps.get(k as usize);
    let floor = 1e-3 * radius;
    let second = (1.0 / period).round() as u64;
    faults
        .iter()
        .zip(windows)
        .enumerate()
        .map(|(i, (f, &(s, e)))| {
            let next = windows
                .iter()
                .skip(i + 1)
                .map(|w| w.0)
                .find(|&w| w > s)
                .unwrap_or(n_steps)
                .min(n_steps);
            let e = e.min(next);
            let detect_end = (e + u64::from(recovery_samples) + 2).min(next);
            let detected =
                (s..detect_end).find(|&k| get(k).is_some_and(|r| r.code != 0 && r.code != SKIPPED));
            let safe_steps = (s..next)
                .filter(|&k| get(k).is_some_and(|r| r.code != 0 && r.code != SKIPPED))
                .count() as u64;
            let level = (s.saturating_sub(second)..s)
                .filter_map(get)
                .filter(|r| r.code == 0)
                .map(|r| r.position_error)
                .fold(floor, f64::max);
            let t_end = get(e).map_or(f.at + f.duration, |r| r.t);
            let recovered = lasting_return(e, next, second, |k| {
                get(k).is_some_and(|r| r.code == 0 && r.position_error <= 2.0 * level)
            });
            let peak_end = recovered.map_or(next, |k| k + 1);
            let peak = (s..peak_end)
                .filter_map(get)
                .map(|r| r.position_error)
                .fold(0.0, f64::max);
            let jump = (e..(e + 2 * second).min(next))
                .filter_map(get)
                .map(|r| r.jump)
                .fold(0.0, f64::max);
            let weights = |k: u64| get(k).map_or(0.0, |r| r.weights);
            FaultMetrics {
                kind: f.name.clone(),
                at: f.at,
                duration: f.duration,
                detected_after_periods: detected.map(|k| k - s),
                detected_as: detected.and_then(get).map(|r| code_name(r.code)),
                safe_steps,
                recovery_s: recovered.and_then(get).map(|r| r.t - t_end),
                pre_fault_position_error: level,
                peak_position_error: peak,
                max_command_jump: jump,
                weight_norm_before: weights(s.saturating_sub(1)),
                weight_norm_after: weights(next.saturating_sub(1)),
            }
        })
        .collect()
}

/// The first step k in [from, to) with `good` on every step of [k, min(k + hold, to)), if any: the
/// start of the first run of good steps that lasts `hold` steps or reaches `to`. One pass: a bad step
/// restarts the run after it.
fn lasting_return(from: u64, to: u64, hold: u64, good: impl Fn(u64) -> bool) -> Option<u64> {
    let mut start = None;
    for k in from..to {
        if !good(k) {
            start = None;
            continue;
        }
        let s = *start.get_or_insert(k);
        if k + 1 - s >= hold.max(1) {
            return Some(s);
        }
    }
    start
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(errors: &[f64], period: f64) -> Vec<StepRecord> {
        errors
            .iter()
            .enumerate()
            .map(|(k, &e)| StepRecord {
                t: k as f64 * period,
                position_error: e,
                code: 0,
                jump: 0.0,
                weights: 0.0,
            })
            .collect()
    }

    fn fault(at: f64, duration: f64) -> Fault {
        Fault {
            name: "encoder_frozen".into(),
            kind: super::super::faults::FaultKind::EncoderFrozen { wheel: 0 },
            at,
            duration,
            entry: 0,
        }
    }

    #[test]
    fn a_lasting_return_is_the_start_of_the_first_good_run_that_holds() {
        let good = |k: u64| !(3..5).contains(&k) && k != 9;
        // Steps 0-2 good (3 < hold 4), 3-4 bad, 5-8 good: the run from 5 holds for 4 steps.
        assert_eq!(lasting_return(0, 20, 4, good), Some(5));
        // A run cut by the end of the window counts: 10-11 are good up to the end.
        assert_eq!(lasting_return(9, 12, 4, good), Some(10));
        assert_eq!(lasting_return(3, 5, 4, good), None);
        assert_eq!(lasting_return(7, 7, 4, good), None);
        // hold 0 means the first good step.
        assert_eq!(lasting_return(3, 20, 0, good), Some(5));
    }

    #[test]
    fn an_error_passing_through_the_band_is_not_a_recovery() {
        // 10 Hz: one second is 10 steps. Pre-fault error 0.01 m for a second, a fault over steps
        // 10-14, then an error that falls through the band (step 16) and grows to the end.
        let period = 0.1;
        let mut e = vec![0.01; 10];
        e.extend([0.5, 0.4, 0.3, 0.2, 0.1, 0.05, 0.015, 0.05, 0.1, 0.2]);
        e.extend((0..20).map(|k| 0.2 + 0.1 * f64::from(k)));
        let steps = record(&e, period);
        let windows = [(10, 15)];
        let m = compute(
            &[fault(1.0, 0.5)],
            &windows,
            &steps,
            period,
            1.0,
            3,
            &|_| "x".into(),
        );
        // The first-crossing rule gave 0.1 s here (step 16).
        assert_eq!(m[0].recovery_s, None, "{m:?}");
        assert!((m[0].peak_position_error - e.iter().copied().fold(0.0, f64::max)).abs() < 1e-12);
        // The same error staying in the band from step 16 on recovers there.
        let mut settled = e.clone();
        for x in settled.iter_mut().skip(16) {
            *x = 0.012;
        }
        let m = compute(
            &[fault(1.0, 0.5)],
            &windows,
            &record(&settled, period),
            period,
            1.0,
            3,
            &|_| "x".into(),
        );
        let r = m[0].recovery_s.expect("recovers");
        assert!((r - 0.1).abs() < 1e-9, "{r}");
        assert!((m[0].peak_position_error - 0.5).abs() < 1e-12);
    }
}
