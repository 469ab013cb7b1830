//! `SimHardware`: the plant behind the same [`Hardware`] interface the robot uses.
//!
//! `read` turns the plant state into what the robot's sensors would give: wrapping i32 encoder counters
//! quantised to `counts_per_turn` (ppr x quadrature x gear), arm joint positions with seeded Gaussian
//! noise, and the time stamp. `write` stores the commands; [`SimHardware::advance`] then integrates the
//! plant over one control period with the commands held (zero-order hold). Wheel torques come from the
//! PWM duty through [`MotorModel::torque_for_duty`] at the wheel's current speed, re-evaluated at every
//! plant step because the back-EMF changes with speed within a period.

use super::disturbance::standard_normal;
use super::error::Error;
use super::plant::Plant;
use crate::hardware::{Commands, Hardware, MotorModel, Sensors};
use model::Dynamics;
use nalgebra::SVector;
use rand_chacha::ChaCha8Rng;
use rand_core::SeedableRng;

/// Sensor configuration of the simulated robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorConfig {
    /// Encoder counts per wheel turn (pulses per turn x quadrature x gear ratio).
    pub counts_per_turn: f64,
    /// Standard deviation of the arm position noise, rad (or m).
    pub arm_noise_std: f64,
    /// Seed of the noise generator.
    pub seed: u64,
}

/// Actuator faults active during the next [`SimHardware::advance`]; the default is none.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ActuatorFaults {
    /// Per wheel (right, left): the motor gives no torque.
    pub dead: [bool; 2],
    /// Per wheel: the driver clips |duty| to this level.
    pub duty_limit: [Option<f64>; 2],
    /// Per wheel: the wheel slips, with (traction fraction, spin inertia kg m^2).
    pub slip: [Option<(f64, f64)>; 2],
}

/// The simulated robot: plant, motors and sensors.
#[derive(Debug)]
pub struct SimHardware<
    D,
    const NQ: usize,
    const NV: usize,
    const NU: usize,
    const NC: usize,
    const NA: usize,
> {
    /// The plant.
    pub plant: Plant<D, NQ, NV, NU, NC>,
    /// The wheel motors (same model for both).
    pub motor: MotorModel<f64>,
    sensors: SensorConfig,
    rng: ChaCha8Rng,
    commands: Commands<f64, NA>,
    plant_dt: f64,
    torque: SVector<f64, NU>,
    /// Injected actuator faults.
    pub faults: ActuatorFaults,
    /// Per wheel: spin rate in excess of rolling while it slips, rad/s.
    slip_rate: [f64; 2],
    /// Per wheel: accumulated angle in excess of rolling, rad (what the encoder sees on top of rolling).
    slip_angle: [f64; 2],
    /// The last duration [`SimHardware::advance`] was given and its number of plant steps.
    steps_for: Option<(f64, usize)>,
}

/// Encoder counter for a wheel angle phi: floor(phi / 2 pi * counts_per_turn), wrapped into i32 like
/// a hardware counter.
pub fn encoder_count(angle: f64, counts_per_turn: f64) -> i32 {
    let x = angle / core::f64::consts::TAU * counts_per_turn;
    // Within +-2^53 the count is an exact integer in i64, whose low 32 bits are the register's
    // (what rem_euclid by 2^32 gives, without its fmod call); beyond, rem_euclid keeps the counter
    // wrapping like a 32-bit register however far it went. In that range the floor is the
    // truncation, less one where truncating rounded a negative fraction up: exact, and without
    // `floor`, which is a library call on x86-64 without SSE4.1 (about 25 instructions).
    if x.abs() <= 9_007_199_254_740_992.0 {
        let t = x as i64;
        let c = if (t as f64) > x { t - 1 } else { t };
        return c as u32 as i32;
    }
    let wrapped = x.floor().rem_euclid(4_294_967_296.0);
    let as_u32 = wrapped as u32;
    as_u32 as i32
}

impl<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize, const NA: usize>
    SimHardware<D, NQ, NV, NU, NC, NA>
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    /// Wraps a plant; `plant_dt` is the RK4 step, s. Fails when NA != NU - 2 or the rates are invalid.
    pub fn new(
        plant: Plant<D, NQ, NV, NU, NC>,
        motor: MotorModel<f64>,
        sensors: SensorConfig,
        plant_dt: f64,
    ) -> Result<Self, Error> {
        if NA + 2 != NU {
            return Err(Error::Dimensions {
                model: D::NAME,
                problem: format!(
                    "the hardware has {NA} arm joints but the model has NU = {NU} inputs"
                ),
            });
        }
        if !(plant_dt.is_finite() && plant_dt > 0.0) {
            return Err(Error::Plant {
                time: 0.0,
                problem: format!("plant step {plant_dt} s is not positive"),
            });
        }
        if !motor.is_valid() {
            return Err(Error::Plant {
                time: 0.0,
                problem: "motor model has non-positive parameters".into(),
            });
        }
        let commands = Commands {
            wheel_duty: [0.0; 2],
            arm_effort: [0.0; NA],
        };
        let rng = ChaCha8Rng::seed_from_u64(sensors.seed);
        Ok(Self {
            plant,
            motor,
            sensors,
            rng,
            commands,
            plant_dt,
            torque: SVector::zeros(),
            faults: ActuatorFaults::default(),
            slip_rate: [0.0; 2],
            slip_angle: [0.0; 2],
            steps_for: None,
        })
    }

    /// The commands currently held.
    pub fn commands(&self) -> &Commands<f64, NA> {
        &self.commands
    }

    /// The joint torques tau (NU) applied during the last plant step: wheel torques from the motors,
    /// then the arm efforts.
    pub fn applied_torque(&self) -> SVector<f64, NU> {
        self.torque
    }

    /// The angle each wheel has turned in excess of rolling (slip), rad.
    pub fn slip_angle(&self) -> [f64; 2] {
        self.slip_angle
    }

    /// Integrates the plant for `duration` seconds (rounded to whole plant steps, at least one) with the
    /// held commands and the active [`ActuatorFaults`].
    ///
    /// A slipping wheel with traction c and spin inertia J gets the motor torque tau_m at its spinning
    /// rate w + s; the base receives c tau_m, and the excess rate s follows J sdot = (1 - c) tau_m
    /// (explicit Euler at the plant step).
    pub fn advance(&mut self, duration: f64) -> Result<(), Error> {
        // A run advances by the same duration every control period: the step count is kept for it
        // rather than divided and rounded (a library call) again each time.
        let steps = match self.steps_for {
            Some((d, n)) if d.to_bits() == duration.to_bits() => n,
            _ => {
                let n = ((duration / self.plant_dt).round() as usize).max(1);
                self.steps_for = Some((duration, n));
                n
            }
        };
        // Borrowed, not copied: the faults are read at most twice a plant step.
        let (commands, faults, motor, plant_dt) =
            (&self.commands, &self.faults, &self.motor, self.plant_dt);
        let (slip_rate, slip_angle) = (&mut self.slip_rate, &mut self.slip_angle);
        let applied = &mut self.torque;
        for _ in 0..steps {
            // The wheel torques follow the joint rates w at the start of each plant step, which the
            // plant takes from the model terms of the step's first stage. The closure is inlined
            // into both versions of the step (with and without friction): called out of line it
            // cost about 30 instructions a step more (its captures read through a pointer).
            self.plant.step_driven(
                plant_dt,
                #[inline(always)]
                |w| {
                    let mut tau = SVector::<f64, NU>::zeros();
                    for i in 0..2 {
                        let mut duty = commands.wheel_duty[i];
                        if let Some(l) = faults.duty_limit[i] {
                            duty = duty.clamp(-l, l);
                        }
                        let slip = faults.slip[i];
                        if slip.is_none() {
                            slip_rate[i] = 0.0;
                        }
                        let t = if faults.dead[i] {
                            0.0
                        } else {
                            motor.torque_for_duty(duty, w[i] + slip_rate[i])
                        };
                        tau[i] = match slip {
                            Some((traction, inertia)) => {
                                slip_rate[i] += plant_dt * (1.0 - traction) * t / inertia;
                                slip_angle[i] += plant_dt * slip_rate[i];
                                traction * t
                            }
                            None => t,
                        };
                    }
                    for (k, e) in commands.arm_effort.iter().enumerate() {
                        tau[k + 2] = *e;
                    }
                    *applied = tau;
                    tau
                },
            )?;
        }
        Ok(())
    }
}

impl<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize, const NA: usize>
    Hardware<f64, NA> for SimHardware<D, NQ, NV, NU, NC, NA>
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    fn read(&mut self) -> Sensors<f64, NA> {
        let s = self.plant.state();
        let cpt = self.sensors.counts_per_turn;
        let wheel_counts = [
            encoder_count(s.wheel_angles[0] + self.slip_angle[0], cpt),
            encoder_count(s.wheel_angles[1] + self.slip_angle[1], cpt),
        ];
        let (time, q) = (s.time, s.q);
        let mut arm_positions = [0.0; NA];
        for (k, a) in arm_positions.iter_mut().enumerate() {
            let noise = if self.sensors.arm_noise_std > 0.0 {
                self.sensors.arm_noise_std * standard_normal(&mut self.rng)
            } else {
                0.0
            };
            *a = q[3 + k] + noise;
        }
        Sensors {
            time,
            wheel_counts,
            arm_positions,
        }
    }

    fn write(&mut self, commands: &Commands<f64, NA>) {
        // Non-finite commands are treated as zero, as a motor driver would ignore a garbled frame.
        let clean = |x: f64| if x.is_finite() { x } else { 0.0 };
        self.commands = Commands {
            wheel_duty: commands.wheel_duty.map(clean),
            arm_effort: commands.arm_effort.map(clean),
        };
    }
}

#[cfg(test)]
mod tests {
    use super::encoder_count;

    /// The count is floor(angle / 2 pi * counts_per_turn) wrapped into i32, as computed with
    /// `floor`, for angles around zero, at integer counts and next to them, and far out.
    #[test]
    fn encoder_count_is_the_wrapped_floor() {
        let reference = |angle: f64, cpt: f64| -> i32 {
            let c = (angle / core::f64::consts::TAU * cpt).floor();
            c.rem_euclid(4_294_967_296.0) as u32 as i32
        };
        let cpt = 1_000_000.0;
        let mut angles = vec![
            0.0, -0.0, 1e-300, -1e-300, 1e9, -1e9, 3e12, -3e12, 1e300, -1e300,
        ];
        for k in -2000..2000 {
            let a = f64::from(k) * core::f64::consts::TAU / cpt;
            angles.extend([a, a.next_up(), a.next_down(), a * 1.37e3, -a * 7.1e5]);
        }
        for a in angles {
            assert_eq!(encoder_count(a, cpt), reference(a, cpt), "angle {a:e}");
        }
    }
}
