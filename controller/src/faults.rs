//! Fault codes and the per-sample plausibility checks.
//!
//! Each sample is checked in this order, the first failure wins: non-finite time, non-finite arm
//! position, arm position outside its limits (plus margin; [`check_arm_trusting`] trusts a rate-consistent one slightly beyond), clock stalled (dt = 0), clock backwards
//! (dt < 0), too early (dt < early * period), clock jump (dt > jump * period), overrun
//! (dt > overrun * period), encoder increment beyond what the motors can turn in dt, a wheel counter
//! that stopped while the other wheel's says it turns (frozen), arm position jump beyond `arm_speed * dt`. While any fault is active the controller writes the safe command: zero wheel
//! duty and zero or gravity-holding arm effort ([`crate::config::SafeArm`]).

use crate::config::{FaultConfig, Limits};
use nalgebra::RealField;

/// Status of a step; `None` means the control law ran.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(u8)]
pub enum FaultCode {
    /// Normal operation.
    None = 0,
    /// First sample: it only seeds the estimator.
    Starting = 1,
    /// Inputs are sane again; waiting for `recovery_samples` consecutive sane samples.
    Recovering = 2,
    /// The time stamp is NaN or infinite.
    NonFiniteTime = 3,
    /// An arm position is NaN or infinite.
    NonFiniteArm = 4,
    /// An arm position is outside its limits.
    ArmOutOfLimits = 5,
    /// An arm position moved faster than `limits.arm_speed` allows.
    ArmJump = 6,
    /// An encoder moved more counts than the motor can at its no-load speed.
    EncoderJump = 7,
    /// The clock did not advance.
    ClockStalled = 8,
    /// The clock went backwards.
    ClockBackwards = 9,
    /// The period is much shorter than configured (the step was called too early).
    ClockEarly = 10,
    /// The clock jumped forward by more than `faults.jump` periods.
    ClockJump = 11,
    /// The period exceeded `faults.overrun` periods.
    Overrun = 12,
    /// The model's wheel input block Bbar_v is singular at the estimated configuration.
    SingularInput = 13,
    /// An internal value became non-finite (the networks are reset).
    NonFiniteState = 14,
    /// A wheel counter stopped while the other wheel's count says it should be turning (frozen encoder).
    EncoderStale = 15,
    /// An arm position repeated to the bit while the joint moves (stuck sensor).
    ArmStale = 16,
}

impl FaultCode {
    /// Every code, in the order of their values.
    pub const ALL: [FaultCode; 17] = [
        FaultCode::None,
        FaultCode::Starting,
        FaultCode::Recovering,
        FaultCode::NonFiniteTime,
        FaultCode::NonFiniteArm,
        FaultCode::ArmOutOfLimits,
        FaultCode::ArmJump,
        FaultCode::EncoderJump,
        FaultCode::ClockStalled,
        FaultCode::ClockBackwards,
        FaultCode::ClockEarly,
        FaultCode::ClockJump,
        FaultCode::Overrun,
        FaultCode::SingularInput,
        FaultCode::NonFiniteState,
        FaultCode::EncoderStale,
        FaultCode::ArmStale,
    ];

    /// True for the codes on which the safe command is written (all but `None`).
    pub fn is_fault(self) -> bool {
        self != FaultCode::None
    }

    /// Whether the code is a fault of one sample or of the timing, during which the last command may be
    /// held for `faults.hold_time` (every fault but the start-up and the law's internal failures).
    pub fn holds(self) -> bool {
        !matches!(
            self,
            FaultCode::None
                | FaultCode::Starting
                | FaultCode::SingularInput
                | FaultCode::NonFiniteState
        )
    }

    /// The code with value `v` (as `code as u8` gives it), if any.
    pub fn from_u8(v: u8) -> Option<FaultCode> {
        Self::ALL.iter().copied().find(|c| *c as u8 == v)
    }

    /// The code's name in snake case, as telemetry logs and metrics print it.
    pub fn name(self) -> &'static str {
        match self {
            FaultCode::None => "none",
            FaultCode::Starting => "starting",
            FaultCode::Recovering => "recovering",
            FaultCode::NonFiniteTime => "non_finite_time",
            FaultCode::NonFiniteArm => "non_finite_arm",
            FaultCode::ArmOutOfLimits => "arm_out_of_limits",
            FaultCode::ArmJump => "arm_jump",
            FaultCode::EncoderJump => "encoder_jump",
            FaultCode::ClockStalled => "clock_stalled",
            FaultCode::ClockBackwards => "clock_backwards",
            FaultCode::ClockEarly => "clock_early",
            FaultCode::ClockJump => "clock_jump",
            FaultCode::Overrun => "overrun",
            FaultCode::SingularInput => "singular_input",
            FaultCode::NonFiniteState => "non_finite_state",
            FaultCode::EncoderStale => "encoder_stale",
            FaultCode::ArmStale => "arm_stale",
        }
    }
}

/// What the checker remembers of the last accepted sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LastSample<T, const NA: usize> {
    /// Time stamp, s.
    pub time: T,
    /// Encoder counters.
    pub counts: [i32; 2],
    /// Arm positions.
    pub arm: [T; NA],
}

/// Checks the arm positions of one sample on their own (finite, within limits plus margin).
pub fn check_arm<T: RealField + Copy, const NA: usize>(
    arm: &[T; NA],
    limits: &Limits<T, NA>,
    f: &FaultConfig<T>,
) -> FaultCode {
    if !arm.iter().all(|q| q.is_finite()) {
        return FaultCode::NonFiniteArm;
    }
    let inside = arm
        .iter()
        .zip(limits.arm_position.iter())
        .all(|(q, (lo, hi))| *q >= *lo - f.arm_margin && *q <= *hi + f.arm_margin);
    if inside {
        FaultCode::None
    } else {
        FaultCode::ArmOutOfLimits
    }
}

/// [`check_arm`] with the previous finite reading `previous`, dt s before: a finite reading beyond the
/// limits plus `arm_margin`, by at most `arm_recover_band` more on every joint, is trusted (`None`)
/// when it is rate-consistent with `previous` ([`check_arm_rate`] at `limits.arm_speed`). A joint that
/// coasted past its range (a robot without end stops, or stops beyond the configured limits) is then
/// driven back into it by the law, instead of every later sample being `ArmOutOfLimits` and the safe
/// command holding it there for good. A reading that jumped there, or lies further out, is still
/// `ArmOutOfLimits`; the first reading has no previous one and is never trusted outside the limits.
pub fn check_arm_trusting<T: RealField + Copy, const NA: usize>(
    arm: &[T; NA],
    previous: Option<&[T; NA]>,
    dt: T,
    limits: &Limits<T, NA>,
    f: &FaultConfig<T>,
) -> FaultCode {
    let code = check_arm(arm, limits, f);
    if code != FaultCode::ArmOutOfLimits {
        return code;
    }
    let band = f.arm_margin + f.arm_recover_band;
    let near = arm
        .iter()
        .zip(limits.arm_position.iter())
        .all(|(q, (lo, hi))| *q >= *lo - band && *q <= *hi + band);
    let consistent = previous.is_some_and(|p| {
        dt.is_finite()
            && dt > T::zero()
            && !check_arm_rate(p, arm, dt, limits.arm_speed, f.encoder_margin).is_fault()
    });
    if near && consistent {
        FaultCode::None
    } else {
        code
    }
}

/// Whether a joint at `x` is on (or beyond) the position limit that `direction` points to, within
/// `tolerance`: x >= upper - tolerance with direction > 0, or x <= lower + tolerance with
/// direction < 0. `direction` is a rate (the rate check: the joint was moving towards the limit) or an
/// acceleration (the residual: the joint is pushed against it); zero points to neither limit. A joint
/// there may be held by its end stop, which the controller's model does not have.
pub fn on_limit_towards<T: RealField + Copy>(
    x: T,
    (lower, upper): (T, T),
    direction: T,
    tolerance: T,
) -> bool {
    (x >= upper - tolerance && direction > T::zero())
        || (x <= lower + tolerance && direction < T::zero())
}

/// Checks the clock: dt = now - before against the configured period.
pub fn check_clock<T: RealField + Copy>(dt: T, period: T, f: &FaultConfig<T>) -> FaultCode {
    if !dt.is_finite() {
        FaultCode::NonFiniteTime
    } else if dt == T::zero() {
        FaultCode::ClockStalled
    } else if dt < T::zero() {
        FaultCode::ClockBackwards
    } else if dt < f.early * period {
        FaultCode::ClockEarly
    } else if dt > f.jump * period {
        FaultCode::ClockJump
    } else if dt > f.overrun * period {
        FaultCode::Overrun
    } else {
        FaultCode::None
    }
}

/// Largest plausible count increment over dt: margin * max_wheel_speed * dt * counts_per_turn / (2 pi) + 2
/// (two counts of quantisation slack).
pub fn max_count_increment<T: RealField + Copy>(
    max_wheel_speed: T,
    dt: T,
    counts_per_turn: T,
    margin: T,
) -> T {
    max_count_increment_at(margin * max_wheel_speed, dt, counts_per_turn)
}

/// [`max_count_increment`] with its leading product margin * max_wheel_speed given (a caller that
/// keeps the configuration works it out once): the same value, bit for bit.
pub fn max_count_increment_at<T: RealField + Copy>(
    margin_speed: T,
    dt: T,
    counts_per_turn: T,
) -> T {
    margin_speed * dt * counts_per_turn / T::two_pi() + nalgebra::convert(2.0)
}

/// The largest plausible wheel speed, rad/s: the motor's no-load speed, or twice the wheel speed of the
/// commanded limits (|v_c| + l |omega_c|) / r when that is lower, so that an ideal (unbounded) motor
/// still gets a plausibility bound.
pub fn wheel_speed_bound<T: RealField + Copy>(
    motor_max: T,
    v_command: T,
    omega_command: T,
    radius: T,
    half_axle: T,
) -> T {
    let commanded = (v_command + half_axle * omega_command) / radius;
    motor_max.min(commanded + commanded)
}

/// Checks the encoder increments dn against [`max_count_increment`].
pub fn check_encoders<T: RealField + Copy>(dn: [i32; 2], max_increment: T) -> FaultCode {
    let ok = dn
        .iter()
        .all(|d| nalgebra::convert::<f64, T>(f64::from(*d).abs()) <= max_increment);
    if ok {
        FaultCode::None
    } else {
        FaultCode::EncoderJump
    }
}

/// Checks that no arm joint moved more than `arm_speed * dt * margin` plus 1e-3 (rad or m) of slack.
pub fn check_arm_rate<T: RealField + Copy, const NA: usize>(
    before: &[T; NA],
    now: &[T; NA],
    dt: T,
    speed: T,
    margin: T,
) -> FaultCode {
    let max = speed * dt * margin + nalgebra::convert(1e-3);
    let ok = before
        .iter()
        .zip(now.iter())
        .all(|(a, b)| (*b - *a).abs() <= max);
    if ok {
        FaultCode::None
    } else {
        FaultCode::ArmJump
    }
}

#[cfg(test)]
mod tests {
    use super::on_limit_towards;

    #[test]
    fn a_joint_is_on_the_limit_its_direction_points_to() {
        let (limits, tolerance) = ((-1.0, 2.0), 1e-3);
        // On, within the tolerance of, and beyond the upper limit, moving or pushed towards it.
        assert!(on_limit_towards(2.0, limits, 0.5, tolerance));
        assert!(on_limit_towards(2.0 - 0.5e-3, limits, 0.5, tolerance));
        assert!(on_limit_towards(2.1, limits, 0.5, tolerance));
        // The same at the lower limit.
        assert!(on_limit_towards(-1.0, limits, -0.5, tolerance));
        assert!(on_limit_towards(-1.1, limits, -0.5, tolerance));
        // Pointing away from the limit it is on, or nowhere, or inside the range.
        assert!(!on_limit_towards(2.0, limits, -0.5, tolerance));
        assert!(!on_limit_towards(-1.0, limits, 0.5, tolerance));
        assert!(!on_limit_towards(2.0, limits, 0.0, tolerance));
        assert!(!on_limit_towards(2.0 - 2e-3, limits, 0.5, tolerance));
        assert!(!on_limit_towards(0.5, limits, 0.5, tolerance));
    }
}
