//! Fusing an absolute pose fix (localisation, motion capture, a beacon) into the odometry estimate.
//!
//! Wheel odometry alone cannot see a wheel that slips or a counter that froze: the pose error they leave
//! is unobservable from the encoders and stays. A robot with an absolute pose source fuses it at a low
//! rate with a complementary filter, here with the source's latency compensated and its outliers
//! rejected. No heap, fixed storage, no panics.
//!
//! **Latency.** A fix measured at time t_m arrives later. The estimator keeps the odometry poses of the
//! last [`HISTORY`] recorded instants ([`PoseHistory::record`], one every `stride` samples so that the
//! history spans `estimator.pose_fix_max_latency`). The fix is compared with the estimate p_m at t_m,
//! linearly interpolated between the two recorded poses around it; a fix older than the history is
//! dropped (`TooOld`).
//!
//! **Update.** With the innovation d = (z_x - x_m, z_y - y_m, wrap(z_theta - theta_m)), the estimate at
//! t_m becomes p_m' = p_m + (k d_x, k d_y, k_theta d_theta) (k = `estimator.pose_fix_gain`,
//! k_theta = `estimator.pose_fix_heading_gain`). Everything the odometry integrated since t_m is
//! carried along rigidly: every later pose p (the current estimate and the history from t_m on) becomes
//! p' = p_m' + R(k_theta d_theta) (p - p_m), theta' = theta + k_theta d_theta. A fix every T s with gain
//! k removes a constant error with a time constant of about T / k.
//!
//! **Outliers.** A fix whose position innovation exceeds `estimator.pose_fix_gate` (m) or whose heading
//! innovation exceeds `estimator.pose_fix_heading_gate` (rad) is an outlier and is not fused. When
//! `estimator.pose_fix_confirm` outliers in a row agree with each other (each within the gates of the
//! previous one), it is the estimate that is off (a slip, a frozen counter): the filter then fuses every
//! fix again, with the same gains, until an innovation is back within the gates. An isolated wild fix
//! does not agree with the next one and is dropped.

use crate::config::EstimatorConfig;
use crate::kinematics::wrap_angle as wrap;
use nalgebra::RealField;

/// Number of poses the history keeps.
pub const HISTORY: usize = 16;

/// One absolute measurement of the axle midpoint's pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseFix<T> {
    /// When the pose was measured, s, on the clock of the sensor samples' time stamps.
    pub time: T,
    /// Measured (x, y, theta) of the axle midpoint, m, m, rad.
    pub pose: [T; 3],
}

/// What the estimator did with a fix.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FixOutcome {
    /// Fused into the estimate.
    Fused,
    /// Rejected as an outlier (beyond the gates, not confirmed).
    Outlier,
    /// Measured before the oldest recorded pose, or before any pose was recorded: dropped.
    TooOld,
    /// A time or pose component is not finite: dropped.
    NotFinite,
}

/// Counts of what the estimator did with the fixes it was given.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FixCounts {
    /// Fused fixes.
    pub fused: u32,
    /// Outliers.
    pub outliers: u32,
    /// Fixes too old for the history.
    pub too_old: u32,
    /// Non-finite fixes.
    pub not_finite: u32,
}

/// The recorded odometry poses and the outlier state of the fusion.
#[derive(Clone, Copy, Debug)]
pub struct PoseHistory<T> {
    /// (time, pose), a ring; `newest` is the index of the latest entry.
    entries: [(T, [T; 3]); HISTORY],
    len: usize,
    newest: usize,
    /// Samples recorded into the newest entry since it was opened, and the samples per entry.
    filled: u32,
    stride: u32,
    /// Consecutive outliers, the last outlier's innovation, and whether the fixes are being fused
    /// again after a confirmed run of outliers.
    outliers: u32,
    last_outlier: [T; 3],
    relocalising: bool,
    counts: FixCounts,
}

impl<T: RealField + Copy> PoseHistory<T> {
    /// An empty history that opens an entry every `stride` recorded samples (at least 1).
    pub fn new(stride: u32) -> Self {
        Self {
            entries: [(T::zero(), [T::zero(); 3]); HISTORY],
            len: 0,
            newest: 0,
            filled: 0,
            stride: stride.max(1),
            outliers: 0,
            last_outlier: [T::zero(); 3],
            relocalising: false,
            counts: FixCounts::default(),
        }
    }

    /// The stride that makes the history span `max_latency` s at control period `period`:
    /// ceil(max_latency / ((HISTORY - 2) period)), at least 1.
    pub fn stride_for(max_latency: T, period: T) -> u32 {
        let n: f64 = nalgebra::try_convert(
            (max_latency / (crate::lit::<T>((HISTORY - 2) as f64) * period)).ceil(),
        )
        .unwrap_or(1.0);
        n.clamp(1.0, 1e6) as u32
    }

    /// What happened to the fixes so far.
    pub fn counts(&self) -> FixCounts {
        self.counts
    }

    /// Records the estimate `pose` of the sample stamped `time`. The newest entry always holds the
    /// latest sample; a new entry is opened every `stride` samples. A time stamp that is not finite, or
    /// does not advance, is not recorded; one that goes backwards (a re-based clock) clears the
    /// history, since fixes stamped on the old clock can no longer be placed.
    pub fn record(&mut self, time: T, pose: [T; 3]) {
        if !time.is_finite() || !pose.iter().all(|x| x.is_finite()) {
            return;
        }
        if self.len > 0 {
            let latest = self.entries.get(self.newest).map_or(time, |e| e.0);
            if time < latest {
                self.len = 0;
                self.filled = 0;
            } else if time == latest {
                return;
            }
        }
        if self.len == 0 || self.filled >= self.stride {
            if self.len > 0 {
                self.newest = (self.newest + 1) % HISTORY;
            }
            self.len = (self.len + 1).min(HISTORY);
            self.filled = 0;
        }
        if let Some(e) = self.entries.get_mut(self.newest) {
            *e = (time, pose);
        }
        self.filled += 1;
    }

    /// Entry k, counted from the oldest (k < len).
    fn entry(&self, k: usize) -> Option<(T, [T; 3])> {
        let oldest = (self.newest + HISTORY + 1 - self.len) % HISTORY;
        self.entries.get((oldest + k) % HISTORY).copied()
    }

    /// The estimate at time t, interpolated linearly between the recorded poses around it; the
    /// newest pose for t at or after it; None before the oldest.
    fn at(&self, t: T) -> Option<[T; 3]> {
        let newest = self.entry(self.len.checked_sub(1)?)?;
        if t >= newest.0 {
            return Some(newest.1);
        }
        for k in (0..self.len.saturating_sub(1)).rev() {
            let (ta, pa) = self.entry(k)?;
            if t >= ta {
                let (tb, pb) = self.entry(k + 1)?;
                let a = (t - ta) / (tb - ta);
                return Some(core::array::from_fn(|i| {
                    let (x, y) = (pa.get(i).copied(), pb.get(i).copied());
                    x.zip(y).map_or(T::zero(), |(x, y)| x + a * (y - x))
                }));
            }
        }
        None
    }

    /// Fuses `fix` into the estimate `pose` (the current odometry pose) and the history (see the module
    /// documentation).
    pub fn fuse(
        &mut self,
        fix: &PoseFix<T>,
        pose: &mut [T; 3],
        cfg: &EstimatorConfig<T>,
    ) -> FixOutcome {
        let outcome = self.fuse_inner(fix, pose, cfg);
        let c = &mut self.counts;
        let n = match outcome {
            FixOutcome::Fused => &mut c.fused,
            FixOutcome::Outlier => &mut c.outliers,
            FixOutcome::TooOld => &mut c.too_old,
            FixOutcome::NotFinite => &mut c.not_finite,
        };
        *n = n.saturating_add(1);
        outcome
    }

    fn fuse_inner(
        &mut self,
        fix: &PoseFix<T>,
        pose: &mut [T; 3],
        cfg: &EstimatorConfig<T>,
    ) -> FixOutcome {
        if !fix.time.is_finite() || !fix.pose.iter().all(|x| x.is_finite()) {
            return FixOutcome::NotFinite;
        }
        let Some(past) = self.at(fix.time) else {
            return FixOutcome::TooOld;
        };
        let [px, py, pt] = past;
        let [zx, zy, zt] = fix.pose;
        let d = [zx - px, zy - py, wrap(zt - pt)];
        let [dx, dy, dt] = d;
        let within = |a: [T; 3], b: [T; 3]| {
            let [ax, ay, at] = a;
            let [bx, by, bt] = b;
            (ax - bx).hypot(ay - by) <= cfg.pose_fix_gate
                && (at - bt).abs() <= cfg.pose_fix_heading_gate
        };
        if within(d, [T::zero(); 3]) {
            self.outliers = 0;
            self.relocalising = false;
        } else if !self.relocalising {
            let agrees = self.outliers > 0 && within(d, self.last_outlier);
            self.outliers = if agrees { self.outliers + 1 } else { 1 };
            self.last_outlier = d;
            if self.outliers < cfg.pose_fix_confirm {
                return FixOutcome::Outlier;
            }
            self.relocalising = true;
        }
        // p_m' = p_m + K d, and every pose integrated after t_m moved rigidly with it.
        let k = cfg.pose_fix_gain;
        let rot = cfg.pose_fix_heading_gain * dt;
        let (s, c) = crate::sin_cos(rot);
        let (cx, cy) = (px + k * dx, py + k * dy);
        let carry = |p: &mut [T; 3]| {
            let [x, y, th] = *p;
            let (rx, ry) = (x - px, y - py);
            *p = [cx + c * rx - s * ry, cy + s * rx + c * ry, th + rot];
        };
        carry(pose);
        for i in 0..self.len {
            let idx = (self.newest + HISTORY + 1 - self.len + i) % HISTORY;
            if let Some(e) = self.entries.get_mut(idx)
                && e.0 >= fix.time
            {
                carry(&mut e.1);
            }
        }
        FixOutcome::Fused
    }
}
