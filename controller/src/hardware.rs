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

/// The frames a processor-in-the-loop run exchanges once per control period: the host sends a
/// [`wire::SensorFrame`], the firmware answers with a [`wire::CommandFrame`]. Every field is one
/// little-endian 32-bit word, so the frames are the same on the host and on the target.
pub mod wire {
    use super::{Commands, Sensors};

    /// What the firmware does with a sensor frame.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    #[repr(u32)]
    pub enum Control {
        /// Run one control period on the sensors.
        Step = 0,
        /// Send the report frame and exit.
        Stop = 1,
        /// Panic (a fault-injection test of the panic handler).
        Panic = 2,
        /// Execute an undefined instruction (a fault-injection test of the HardFault handler).
        Fault = 3,
    }

    /// What a command frame carries.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    #[repr(u32)]
    pub enum Status {
        /// The controller's commands for the period.
        Commands = 0,
        /// The outputs were put in the safe state by the panic handler.
        Panicked = 1,
        /// The outputs were put in the safe state by the HardFault handler.
        HardFault = 2,
        /// The end-of-run report, no commands: `a` = stack high-water mark of the control loop
        /// (the stack painted again after start-up), `b` = timer ticks of the
        /// [`CALIBRATION_INSTRUCTIONS`] calibration loop, `c` = stack high-water mark of the start-up
        /// (building the controller), bytes.
        Report = 3,
    }

    /// Host to firmware: control word and one sensor sample.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct SensorFrame<const NA: usize> {
        /// What to do.
        pub control: Control,
        /// The sample.
        pub sensors: Sensors<f32, NA>,
    }

    /// Firmware to host: status, three status words and the commands.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct CommandFrame<const NA: usize> {
        /// What the frame carries.
        pub status: Status,
        /// Commands: the fault code; report: stack bytes.
        pub a: u32,
        /// Commands: timer ticks of the step; report: ticks of the calibration loop.
        pub b: u32,
        /// Commands: 1 when the wheel brakes are engaged; report: start-up stack bytes.
        pub c: u32,
        /// The commands (zero in the safe state and the report).
        pub commands: Commands<f32, NA>,
    }

    /// Instructions the firmware's timer calibration loop executes (a two-instruction loop run
    /// half as many times).
    pub const CALIBRATION_INSTRUCTIONS: u32 = 2_000_000;

    /// Bytes of a sensor frame with NA arm joints: (4 + NA) words.
    pub const fn sensor_frame_len(na: usize) -> usize {
        4 * (4 + na)
    }

    /// Bytes of a command frame with NA arm joints: (6 + NA) words.
    pub const fn command_frame_len(na: usize) -> usize {
        4 * (6 + na)
    }

    fn put(out: &mut [u8], k: usize, w: u32) {
        if let Some(s) = out.get_mut(4 * k..4 * k + 4) {
            s.copy_from_slice(&w.to_le_bytes());
        }
    }

    fn get(b: &[u8], k: usize) -> u32 {
        let mut w = [0u8; 4];
        if let Some(s) = b.get(4 * k..4 * k + 4) {
            w.copy_from_slice(s);
        }
        u32::from_le_bytes(w)
    }

    impl<const NA: usize> SensorFrame<NA> {
        /// Writes the frame into `out` ([`sensor_frame_len`] bytes; a shorter buffer gets a prefix).
        pub fn encode(&self, out: &mut [u8]) {
            let s = &self.sensors;
            put(out, 0, self.control as u32);
            put(out, 1, s.time.to_bits());
            put(out, 2, s.wheel_counts[0] as u32);
            put(out, 3, s.wheel_counts[1] as u32);
            for (j, a) in s.arm_positions.iter().enumerate() {
                put(out, 4 + j, a.to_bits());
            }
        }

        /// Reads a frame; `None` for an unknown control word.
        pub fn decode(b: &[u8]) -> Option<Self> {
            let control = match get(b, 0) {
                0 => Control::Step,
                1 => Control::Stop,
                2 => Control::Panic,
                3 => Control::Fault,
                _ => return None,
            };
            Some(Self {
                control,
                sensors: Sensors {
                    time: f32::from_bits(get(b, 1)),
                    wheel_counts: [get(b, 2) as i32, get(b, 3) as i32],
                    arm_positions: core::array::from_fn(|j| f32::from_bits(get(b, 4 + j))),
                },
            })
        }
    }

    impl<const NA: usize> CommandFrame<NA> {
        /// Writes the frame into `out` ([`command_frame_len`] bytes; a shorter buffer gets a prefix).
        pub fn encode(&self, out: &mut [u8]) {
            put(out, 0, self.status as u32);
            put(out, 1, self.a);
            put(out, 2, self.b);
            put(out, 3, self.c);
            let c = &self.commands;
            put(out, 4, c.wheel_duty[0].to_bits());
            put(out, 5, c.wheel_duty[1].to_bits());
            for (j, e) in c.arm_effort.iter().enumerate() {
                put(out, 6 + j, e.to_bits());
            }
        }

        /// Reads a frame; `None` for an unknown status word.
        pub fn decode(b: &[u8]) -> Option<Self> {
            let status = match get(b, 0) {
                0 => Status::Commands,
                1 => Status::Panicked,
                2 => Status::HardFault,
                3 => Status::Report,
                _ => return None,
            };
            Some(Self {
                status,
                a: get(b, 1),
                b: get(b, 2),
                c: get(b, 3),
                commands: Commands {
                    wheel_duty: [f32::from_bits(get(b, 4)), f32::from_bits(get(b, 5))],
                    arm_effort: core::array::from_fn(|j| f32::from_bits(get(b, 6 + j))),
                },
            })
        }

        /// The safe state: zero duty, brakes engaged, zero arm effort.
        pub fn safe(status: Status) -> Self {
            Self {
                status,
                a: 0,
                b: 0,
                c: 1,
                commands: Commands {
                    wheel_duty: [0.0; 2],
                    arm_effort: [0.0; NA],
                },
            }
        }
    }
}
