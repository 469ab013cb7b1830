//! The state estimator: checks each sample, integrates the encoder odometry and filters the vehicle,
//! wheel and arm rates.

use crate::config::Config;
use crate::faults::{self, FaultCode, LastSample};
use crate::hardware::Sensors;
use crate::odometry::{Odometry, WheelGeometry, count_increment};
use nalgebra::RealField;

/// What the controller knows of the robot's motion: the odometry pose, the last accepted sample and the
/// filtered rates.
#[derive(Clone, Debug)]
pub(super) struct Estimator<T, const NA: usize> {
    pub(super) odometry: Odometry<T>,
    last: Option<LastSample<T, NA>>,
    /// Filtered (v, omega), m/s and rad/s.
    pub(super) velocity: [T; 2],
    /// Filtered wheel joint rates, rad/s.
    pub(super) wheel_speed: [T; 2],
    /// Filtered arm joint rates, rad/s or m/s.
    pub(super) arm_rate: [T; NA],
}

/// First-order low-pass x += alpha (raw - x), alpha = dt / (tau + dt).
pub(super) fn low_pass<T: RealField + Copy>(x: &mut T, raw: T, dt: T, tau: T) {
    *x += dt / (tau + dt) * (raw - *x);
}

impl<T: RealField + Copy, const NA: usize> Estimator<T, NA> {
    /// An estimator at the configured initial pose, at rest, with no sample seen yet.
    pub(super) fn new(geometry: WheelGeometry<T>, initial_pose: [T; 3]) -> Self {
        Self {
            odometry: Odometry::new(geometry, initial_pose),
            last: None,
            velocity: [T::zero(); 2],
            wheel_speed: [T::zero(); 2],
            arm_rate: [T::zero(); NA],
        }
    }

    /// Checks a sample and updates the estimate; Ok(dt) when the law may run.
    ///
    /// A non-finite time or a bad arm sample is dropped whole (the next sample is compared with the last
    /// accepted one). A stalled or early clock also keeps the last sample, so the next period covers the
    /// whole interval. A clock going backwards re-seeds the estimator without integrating. Otherwise the
    /// sample is accepted; its encoder increments are integrated unless they are implausible (then they
    /// are discarded: the pose estimate keeps its last value).
    pub(super) fn ingest(
        &mut self,
        s: &Sensors<T, NA>,
        cfg: &Config<T, NA>,
    ) -> Result<T, FaultCode> {
        let f = cfg.faults;
        if !s.time.is_finite() {
            return Err(FaultCode::NonFiniteTime);
        }
        let arm = faults::check_arm(&s.arm_positions, &cfg.limits, &f);
        if arm.is_fault() {
            return Err(arm);
        }
        let sample = LastSample {
            time: s.time,
            counts: s.wheel_counts,
            arm: s.arm_positions,
        };
        let Some(last) = self.last else {
            self.last = Some(sample);
            return Err(FaultCode::Starting);
        };
        let dt = s.time - last.time;
        let clock = faults::check_clock(dt, cfg.period, &f);
        match clock {
            FaultCode::ClockStalled | FaultCode::ClockEarly => return Err(clock),
            FaultCode::ClockBackwards | FaultCode::NonFiniteTime => {
                self.last = Some(sample);
                return Err(clock);
            }
            _ => {}
        }
        self.last = Some(sample);
        let dn = [
            count_increment(last.counts[0], s.wheel_counts[0]),
            count_increment(last.counts[1], s.wheel_counts[1]),
        ];
        let max = faults::max_count_increment(
            cfg.motor.max_wheel_speed(),
            dt,
            cfg.estimator.counts_per_turn,
            f.encoder_margin,
        );
        let enc = faults::check_encoders(dn, max);
        if enc.is_fault() {
            return Err(enc);
        }
        let [ds, dth] = self.odometry.update(dn);
        // After a long gap the filtered rates are stale: restart them from the average over the gap.
        let tau = if clock == FaultCode::ClockJump {
            T::zero()
        } else {
            cfg.estimator.velocity_filter
        };
        low_pass(&mut self.velocity[0], ds / dt, dt, tau);
        low_pass(&mut self.velocity[1], dth / dt, dt, tau);
        let k = T::two_pi() / cfg.estimator.counts_per_turn;
        for (w, d) in self.wheel_speed.iter_mut().zip(dn) {
            low_pass(
                w,
                k * nalgebra::convert::<f64, T>(f64::from(d)) / dt,
                dt,
                tau,
            );
        }
        for ((w, a), b) in self
            .arm_rate
            .iter_mut()
            .zip(last.arm.iter())
            .zip(s.arm_positions.iter())
        {
            low_pass(w, (*b - *a) / dt, dt, tau);
        }
        if clock.is_fault() {
            return Err(clock);
        }
        let arm_rate = faults::check_arm_rate(
            &last.arm,
            &s.arm_positions,
            dt,
            cfg.limits.arm_speed,
            f.encoder_margin,
        );
        if arm_rate.is_fault() {
            return Err(arm_rate);
        }
        Ok(dt)
    }
}
