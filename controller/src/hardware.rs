//! Hardware interface for one control period, and the DC motor model mapping wheel torque to PWM duty.
//!
//! The controller never talks to a device directly: a [`Hardware`] implementation (a real robot or the
//! simulator behind the `sim` feature) hands it one [`Sensors`] sample per period and receives one
//! [`Commands`] value back.

use nalgebra::RealField;

/// One sensor sample, read at the start of a control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensors<T, const NA: usize> {
    /// Time stamp in s, from a monotonic clock. With T = f32 the stamp loses resolution as it grows
    /// (1 ms at about 8000 s): a long-running f32 controller should be fed time since its start or a
    /// periodically re-based clock (a re-base reads as a backwards clock: one safe period, then recovery).
    pub time: T,
    /// Raw encoder counters (right, left), wrapping; counts per wheel turn = ppr * quadrature * gear (configured).
    /// They count the wheel joint angle phi about the joint's URDF axis (the model's convention), so
    /// rolling forward increases the count of a wheel with spin sign +1 and decreases it for sign -1.
    pub wheel_counts: [i32; 2],
    /// Arm joint positions, rad or m.
    pub arm_positions: [T; NA],
}

/// One command, written at the end of a control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Commands<T, const NA: usize> {
    /// PWM duty in [-1, 1] (right, left).
    pub wheel_duty: [T; 2],
    /// Arm joint torques/forces, N m or N.
    pub arm_effort: [T; NA],
}

/// A device (or simulator) driven once per control period.
pub trait Hardware<T, const NA: usize> {
    /// Reads the sensors at the start of a period.
    fn read(&mut self) -> Sensors<T, NA>;
    /// Writes the commands computed for this period.
    fn write(&mut self, commands: &Commands<T, NA>);
}

/// Permanent-magnet DC motor behind a gear, driven by PWM from a fixed supply.
///
/// With armature resistance R, torque constant k_t = k_e (SI units) and supply V_s, the motor shaft torque
/// at duty d and shaft speed w_m is tau_m = k_t (d V_s - k_e w_m) / R. Writing the stall torque
/// tau_s = k_t V_s / R and the no-load speed w_nl = V_s / k_e this becomes
/// tau_m = tau_s (d - w_m / w_nl): back-EMF makes the duty needed for a torque grow with speed.
/// At the wheel, tau_wheel = gear * tau_m and w_m = gear * w_wheel (ideal gear, no losses).
///
/// The paper gives only the rated point (20 mN m at 3000 rpm, 24 V). One more number fixes the line
/// tau_m(w_m) at full duty: the no-load speed (default 3500 rpm, typical for small 24 V motors), from which
/// tau_s = tau_rated w_nl / (w_nl - w_rated) = 0.14 N m. Gear ratio 10 by default (the paper does not
/// state it; 10 makes the rated speed 1.57 m/s at the wheel rim for r = 0.05 m, above the paper's 1.1 m/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorModel<T> {
    /// Rated (continuous) motor torque, N m.
    pub rated_torque: T,
    /// Motor speed at the rated torque and full voltage, rad/s.
    pub rated_speed: T,
    /// Supply (rated) voltage, V; duty 1 applies it fully.
    pub supply_voltage: T,
    /// Motor speed at full duty and zero load, rad/s; must exceed `rated_speed`.
    pub no_load_speed: T,
    /// Gear ratio motor turns per wheel turn (> 0).
    pub gear_ratio: T,
}

/// Converts an f64 constant into the scalar type.
fn c<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert::<f64, T>(x)
}

impl<T: RealField + Copy> MotorModel<T> {
    /// The paper's motor (20 mN m rated at 3000 rpm, 24 V), no-load speed 3500 rpm, gear ratio 10.
    pub fn paper() -> Self {
        let rpm = core::f64::consts::PI / 30.0;
        Self {
            rated_torque: c(0.020),
            rated_speed: c(3000.0 * rpm),
            supply_voltage: c(24.0),
            no_load_speed: c(3500.0 * rpm),
            gear_ratio: c(10.0),
        }
    }

    /// The paper's motor with another gear ratio.
    pub fn with_gear_ratio(gear_ratio: T) -> Self {
        Self {
            gear_ratio,
            ..Self::paper()
        }
    }

    /// Checks that every parameter is finite and positive and w_nl > w_rated.
    pub fn is_valid(&self) -> bool {
        let all = [
            self.rated_torque,
            self.rated_speed,
            self.supply_voltage,
            self.no_load_speed,
            self.gear_ratio,
        ];
        all.iter().all(|x| x.is_finite() && *x > T::zero()) && self.no_load_speed > self.rated_speed
    }

    /// Motor stall torque tau_s = tau_rated w_nl / (w_nl - w_rated), N m (at duty 1, zero speed).
    pub fn stall_torque(&self) -> T {
        self.rated_torque * self.no_load_speed / (self.no_load_speed - self.rated_speed)
    }

    /// Back-EMF constant k_e = V_s / w_nl, V s/rad (equal to k_t in N m/A).
    pub fn back_emf_constant(&self) -> T {
        self.supply_voltage / self.no_load_speed
    }

    /// Continuous torque limit at the wheel, gear * tau_rated, N m.
    pub fn rated_wheel_torque(&self) -> T {
        self.gear_ratio * self.rated_torque
    }

    /// Wheel torque at duty d in [-1, 1] and wheel speed w (rad/s):
    /// tau_wheel = gear tau_s (d - gear w / w_nl). The duty is clamped to [-1, 1] first.
    pub fn torque_for_duty(&self, duty: T, wheel_speed: T) -> T {
        let d = duty.clamp(-T::one(), T::one());
        self.gear_ratio
            * self.stall_torque()
            * (d - self.gear_ratio * wheel_speed / self.no_load_speed)
    }

    /// Duty giving the wheel torque tau at wheel speed w: d = tau / (gear tau_s) + gear w / w_nl,
    /// the inverse of [`Self::torque_for_duty`], clamped to [-1, 1] (0 when any input is not finite).
    pub fn duty_for_torque(&self, wheel_torque: T, wheel_speed: T) -> T {
        let d = wheel_torque / (self.gear_ratio * self.stall_torque())
            + self.gear_ratio * wheel_speed / self.no_load_speed;
        if d.is_finite() {
            d.clamp(-T::one(), T::one())
        } else {
            T::zero()
        }
    }

    /// Largest wheel speed the motor can reach (no load, full duty), w_nl / gear, rad/s.
    pub fn max_wheel_speed(&self) -> T {
        self.no_load_speed / self.gear_ratio
    }
}

impl<T: RealField + Copy> Default for MotorModel<T> {
    fn default() -> Self {
        Self::paper()
    }
}
