//! Controller configuration: gains, reference trajectory, networks, limits, fault thresholds, monitor bounds.
//!
//! [`Config::paper`] reproduces the paper's section 5 (gains, references, 18-18-2 networks); every field is
//! public so a user can start from it and change what they need. [`Config::validate`] checks it.

use crate::hardware::MotorModel;
use crate::nn::NnConfig;
use crate::{Error, lit};
use nalgebra::RealField;

/// Which control law runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// The paper's "feedback controller": taubar = K E, no network, no model.
    Feedback,
    /// The paper's law (62): taubar = K E + W^T sigma(V^T x).
    Neural,
    /// Computed torque: taubar = K E + Mbar nudot_d + Cbar nu_d + Gbar (nominal model), no network.
    ComputedTorque,
    /// Computed torque with the networks learning the residual of the nominal model.
    ComputedTorqueNeural,
}

impl Mode {
    /// Whether the networks contribute (and learn).
    pub fn uses_nn(self) -> bool {
        matches!(self, Mode::Neural | Mode::ComputedTorqueNeural)
    }
    /// Whether the nominal model is fed forward.
    pub fn uses_model(self) -> bool {
        matches!(self, Mode::ComputedTorque | Mode::ComputedTorqueNeural)
    }
}

/// Control gains of the paper: kinematic k1..k3, dynamic k4 (vehicle), k5 (arm), e-modification k6, Lambda.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains<T, const NA: usize> {
    /// k1 > 0, 1/s: forward error gain in v_c.
    pub k1: T,
    /// k2 > 0, 1/m^2: lateral error gain in omega_c.
    pub k2: T,
    /// k3 > 0, 1/m: heading error gain in omega_c.
    pub k3: T,
    /// k4 = diag(k4), vehicle velocity-error gain (N s, N m s).
    pub k4: [T; 2],
    /// k5 = diag(k5), arm filtered-error gain.
    pub k5: [T; NA],
    /// k6 >= 0, e-modification gain of the tuning law.
    pub k6: T,
    /// Lambda = diag(lambda), arm error filter, 1/s.
    pub lambda: [T; NA],
}

/// A sinusoid bias + amp sin(freq t + phase).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sinusoid<T> {
    /// Constant part.
    pub bias: T,
    /// Amplitude.
    pub amp: T,
    /// Angular frequency, rad/s.
    pub freq: T,
    /// Phase, rad.
    pub phase: T,
}

impl<T: RealField + Copy> Sinusoid<T> {
    /// Value bias + amp sin(freq t + phase).
    pub fn value(&self, t: T) -> T {
        if self.amp == T::zero() {
            return self.bias;
        }
        self.bias + self.amp * model::trig::sin_cos(self.freq * t + self.phase).0
    }
    /// First derivative amp freq cos(freq t + phase).
    pub fn rate(&self, t: T) -> T {
        self.amp * self.freq * model::trig::sin_cos(self.freq * t + self.phase).1
    }
    /// Second derivative -amp freq^2 sin(freq t + phase).
    pub fn accel(&self, t: T) -> T {
        -self.amp * self.freq * self.freq * model::trig::sin_cos(self.freq * t + self.phase).0
    }
    /// (value, rate, accel) with one sin_cos evaluation (none for a constant).
    pub fn eval(&self, t: T) -> [T; 3] {
        if self.amp == T::zero() {
            return [self.bias, T::zero(), T::zero()];
        }
        let (s, c) = model::trig::sin_cos(self.freq * t + self.phase);
        let aw = self.amp * self.freq;
        [self.bias + self.amp * s, aw * c, -aw * self.freq * s]
    }
}

/// Reference trajectory: unicycle (24) driven by v_r(t), omega_r(t) from `start`, arm q_d(t) sinusoids.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferenceConfig<T, const NA: usize> {
    /// Start pose (x, y, theta) of the reference axle midpoint, m, m, rad.
    pub start: [T; 3],
    /// v_r(t), m/s (must stay > 0 for the kinematic law's guarantee).
    pub v: Sinusoid<T>,
    /// omega_r(t), rad/s.
    pub omega: Sinusoid<T>,
    /// q_rd(t) per arm joint.
    pub arm: [Sinusoid<T>; NA],
}

/// Actuator and command limits; the final clamp of every output uses these.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits<T, const NA: usize> {
    /// |wheel torque| limit, N m (defaults to the motor's stall torque at the wheel).
    pub wheel_torque: T,
    /// |arm effort| limit per joint, N m or N.
    pub arm_effort: [T; NA],
    /// |duty| limit in (0, 1].
    pub duty: T,
    /// |v_c| limit, m/s.
    pub v_command: T,
    /// |omega_c| limit, rad/s.
    pub omega_command: T,
    /// Arm joint position limits (min, max) per joint; outside them (plus `FaultConfig::arm_margin`) is a fault.
    pub arm_position: [(T, T); NA],
    /// Largest plausible arm joint speed, rad/s or m/s (larger jumps between samples are faults).
    pub arm_speed: T,
    /// |rate| limit of each arm joint, rad/s or m/s (the URDF's `velocity`; +inf for none): the law's
    /// desired joint rate qdot_rd + Lambda e_r is limited to it, so that a large position error (after a
    /// fault, or at the start) does not drive a joint beyond its rated speed.
    pub arm_velocity: [T; NA],
    /// The largest forward acceleration the ground's grip can give the vehicle, m/s^2: mu g, the
    /// tyre-ground friction coefficient times gravity (default 9.81, mu = 1 under standard gravity,
    /// more than rubber grips on dry ground; +inf for none). The computed-torque feedforward asks each
    /// wheel for at most the torque the ground takes, mu g Mbar_00 r / 2 (the whole weight on the two
    /// driven wheels, and Mbar_00 >= the vehicle's mass): with an actuator rated far above its grip
    /// (the ideal motor's 2000 N m where a description rates no wheel), the wheel limit alone let
    /// the feedforward ask big13 (70 kg) for up to 580 m/s^2.
    pub traction_acceleration: T,
}

/// What learning does while an actuator saturates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SaturationPolicy {
    /// Freeze both networks' weights for the step (default).
    Freeze,
    /// Keep learning (the projection still bounds the weights).
    Learn,
}

/// How a wheel torque pair beyond `limits.wheel_torque` is brought within it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WheelSaturation {
    /// Each wheel clamped on its own ([`Config::paper`]: the paper's robot and every result measured
    /// on it). A large turning demand then takes both wheels to opposite limits and leaves no forward
    /// force.
    PerWheel,
    /// Both wheels scaled by one factor, so the force and the yaw torque keep their ratio
    /// ([`Config::for_arm`]: every other robot). On the paper's robot's one-hour fault soak it made the
    /// odometry-dominated errors about five times larger (docs/results.md), so the paper's
    /// configuration keeps `PerWheel`.
    Proportional,
}

/// The smaller finite, positive `effort` of the two wheel joints (N m at the wheel: the drive's
/// rated torque), or None when the description rates neither wheel.
pub fn rated_wheel_torque(wheels: &[model::ArmJoint; 2]) -> Option<f64> {
    wheels
        .iter()
        .map(|w| w.effort)
        .filter(|e| e.is_finite() && *e > 0.0)
        .reduce(f64::min)
}

/// What the arm receives while a fault is active.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SafeArm {
    /// Zero effort.
    Zero,
    /// Gravity holding effort Gbar_r(q) at the last sane configuration (zero if not finite), clamped.
    Hold,
}

/// Fault detection thresholds and the recovery rule.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultConfig<T> {
    /// A period longer than `overrun * period` is an overrun.
    pub overrun: T,
    /// A period longer than `jump * period` is a clock jump.
    pub jump: T,
    /// A period shorter than `early * period` (but > 0) is treated as a stalled clock.
    pub early: T,
    /// Safety factor on the largest encoder increment the motors can produce in one period.
    pub encoder_margin: T,
    /// Allowed excursion beyond the arm position limits, rad or m.
    pub arm_margin: T,
    /// Consecutive sane samples needed after a fault before control resumes.
    pub recovery_samples: u32,
    /// Arm command during a fault.
    pub safe_arm: SafeArm,
    /// A wheel counter that does not move while the other wheel's count says its rim should move faster
    /// than `stale_fraction * limits.v_command` is a frozen encoder (code `EncoderStale`).
    pub stale_fraction: T,
    /// After a fault (not the start-up), the command blends from the safe command to the law's over this
    /// time, s, and the networks do not learn meanwhile (bumpless resumption); 0 resumes at once.
    pub resume_time: T,
    /// A sample fault (a bad sample, a clock fault, an overrun) that comes once the law has run keeps the
    /// law's last command for up to this time, s, before the safe command: the robot keeps its motion
    /// through a short fault, so the predicted odometry stays right and resumption is smooth.
    pub hold_time: T,
    /// An arm reading repeated to the bit right after a period in which the joint moved faster than this speed, rad/s or
    /// m/s, is a stuck sensor (code `ArmStale`); it must exceed the sensor's resolution per period.
    pub arm_stale_speed: T,
    /// An arm reading beyond its limits plus `arm_margin`, but by at most this much more (rad or m), is
    /// still trusted when it is finite and rate-consistent with the previous reading: the law runs and
    /// drives the joint back into its range instead of stopping for good.
    pub arm_recover_band: T,
    /// The stuck-sensor residual's effort allowance, as a fraction of each joint's effort limit: the
    /// friction, coupling and model error that may hold a joint still against the applied effort.
    pub arm_residual_effort: T,
    /// Resolution of the arm position sensors, rad or m: a reading repeated to the bit while the applied
    /// effort, less the allowance, predicts more motion than this is a stuck sensor (code `ArmStale`).
    pub arm_resolution: T,
}

/// Bounds of the paper's stability proof, for the runtime ultimate bound (73).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MonitorBounds<T> {
    /// W_M >= ||W||_F of the ideal weights.
    pub w_ideal: T,
    /// eps_N, bound of the NN approximation error.
    pub eps: T,
    /// tau_N, bound of the disturbance.
    pub tau_d: T,
    /// Evaluate V4 (one mass-matrix evaluation per step).
    pub enabled: bool,
}

/// Encoder and state-estimation settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EstimatorConfig<T> {
    /// Encoder counts per wheel turn (ppr * quadrature * gear), counting the wheel joint angle phi.
    pub counts_per_turn: T,
    /// Time constant of the first-order velocity filters (wheels and arm), s; 0 disables filtering.
    pub velocity_filter: T,
    /// Time constant of the filtered derivative of e_c, s.
    pub derivative_filter: T,
    /// Initial estimated pose (x, y, theta) of the axle midpoint.
    pub initial_pose: [T; 3],
    /// Gain of an accepted absolute pose fix on the position estimate, in (0, 1]
    /// ([`crate::pose_fix`]).
    pub pose_fix_gain: T,
    /// Gain of an accepted pose fix on the heading estimate, in (0, 1].
    pub pose_fix_heading_gain: T,
    /// A pose fix whose position differs from the estimate by more than this, m, is an outlier.
    pub pose_fix_gate: T,
    /// A pose fix whose heading differs from the estimate by more than this, rad, is an outlier.
    pub pose_fix_heading_gate: T,
    /// Consecutive outliers that agree with each other (within the gates) after which the estimate,
    /// not the fixes, is taken to be wrong and the fixes are fused again.
    pub pose_fix_confirm: u32,
    /// Oldest pose fix the estimator can still place in its pose history, s of latency.
    pub pose_fix_max_latency: T,
}

/// The whole configuration of a controller with NA arm joints.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config<T, const NA: usize> {
    /// Nominal control period, s (100 Hz: 0.01).
    pub period: T,
    /// Control law.
    pub mode: Mode,
    /// Gains.
    pub gains: Gains<T, NA>,
    /// Reference trajectory.
    pub reference: ReferenceConfig<T, NA>,
    /// Vehicle network (outputs 2).
    pub nn_vehicle: NnConfig<T>,
    /// Arm network (outputs NA).
    pub nn_arm: NnConfig<T>,
    /// Learning while saturated.
    pub saturation: SaturationPolicy,
    /// How a wheel torque pair beyond its limit is limited.
    pub wheel_saturation: WheelSaturation,
    /// Wheel motor.
    pub motor: MotorModel<T>,
    /// Limits.
    pub limits: Limits<T, NA>,
    /// Encoder and filters.
    pub estimator: EstimatorConfig<T>,
    /// Fault thresholds.
    pub faults: FaultConfig<T>,
    /// Monitor bounds.
    pub monitor: MonitorBounds<T>,
    /// Gravity feedforward for the modes without the nominal model (feedback, NN): taubar += Gbar(q),
    /// the generated model's reduced gravity vector at the estimated configuration. An arm carrying its
    /// own weight needs it: the feedback term k5 r alone holds a load torque G only at an error r = G / k5,
    /// and a network would have to learn the whole of G. Off in [`Config::paper`] (the paper's law has no
    /// model term), on in [`Config::for_arm`]. The computed-torque modes include Gbar already.
    pub gravity_feedforward: bool,
}

impl<T: RealField + Copy, const NA: usize> Config<T, NA> {
    /// The paper's section 5: k1 = 10, k2 = 5, k3 = 5, k4 = diag(40, 40), k5 = diag(10, ..), k6 = 1,
    /// Lambda = diag(5, ..), 100 Hz, v_r = 1 m/s, omega_r = (-1 + 6 sin(0.0139 t)) deg/s, arm joint j
    /// q_d = sin(0.698 t + j pi/2) (sin, cos, ...), 18-18-2 networks, motor as [`MotorModel::paper`],
    /// 600 ppr x 4 (quadrature) x gear encoders. The robot starts at the reference start (the origin).
    pub fn paper() -> Self {
        let deg = core::f64::consts::PI / 180.0;
        let motor = MotorModel::<T>::paper();
        let zero = T::zero();
        let arm = core::array::from_fn(|j| Sinusoid {
            bias: zero,
            amp: T::one(),
            freq: lit(0.698),
            phase: lit(core::f64::consts::FRAC_PI_2 * j as f64),
        });
        Self {
            period: lit(0.01),
            mode: Mode::Neural,
            gains: Gains {
                k1: lit(10.0),
                k2: lit(5.0),
                k3: lit(5.0),
                k4: [lit(40.0); 2],
                k5: [lit(10.0); NA],
                k6: T::one(),
                lambda: [lit(5.0); NA],
            },
            reference: ReferenceConfig {
                start: [zero; 3],
                v: Sinusoid {
                    bias: T::one(),
                    amp: zero,
                    freq: zero,
                    phase: zero,
                },
                omega: Sinusoid {
                    bias: lit(-deg),
                    amp: lit(6.0 * deg),
                    freq: lit(0.0139),
                    phase: zero,
                },
                arm,
            },
            nn_vehicle: NnConfig::paper_vehicle(),
            nn_arm: NnConfig::paper_arm(),
            saturation: SaturationPolicy::Freeze,
            wheel_saturation: WheelSaturation::PerWheel,
            motor,
            limits: Limits {
                wheel_torque: motor.gear_ratio * motor.stall_torque(),
                arm_effort: [lit(20.0); NA],
                duty: T::one(),
                v_command: lit(2.0),
                omega_command: lit(4.0),
                arm_position: [(lit(-core::f64::consts::PI), lit(core::f64::consts::PI)); NA],
                arm_speed: lit(20.0),
                arm_velocity: [lit(f64::INFINITY); NA],
                traction_acceleration: lit(9.81),
            },
            estimator: EstimatorConfig {
                counts_per_turn: lit::<T>(600.0 * 4.0) * motor.gear_ratio,
                velocity_filter: lit(0.02),
                derivative_filter: lit(0.05),
                initial_pose: [zero; 3],
                pose_fix_gain: lit(0.2),
                pose_fix_heading_gain: lit(0.2),
                pose_fix_gate: lit(0.1),
                pose_fix_heading_gate: lit(0.1),
                pose_fix_confirm: 3,
                pose_fix_max_latency: lit(0.3),
            },
            faults: FaultConfig {
                overrun: lit(1.5),
                jump: lit(10.0),
                early: lit(0.5),
                encoder_margin: lit(1.5),
                arm_margin: lit(0.1),
                recovery_samples: 3,
                safe_arm: SafeArm::Hold,
                stale_fraction: lit(0.05),
                resume_time: lit(0.2),
                hold_time: lit(0.25),
                arm_stale_speed: lit(0.2),
                arm_recover_band: lit(0.5),
                arm_residual_effort: lit(0.02),
                arm_resolution: lit(1e-3),
            },
            monitor: MonitorBounds {
                w_ideal: lit(10.0),
                eps: lit(0.5),
                tau_d: lit(0.5),
                enabled: true,
            },
            gravity_feedforward: false,
        }
    }

    /// The paper's configuration sized from a robot's arm (`ARM_JOINTS` of its generated module), for a
    /// robot other than the paper's: every gain, filter, period and fault threshold of [`Config::paper`],
    /// with per joint j
    /// - the effort limit |tau_j| <= `effort` of the URDF (N m, or N for a prismatic joint), the
    ///   paper's 20 where the URDF gives none;
    /// - the position limits (`lower`, `upper`) of the URDF, or +-1e6 for a continuous joint (none);
    /// - the reference q_d,j(t) = c_j + a_j sin(0.698 t + j pi/2) of the paper's frequency, centred in
    ///   the joint's range, c_j = (lower + upper) / 2 (0 when unbounded), with amplitude
    ///   a_j = min(a_max, (upper - lower) / 4, velocity / (2 * 0.698)), a_max = 1 rad as in the paper
    ///   (0.1 m for a prismatic joint), so the reference stays in the middle half of the range and
    ///   below half the joint's velocity limit;
    /// - k5_j = 10 and lambda_j = 5 as in the paper;
    ///
    /// and networks of the paper's input signals (10 + 4 NA and 8 + 5 NA inputs, at most
    /// [`crate::nn::input_capacity`]`(NA)`) with L = [`crate::nn::hidden_units`]`(NA)` =
    /// clamp(18 + 6 (NA - 2), 18, 48) hidden units (48 from 7 arm joints on: the vehicle network has
    /// to represent the arm's reaction on the base as well as the friction), and the gravity feedforward on.
    pub fn for_arm(joints: &[model::ArmJoint; NA]) -> Self {
        let mut c = Self::paper();
        let freq = 0.698_f64;
        for (j, a) in joints.iter().enumerate() {
            let prismatic = a.kind == model::JointKind::Prismatic;
            let bounded = a.lower.is_finite() && a.upper.is_finite() && a.lower < a.upper;
            let (lo, hi) = if bounded {
                (a.lower, a.upper)
            } else {
                (-1e6, 1e6)
            };
            let centre = if bounded { 0.5 * (lo + hi) } else { 0.0 };
            let mut amp: f64 = if prismatic { 0.1 } else { 1.0 };
            if bounded {
                amp = amp.min(0.25 * (hi - lo));
            }
            if a.velocity.is_finite() && a.velocity > 0.0 {
                amp = amp.min(0.5 * a.velocity / freq);
            }
            if let Some(lim) = c.limits.arm_position.get_mut(j) {
                *lim = (lit(lo), lit(hi));
            }
            if let Some(e) = c.limits.arm_effort.get_mut(j)
                && a.effort.is_finite()
                && a.effort > 0.0
            {
                *e = lit(a.effort);
            }
            if let Some(v) = c.limits.arm_velocity.get_mut(j)
                && a.velocity.is_finite()
                && a.velocity > 0.0
            {
                *v = lit(a.velocity);
            }
            if let Some(r) = c.reference.arm.get_mut(j) {
                r.bias = lit(centre);
                r.amp = lit(amp);
            }
        }
        let hidden = crate::nn::hidden_units(NA);
        c.nn_vehicle.hidden = hidden;
        c.nn_arm.hidden = hidden;
        c.gravity_feedforward = true;
        c.wheel_saturation = WheelSaturation::Proportional;
        c
    }

    /// [`Config::for_arm`] of a generated robot model (its `ARM_JOINTS`), with the arm gains scaled
    /// to the arm's inertia: k5_j = 10 s^-1 * max(Mbar_jj(q_c), 0.3), Mbar_jj the reduced mass matrix's
    /// diagonal (kg m^2, or kg for a prismatic joint) at the centre q_c of the arm references. The
    /// paper's k5 = 10 on its 1 kg m^2 links is a bandwidth k5 / Mbar_jj of about 10 s^-1; a real arm's
    /// joints differ by three orders of magnitude (a lifting torso of 30 kg, a wrist of 0.005 kg m^2),
    /// so one k5 for all would leave the heavy joints sagging and make the light ones ring at 1 kHz.
    /// The floor keeps the light joints' loop from losing to friction. The wheel torque limit is the
    /// smaller of the motor's stall torque at the wheel and the wheel joints' URDF `effort`
    /// ([`Config::with_wheel_efforts`]). Fails when the model's joint count differs from NA or Mbar
    /// is not finite there.
    pub fn for_robot<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize>(
        model: &D,
    ) -> Result<Self, Error>
    where
        D: model::Dynamics<T, NQ, NV, NU, NC>,
    {
        let joints: &[model::ArmJoint; NA] =
            D::ARM_JOINTS.try_into().map_err(|_| Error::Dimensions {
                model: D::NAME,
                nq: NQ,
                nv: NV,
                nu: NU,
                na: NA,
            })?;
        let mut c = Self::for_arm(joints).with_wheel_efforts(&D::WHEEL_JOINTS);
        let q = nalgebra::SVector::<T, NQ>::from_fn(|i, _| {
            i.checked_sub(3)
                .and_then(|j| c.reference.arm.get(j))
                .map_or(T::zero(), |r| r.bias)
        });
        let m = model.reduced_mass_matrix(&q);
        for (j, k5) in c.gains.k5.iter_mut().enumerate() {
            let mjj = m.get((j + 2, j + 2)).copied().unwrap_or_else(T::zero);
            if !mjj.is_finite() {
                return Err(Error::Config {
                    field: "gains.k5",
                    problem: "the model's reduced mass matrix is not finite at the arm's centre",
                });
            }
            *k5 = lit::<T>(10.0) * mjj.max(lit(0.3));
        }
        Ok(c)
    }

    /// This configuration with `limits.wheel_torque` no larger than either wheel joint's `effort`
    /// (N m at the wheel, as `WHEEL_JOINTS` of a generated module gives it; an infinite effort, a
    /// URDF without one, leaves the limit alone). A robot's rated wheel torque bounds every command
    /// whatever motor model computes the duty.
    #[must_use]
    pub fn with_wheel_efforts(mut self, wheels: &[model::ArmJoint; 2]) -> Self {
        if let Some(e) = rated_wheel_torque(wheels) {
            self.limits.wheel_torque = self.limits.wheel_torque.min(lit(e));
        }
        self
    }

    /// Checks every field: finite, positive where a gain or limit, ordered limits, valid network sizes.
    pub fn validate(&self) -> Result<(), Error> {
        let pos = |field: &'static str, x: T| {
            if x.is_finite() && x > T::zero() {
                Ok(())
            } else {
                Err(Error::Config {
                    field,
                    problem: "must be finite and positive",
                })
            }
        };
        let nonneg = |field: &'static str, x: T| {
            if x.is_finite() && x >= T::zero() {
                Ok(())
            } else {
                Err(Error::Config {
                    field,
                    problem: "must be finite and non-negative",
                })
            }
        };
        // Positive, +inf standing for no limit; NaN is refused (it compares as nothing).
        let pos_or_inf = |field: &'static str, x: T| {
            if x.partial_cmp(&T::zero()) == Some(core::cmp::Ordering::Greater) {
                Ok(())
            } else {
                Err(Error::Config {
                    field,
                    problem: "must be positive (+inf for none)",
                })
            }
        };
        let finite = |field: &'static str, x: T| {
            if x.is_finite() {
                Ok(())
            } else {
                Err(Error::Config {
                    field,
                    problem: "must be finite",
                })
            }
        };
        let g = &self.gains;
        pos("period", self.period)?;
        pos("gains.k1", g.k1)?;
        pos("gains.k2", g.k2)?;
        pos("gains.k3", g.k3)?;
        g.k4.iter().try_for_each(|k| pos("gains.k4", *k))?;
        g.k5.iter().try_for_each(|k| pos("gains.k5", *k))?;
        nonneg("gains.k6", g.k6)?;
        g.lambda.iter().try_for_each(|k| pos("gains.lambda", *k))?;
        let r = &self.reference;
        r.start
            .iter()
            .try_for_each(|x| finite("reference.start", *x))?;
        for s in core::iter::once(&r.v)
            .chain(core::iter::once(&r.omega))
            .chain(r.arm.iter())
        {
            [s.bias, s.amp, s.freq, s.phase]
                .iter()
                .try_for_each(|x| finite("reference sinusoid", *x))?;
        }
        if !self.motor.is_valid() {
            return Err(Error::Config {
                field: "motor",
                problem: "parameters must be finite, positive, no-load speed above rated speed",
            });
        }
        let l = &self.limits;
        pos("limits.wheel_torque", l.wheel_torque)?;
        l.arm_effort
            .iter()
            .try_for_each(|x| pos("limits.arm_effort", *x))?;
        pos("limits.duty", l.duty)?;
        if l.duty > T::one() {
            return Err(Error::Config {
                field: "limits.duty",
                problem: "must not exceed 1",
            });
        }
        pos("limits.v_command", l.v_command)?;
        pos("limits.omega_command", l.omega_command)?;
        pos("limits.arm_speed", l.arm_speed)?;
        pos_or_inf("limits.traction_acceleration", l.traction_acceleration)?;
        l.arm_velocity
            .iter()
            .try_for_each(|v| pos_or_inf("limits.arm_velocity", *v))?;
        for (lo, hi) in &l.arm_position {
            finite("limits.arm_position", *lo)?;
            finite("limits.arm_position", *hi)?;
            if lo >= hi {
                return Err(Error::Config {
                    field: "limits.arm_position",
                    problem: "min must be below max",
                });
            }
        }
        let e = &self.estimator;
        pos("estimator.counts_per_turn", e.counts_per_turn)?;
        nonneg("estimator.velocity_filter", e.velocity_filter)?;
        nonneg("estimator.derivative_filter", e.derivative_filter)?;
        e.initial_pose
            .iter()
            .try_for_each(|x| finite("estimator.initial_pose", *x))?;
        for (field, g) in [
            ("estimator.pose_fix_gain", e.pose_fix_gain),
            ("estimator.pose_fix_heading_gain", e.pose_fix_heading_gain),
        ] {
            pos(field, g)?;
            if g > T::one() {
                return Err(Error::Config {
                    field,
                    problem: "must not exceed 1",
                });
            }
        }
        pos("estimator.pose_fix_gate", e.pose_fix_gate)?;
        pos("estimator.pose_fix_heading_gate", e.pose_fix_heading_gate)?;
        pos("estimator.pose_fix_max_latency", e.pose_fix_max_latency)?;
        let f = &self.faults;
        pos("faults.early", f.early)?;
        if !(f.early < T::one()
            && f.overrun > T::one()
            && f.jump >= f.overrun
            && f.jump.is_finite())
        {
            return Err(Error::Config {
                field: "faults",
                problem: "need early < 1 < overrun <= jump",
            });
        }
        pos("faults.encoder_margin", f.encoder_margin)?;
        nonneg("faults.arm_margin", f.arm_margin)?;
        pos("faults.stale_fraction", f.stale_fraction)?;
        nonneg("faults.resume_time", f.resume_time)?;
        nonneg("faults.hold_time", f.hold_time)?;
        pos("faults.arm_stale_speed", f.arm_stale_speed)?;
        nonneg("faults.arm_recover_band", f.arm_recover_band)?;
        pos("faults.arm_residual_effort", f.arm_residual_effort)?;
        pos("faults.arm_resolution", f.arm_resolution)?;
        let m = &self.monitor;
        nonneg("monitor.w_ideal", m.w_ideal)?;
        nonneg("monitor.eps", m.eps)?;
        nonneg("monitor.tau_d", m.tau_d)?;
        self.nn_vehicle.validate("nn_vehicle", NA)?;
        self.nn_arm.validate("nn_arm", NA)?;
        Ok(())
    }
}
