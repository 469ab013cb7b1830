//! [`Hardware`] over the embedded-hal 1.0 traits a board's HAL implements (feature `hal`).
//!
//! Each wheel motor sits behind an H-bridge with a PWM input and two logic pins, the layout of the
//! common DIR/PWM/BRAKE drivers (L298P motor shields, DRV8871-style breakouts with a brake input):
//!
//! | duty d        | `dir` pin | `brake` pin | PWM duty (fraction of `max_duty_cycle`) |
//! |---------------|-----------|-------------|-----------------------------------------|
//! | d > 0         | high      | low         | round(d · max)                          |
//! | d < 0         | low       | low         | round(-d · max)                         |
//! | d = 0         | unchanged | low         | 0 (the motor coasts)                    |
//! | safe state    | unchanged | high        | 0 (the motor is shorted: it brakes)     |
//!
//! `invert` swaps the meaning of `dir` for a motor wired the other way round (the left wheel of a
//! differential drive usually is). Encoders, arm sensors and arm actuators differ too much between
//! boards for one embedded-hal trait; a board implements the small [`RobotIo`] trait for them in a
//! few lines (a timer's quadrature mode gives the counters, an ADC or a bus the arm positions).
//! The wiring is documented in `docs/hardware.md`.

use crate::hardware::{Commands, Hardware, Sensors};
use embedded_hal::digital::OutputPin;
use embedded_hal::pwm::SetDutyCycle;

/// What a board provides besides the wheel H-bridges: clock, quadrature counters, arm sensors and
/// arm actuators.
pub trait RobotIo<const NA: usize> {
    /// Time since start, s, from a monotonic timer.
    fn now(&mut self) -> f32;
    /// The two wrapping quadrature counters (right, left); `Err` when they cannot be read (the
    /// sample is then rejected, see [`HalHardware::read`]).
    fn wheel_counts(&mut self) -> Result<[i32; 2], IoError>;
    /// Arm joint positions, rad or m.
    fn arm_positions(&mut self) -> Result<[f32; NA], IoError>;
    /// Applies arm joint efforts, N m or N (a board maps them to its own drives).
    fn set_arm_effort(&mut self, effort: &[f32; NA]) -> Result<(), IoError>;
}

/// A board I/O operation failed (the board's own error is not kept: the controller only needs to
/// know that the sample or the command is not trustworthy).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IoError;

/// One wheel's H-bridge: PWM input, direction pin and brake pin.
#[derive(Debug)]
pub struct HBridge<P, D, B> {
    /// PWM channel driving the bridge's enable input.
    pub pwm: P,
    /// Direction pin (high = forward unless `invert`).
    pub dir: D,
    /// Brake pin (high shorts the motor).
    pub brake: B,
    /// The motor is wired so that forward needs `dir` low.
    pub invert: bool,
}

impl<P: SetDutyCycle, D: OutputPin, B: OutputPin> HBridge<P, D, B> {
    /// Drives the motor at duty d in [-1, 1] (clamped; a non-finite d gives the safe state):
    /// PWM duty round(|d| · max_duty_cycle), `dir` high for d > 0 (low with `invert`), brake released.
    pub fn drive(&mut self, duty: f32) -> Result<(), IoError> {
        if !duty.is_finite() {
            return self.safe_state();
        }
        let d = duty.clamp(-1.0, 1.0);
        let max = self.pwm.max_duty_cycle();
        // |d| <= 1, so the product lies in [0, max] and the cast cannot truncate.
        let level = libm::roundf(d.abs() * f32::from(max)) as u16;
        self.brake.set_low().map_err(|_| IoError)?;
        if d != 0.0 {
            let forward = (d > 0.0) != self.invert;
            if forward {
                self.dir.set_high().map_err(|_| IoError)?;
            } else {
                self.dir.set_low().map_err(|_| IoError)?;
            }
        }
        self.pwm.set_duty_cycle(level.min(max)).map_err(|_| IoError)
    }

    /// Zero duty and the brake engaged; tries every pin even when one fails.
    pub fn safe_state(&mut self) -> Result<(), IoError> {
        let pwm = self.pwm.set_duty_cycle_fully_off();
        let brake = self.brake.set_high();
        match (pwm, brake) {
            (Ok(()), Ok(())) => Ok(()),
            _ => Err(IoError),
        }
    }
}

/// The robot behind embedded-hal: two H-bridges (right, left) and the board's [`RobotIo`].
#[derive(Debug)]
pub struct HalHardware<IO, PR, DR, BR, PL, DL, BL> {
    /// Clock, counters and arm.
    pub io: IO,
    /// Right wheel bridge.
    pub right: HBridge<PR, DR, BR>,
    /// Left wheel bridge.
    pub left: HBridge<PL, DL, BL>,
    /// Failed I/O operations so far (a read or write that failed; the outputs went safe on a failed write).
    pub io_errors: u32,
}

impl<IO, PR, DR, BR, PL, DL, BL> HalHardware<IO, PR, DR, BR, PL, DL, BL>
where
    PR: SetDutyCycle,
    DR: OutputPin,
    BR: OutputPin,
    PL: SetDutyCycle,
    DL: OutputPin,
    BL: OutputPin,
{
    /// Wraps the board's parts; the bridges start in the safe state.
    pub fn new(io: IO, right: HBridge<PR, DR, BR>, left: HBridge<PL, DL, BL>) -> Self {
        let mut hw = Self {
            io,
            right,
            left,
            io_errors: 0,
        };
        hw.wheels_safe();
        hw
    }

    /// Both wheels at zero duty with the brake engaged (what the panic and fault handlers call).
    pub fn wheels_safe(&mut self) {
        let r = self.right.safe_state();
        let l = self.left.safe_state();
        if r.is_err() || l.is_err() {
            self.io_errors = self.io_errors.saturating_add(1);
        }
    }
}

impl<IO, PR, DR, BR, PL, DL, BL, const NA: usize> Hardware<f32, NA>
    for HalHardware<IO, PR, DR, BR, PL, DL, BL>
where
    IO: RobotIo<NA>,
    PR: SetDutyCycle,
    DR: OutputPin,
    BR: OutputPin,
    PL: SetDutyCycle,
    DL: OutputPin,
    BL: OutputPin,
{
    /// Reads clock, counters and arm. A failed counter read repeats no value: it reports NaN arm
    /// positions, which the controller's fault detection turns into the safe command for this period.
    fn read(&mut self) -> Sensors<f32, NA> {
        let time = self.io.now();
        let counts = self.io.wheel_counts();
        let arm = self.io.arm_positions();
        match (counts, arm) {
            (Ok(wheel_counts), Ok(arm_positions)) => Sensors {
                time,
                wheel_counts,
                arm_positions,
            },
            (counts, _) => {
                self.io_errors = self.io_errors.saturating_add(1);
                Sensors {
                    time,
                    wheel_counts: counts.unwrap_or([0; 2]),
                    arm_positions: [f32::NAN; NA],
                }
            }
        }
    }

    /// Writes the wheel duties through the bridges and the arm efforts through the board; any failure
    /// puts both wheels in the safe state and zeroes the arm.
    fn write(&mut self, commands: &Commands<f32, NA>) {
        let [dr, dl] = commands.wheel_duty;
        let ok = self.right.drive(dr).is_ok()
            && self.left.drive(dl).is_ok()
            && self.io.set_arm_effort(&commands.arm_effort).is_ok();
        if !ok {
            self.io_errors = self.io_errors.saturating_add(1);
            self.wheels_safe();
            // Best effort: the wheels are already safe whatever the arm drive answers.
            let _ = self.io.set_arm_effort(&[0.0; NA]);
        }
    }
}
