//! Tracking metrics of one controller run, accumulated at every control step against the true plant state.
//!
//! Errors are measured on the plant's true state, never on the controller's estimates: position error
//! = |p_ref - p_axle| with p_axle = (x, y) + R(theta) a the true axle midpoint; heading error =
//! wrap(theta_ref - theta); arm error = ||q_rd(t_ref) - q_r|| (Euclidean over the joints, true positions).
//! RMS values are sqrt(mean(e^2)) over the control steps in which the law ran (no fault code).

use serde::Serialize;

/// Wraps an angle into (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    use core::f64::consts::TAU;
    // rem_euclid without its fmod call where the remainder is a itself (fmod is exact) or a + 2 pi.
    let w = if (0.0..TAU).contains(&a) {
        a
    } else if (-TAU..0.0).contains(&a) {
        a + TAU
    } else {
        a.rem_euclid(TAU)
    };
    if w > core::f64::consts::PI {
        w - core::f64::consts::TAU
    } else {
        w
    }
}

/// The metrics written to `metrics.json`, one object per controller run.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Metrics {
    /// Run label (the variant name unless the scenario labels the run).
    pub controller: String,
    /// Controller variant: feedback, nn, computed_torque or computed_torque_nn.
    pub variant: String,
    /// RMS position error of the axle midpoint over the second half of the run, m.
    pub rms_position_second_half: f64,
    /// RMS heading error over the second half, rad.
    pub rms_heading_second_half: f64,
    /// RMS arm error over the second half, rad.
    pub rms_arm_second_half: f64,
    /// RMS position error over the whole run, m.
    pub rms_position: f64,
    /// RMS heading error over the whole run, rad.
    pub rms_heading: f64,
    /// RMS arm error over the whole run, rad.
    pub rms_arm: f64,
    /// Largest position error over the run, m.
    pub max_position_error: f64,
    /// Largest |heading error|, rad.
    pub max_heading_error: f64,
    /// Largest arm error, rad.
    pub max_arm_error: f64,
    /// Largest position error over the second half, m.
    pub max_position_error_second_half: f64,
    /// Largest arm error over the second half, rad.
    pub max_arm_error_second_half: f64,
    /// Largest |wheel torque| applied to the plant, N m.
    pub peak_wheel_torque: f64,
    /// Largest |arm effort| applied, N m.
    pub peak_arm_effort: f64,
    /// ||W1||_F at the end.
    pub final_weight_norm_vehicle: f64,
    /// ||W2||_F at the end.
    pub final_weight_norm_arm: f64,
    /// Largest ||W1||_F over the run.
    pub max_weight_norm_vehicle: f64,
    /// Largest ||W2||_F over the run.
    pub max_weight_norm_arm: f64,
    /// Lyapunov function V4 at the end (eq. (46)).
    pub v4_final: f64,
    /// ||E|| at the end, E = (e_c, r).
    pub e_norm_final: f64,
    /// Ultimate bound of ||E|| (eq. (73)) at the end.
    pub e_bound_final: f64,
    /// Control steps run.
    pub steps: u64,
    /// Start-up steps: the `Starting` and `Recovering` samples before the law first ran (the first
    /// sample seeds the estimator, then `faults.recovery_samples` sane samples pass).
    pub startup_steps: u64,
    /// Control steps with a fault code other than none, the start-up excluded.
    pub fault_steps: u64,
    /// Largest |A(q) qdot| seen along the run.
    pub max_constraint_residual: f64,
}

/// Running sums behind [`Metrics`].
#[derive(Clone, Debug, Default)]
pub struct Accumulator {
    half_time: f64,
    n: [u64; 2],
    sum_sq: [[f64; 3]; 2],
    /// The metrics being built (maxima and finals are updated in place).
    pub m: Metrics,
}

impl Accumulator {
    /// Accumulator for a run of `duration` seconds with the given controller name.
    pub fn new(controller: &str, duration: f64) -> Self {
        Self {
            half_time: 0.5 * duration,
            m: Metrics {
                controller: controller.into(),
                ..Metrics::default()
            },
            ..Self::default()
        }
    }

    /// Adds one control step's errors (position m, heading rad, arm rad) at time t.
    pub fn add_errors(&mut self, t: f64, position: f64, heading: f64, arm: f64) {
        let second = t >= self.half_time;
        for (k, on) in [(0, true), (1, second)] {
            if on {
                self.n[k] += 1;
                self.sum_sq[k][0] += position * position;
                self.sum_sq[k][1] += heading * heading;
                self.sum_sq[k][2] += arm * arm;
            }
        }
        let m = &mut self.m;
        m.max_position_error = m.max_position_error.max(position);
        m.max_heading_error = m.max_heading_error.max(heading.abs());
        m.max_arm_error = m.max_arm_error.max(arm);
        if second {
            m.max_position_error_second_half = m.max_position_error_second_half.max(position);
            m.max_arm_error_second_half = m.max_arm_error_second_half.max(arm);
        }
    }

    /// The finished metrics.
    pub fn finish(mut self) -> Metrics {
        let rms = |s: f64, n: u64| {
            if n > 0 {
                (s / n as f64).sqrt()
            } else {
                f64::NAN
            }
        };
        let m = &mut self.m;
        m.rms_position = rms(self.sum_sq[0][0], self.n[0]);
        m.rms_heading = rms(self.sum_sq[0][1], self.n[0]);
        m.rms_arm = rms(self.sum_sq[0][2], self.n[0]);
        m.rms_position_second_half = rms(self.sum_sq[1][0], self.n[1]);
        m.rms_heading_second_half = rms(self.sum_sq[1][1], self.n[1]);
        m.rms_arm_second_half = rms(self.sum_sq[1][2], self.n[1]);
        // Without a normal-operation sample (in the run, or in its second half) there is no largest
        // error either: NaN (null in metrics.json, as the RMS errors), where 0 would read as perfect
        // tracking.
        if self.n[0] == 0 {
            m.max_position_error = f64::NAN;
            m.max_heading_error = f64::NAN;
            m.max_arm_error = f64::NAN;
        }
        if self.n[1] == 0 {
            m.max_position_error_second_half = f64::NAN;
            m.max_arm_error_second_half = f64::NAN;
        }
        self.m
    }
}

#[cfg(test)]
mod tests {
    use super::Accumulator;

    /// The largest errors are over normal-operation samples, as the RMS errors: NaN (null in
    /// metrics.json) where there is none, in the whole run or in its second half.
    #[test]
    fn the_largest_errors_without_samples_are_nan() {
        let m = Accumulator::new("nn", 10.0).finish();
        assert!(m.max_position_error.is_nan() && m.max_heading_error.is_nan());
        assert!(m.max_arm_error.is_nan() && m.rms_position.is_nan());
        assert!(m.max_position_error_second_half.is_nan() && m.max_arm_error_second_half.is_nan());
        let mut a = Accumulator::new("nn", 10.0);
        a.add_errors(1.0, 0.5, -0.2, 0.1);
        let m = a.finish();
        assert_eq!(
            (m.max_position_error, m.max_heading_error, m.max_arm_error),
            (0.5, 0.2, 0.1)
        );
        assert!(m.max_position_error_second_half.is_nan() && m.rms_position_second_half.is_nan());
        let mut a = Accumulator::new("nn", 10.0);
        a.add_errors(6.0, 0.5, -0.2, 0.1);
        let m = a.finish();
        assert_eq!(
            (
                m.max_position_error_second_half,
                m.max_arm_error_second_half
            ),
            (0.5, 0.1)
        );
    }
}
