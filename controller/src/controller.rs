//! The controller, one call per control period, readable top to bottom: [`Controller::step`] checks the
//! sample and updates the estimate, gates on the fault state, and runs the law of a healthy period:
//! kinematic law, velocity and arm errors, networks, model feedforward, torque mapping through Bbar,
//! actuator limits, learning and the Lyapunov monitor.
//!
//! The pieces it calls live in files named after them: [`build`] (construction and its checks),
//! [`estimator`] (sample checks, odometry, rate filters), [`fault_state`] (trip and recovery),
//! [`network_input`] (the networks' input vectors), [`torque`] (wheel-torque mapping and clamps),
//! [`safe_output`] (the command while a fault is active), and the telemetry in
//! [`crate::telemetry`].

mod arm_residual;
mod build;
mod estimator;
mod fault_state;
mod network_input;
mod safe_output;
mod torque;

use crate::config::{Config, SaturationPolicy, WheelSaturation};
use crate::faults::FaultCode;
use crate::hardware::{Commands, Hardware, Sensors};
use crate::kinematics::kinematic_law;
use crate::lit;
use crate::monitor;
use crate::nn::Rvfl;
use crate::pose_fix::{FixCounts, FixOutcome, PoseFix, PoseHistory};
use crate::reference::Reference;
use crate::telemetry::{StepOutput, Telemetry};
use estimator::{Estimator, low_pass};
use fault_state::FaultState;
use model::Dynamics;
use nalgebra::{RealField, SVector};
use network_input::{InputPlan, SignalValues, smooth_sign};
use torque::{
    achievable_acceleration, clamp_abs, head, scale_to_limit, solve_wheels, stack, traction_torque,
    wheel_block,
};

/// The NN-compensated tracking controller for a robot model D with NA arm joints, its two networks
/// sized for up to NI inputs and NH hidden units each.
///
/// Dimensions: NQ = 3 + NA, NV = NU = 2 + NA (checked by [`Controller::new`]). NI and NH are the
/// networks' storage, fixed at compile time so that the state holds no unused capacity: the paper's
/// networks for NA arm joints need NI = [`crate::nn::input_capacity`]`(NA)` and NH =
/// [`crate::nn::hidden_units`]`(NA)` (18 and 18 for the paper's robot), which
/// [`crate::controller_type!`] names for a generated robot module; a configuration that needs more is
/// refused by [`Controller::new`]. NH is a multiple of [`crate::nn::LANES`].
#[derive(Clone, Debug)]
pub struct Controller<
    T,
    D,
    const NQ: usize,
    const NV: usize,
    const NU: usize,
    const NC: usize,
    const NA: usize,
    const NI: usize,
    const NH: usize,
> {
    model: D,
    cfg: Config<T, NA>,
    reference: Reference<T, NA>,
    est: Estimator<T, NA>,
    /// Previous e_c and its filtered derivative.
    e_c_prev: Option<[T; 2]>,
    e_c_dot: [T; 2],
    nn_vehicle: Rvfl<T, 2, NI, NH>,
    nn_arm: Rvfl<T, NA, NI, NH>,
    /// The input configurations of the vehicle and the arm network, resolved once
    /// ([`network_input::InputPlan`]).
    input_plans: [InputPlan<T>; 2],
    fault: FaultState,
    /// Last configuration q at which the law ran (for the holding effort).
    hold_q: SVector<T, NQ>,
    /// Whether the law has run (a fault before that is the start-up, resumed without a ramp).
    law_ran: bool,
    /// The last safe command written, the start of the resumption ramp.
    safe_commands: Commands<T, NA>,
    /// Ramp steps: the law's steps after a fault still to blend, and the ramp's length.
    ramp: (u32, u32),
    /// The law's last command, held through the start of a sample fault.
    law_commands: Commands<T, NA>,
    /// Faulted steps on which `law_commands` has been held since the law last ran for `hold_time`.
    held: u32,
    /// Consecutive steps the law has run.
    streak: u32,
    /// The control periods in `faults.hold_time` and in `faults.resume_time`, and the ultimate
    /// bound of ||E|| ([`monitor::ultimate_bound`]): fixed by the configuration, so worked out once
    /// when the controller is built rather than at every step.
    hold_steps: u32,
    resume_steps: u32,
    e_bound: T,
    /// The stuck-arm-sensor residual ([`arm_residual`]).
    residual: arm_residual::ArmResidual<T, NA>,
    /// The recorded poses absolute pose fixes are fused against ([`crate::pose_fix`]).
    history: PoseHistory<T>,
}

impl<
    T,
    D,
    const NQ: usize,
    const NV: usize,
    const NU: usize,
    const NC: usize,
    const NA: usize,
    const NI: usize,
    const NH: usize,
> Controller<T, D, NQ, NV, NU, NC, NA, NI, NH>
where
    T: RealField + Copy,
    D: Dynamics<T, NQ, NV, NU, NC>,
{
    /// The configuration.
    pub fn config(&self) -> &Config<T, NA> {
        &self.cfg
    }
    /// The model.
    pub fn model(&self) -> &D {
        &self.model
    }
    /// The vehicle network.
    pub fn nn_vehicle(&self) -> &Rvfl<T, 2, NI, NH> {
        &self.nn_vehicle
    }
    /// The arm network.
    pub fn nn_arm(&self) -> &Rvfl<T, NA, NI, NH> {
        &self.nn_arm
    }
    /// Estimated pose of the axle midpoint.
    pub fn pose(&self) -> [T; 3] {
        self.est.odometry.pose
    }

    /// Fuses an absolute pose fix into the odometry estimate ([`crate::pose_fix`]: latency compensated
    /// against the recorded poses, outliers rejected); call it between steps, when the fix arrives.
    pub fn pose_fix(&mut self, fix: &PoseFix<T>) -> FixOutcome {
        self.history
            .fuse(fix, &mut self.est.odometry.pose, &self.cfg.estimator)
    }

    /// What the pose fixes given to [`Self::pose_fix`] became.
    pub fn pose_fix_counts(&self) -> FixCounts {
        self.history.counts()
    }

    /// Reads the hardware, steps, writes the commands: one control period.
    pub fn run_once(&mut self, hw: &mut impl Hardware<T, NA>) -> StepOutput<T, NA> {
        let s = hw.read();
        let out = self.step(&s);
        hw.write(&out.commands);
        out
    }

    /// One control period: checks the sample, updates the estimator, and either runs the law or writes the
    /// safe command. Recovery rule: after a fault, `faults.recovery_samples` consecutive sane samples are
    /// needed (the estimator runs on them, code `Recovering`) before the law runs again; the reference
    /// moves on by the nominal period while a command is held and is frozen while the safe command
    /// stops the robot, so the robot resumes from where it stopped. After a fault that
    /// came once the law had run, the command then blends linearly from the last safe command to the
    /// law's over `faults.resume_time` (n = ceil(resume_time / period) steps: u_k = u_safe +
    /// k / n (u_law - u_safe), k = 1..n) with the networks' learning frozen, so the command does not
    /// jump and the networks do not learn from the transient.
    ///
    /// A sample the estimator accepts is also checked by the stuck-sensor residual (`controller/arm_residual.rs`:
    /// code `ArmStale`), and the estimate is recorded for the pose fixes ([`Self::pose_fix`]).
    pub fn step(&mut self, sensors: &Sensors<T, NA>) -> StepOutput<T, NA> {
        self.step_monitored(sensors, true)
    }

    /// [`Self::step`], with the Lyapunov monitor's V4 (`telemetry.v4`, which needs the reduced mass
    /// matrix) evaluated only when `monitor` is true (and `monitor.enabled`); otherwise `telemetry.v4`
    /// is zero. V4 is telemetry only, so the commands, the learning and every other value are those
    /// of [`Self::step`]. For a caller that reads V4 on some steps only (the simulator logs a row
    /// every 1 / log_rate, 20 Hz by default): the mass matrix and the quadratic form were about 2 %
    /// of a simulated step.
    pub fn step_monitored(&mut self, sensors: &Sensors<T, NA>, monitor: bool) -> StepOutput<T, NA> {
        let mut out = StepOutput::zero();
        self.step_into(sensors, monitor, &mut out);
        out
    }

    /// [`Self::step_monitored`] written into `out` (whatever it held is replaced), for a caller that
    /// keeps one output across its steps: the output is built where it is read. Returned by value
    /// it was built inside the step and copied out twice (two memcpys of the whole output, about
    /// 130 instructions per simulated step).
    pub fn step_into(
        &mut self,
        sensors: &Sensors<T, NA>,
        monitor: bool,
        out: &mut StepOutput<T, NA>,
    ) {
        self.step_checked(sensors, monitor, out);
        self.residual.written(&out.commands);
        self.history.record(sensors.time, self.est.odometry.pose);
    }

    /// [`Self::step_into`] without its bookkeeping.
    fn step_checked(
        &mut self,
        sensors: &Sensors<T, NA>,
        monitor: bool,
        out: &mut StepOutput<T, NA>,
    ) {
        // The telemetry starts from zero only on the paths that write the safe command; the law
        // builds its own whole (a zeroed copy passed to it was set field by field and copied out).
        let time = if sensors.time.is_finite() {
            sensors.time
        } else {
            T::zero()
        };
        let dt = match self.est.ingest(sensors, &self.cfg) {
            Ok(dt) => dt,
            Err(code) => {
                self.fault.trip(code);
                *out = self.safe(Telemetry::at(time), code);
                return;
            }
        };
        let nu = stack::<T, NV, NA>(self.est.velocity, &self.est.arm_rate);
        if self.residual.check(
            &sensors.arm_positions,
            dt,
            self.law_ran,
            &self.model,
            &self.hold_q,
            &nu,
            self.est.wheel_speed,
            &self.cfg,
        ) {
            self.fault.trip(FaultCode::ArmStale);
            *out = self.safe(Telemetry::at(time), FaultCode::ArmStale);
            return;
        }
        if !self.fault.admit(self.cfg.faults.recovery_samples) {
            *out = self.safe(Telemetry::at(time), FaultCode::Recovering);
            return;
        }
        self.law(time, sensors, dt, monitor, out);
        if out.fault == FaultCode::None {
            self.law_ran = true;
            self.blend(&mut out.commands);
            self.law_commands = out.commands;
            // The hold is granted again only once the law has run for a whole hold time: a fault that
            // keeps coming back (a counter frozen for good) gets the safe command at once.
            self.streak = self.streak.saturating_add(1);
            if self.streak >= self.hold_steps {
                self.held = 0;
            }
        }
    }

    /// Applies the resumption ramp to the law's commands (see [`Self::step`]).
    fn blend(&mut self, c: &mut Commands<T, NA>) {
        let (left, n) = self.ramp;
        if left == 0 || n == 0 {
            return;
        }
        self.ramp.0 = left - 1;
        let a = lit::<T>(f64::from(n - left + 1)) / lit::<T>(f64::from(n));
        let from = &self.safe_commands;
        let lim = &self.cfg.limits;
        // Clamped again: the blend of two commands within a limit is within it, but its rounding may
        // not be.
        for (u, s) in c.wheel_duty.iter_mut().zip(from.wheel_duty.iter()) {
            *u = clamp_abs(*s + a * (*u - *s), lim.duty).0;
        }
        for ((u, s), l) in c
            .arm_effort
            .iter_mut()
            .zip(from.arm_effort.iter())
            .zip(lim.arm_effort.iter())
        {
            *u = clamp_abs(*s + a * (*u - *s), *l).0;
        }
    }

    /// Runs the law for a sane sample over the period dt.
    ///
    /// taubar = K E + W^T sigma(V^T x) [+ Mbar(q) nudot_d + Cbar(q, nu_d) nu_d + Gbar(q)] (the model
    /// term in the computed-torque modes; Gbar(q) alone with `gravity_feedforward`) with
    /// E = (e_c, r), K = blockdiag(k4, k5), nu_d = (v_c, qdot_rd + Lambda e_r) and
    /// nudot_d = (vdot_c, qddot_rd + Lambda edot_r); wheel torques solve Bbar_v tau_w = taubar_v (LU).
    fn law(
        &mut self,
        time: T,
        s: &Sensors<T, NA>,
        dt: T,
        monitor: bool,
        out: &mut StepOutput<T, NA>,
    ) {
        // Borrowed, not copied: the configuration holds both networks' settings (about 1 kB in f64).
        let cfg = &self.cfg;
        let monitor = monitor && cfg.monitor.enabled;
        let g = &cfg.gains;
        let lim = &cfg.limits;
        self.reference.advance(dt);
        let rs = self.reference.sample();
        let pose = self.est.odometry.pose;
        let velocity = self.est.velocity;
        let [v_r, w_r] = rs.velocity;
        let k = [g.k1, g.k2, g.k3];

        // Kinematic law, limited; a limited component has zero derivative.
        let kin = kinematic_law(&pose, &rs.pose, velocity, [v_r, w_r], rs.acceleration, k);
        let e = kin.e;
        let (vc0, cl0) = clamp_abs(kin.v_c[0], lim.v_command);
        let (vc1, cl1) = clamp_abs(kin.v_c[1], lim.omega_command);
        let v_c = [vc0, vc1];
        let mut v_c_dot = kin.v_c_dot;
        for (d, clamped) in v_c_dot.iter_mut().zip([cl0, cl1]) {
            if clamped {
                *d = T::zero();
            }
        }
        let e_c = [v_c[0] - velocity[0], v_c[1] - velocity[1]];
        if let Some(prev) = self.e_c_prev {
            for ((d, now), before) in self.e_c_dot.iter_mut().zip(e_c).zip(prev) {
                low_pass(d, (now - before) / dt, dt, cfg.estimator.derivative_filter);
            }
        }
        self.e_c_prev = Some(e_c);

        // Arm errors.
        let q_r = s.arm_positions;
        let e_r: [T; NA] = core::array::from_fn(|j| {
            rs.q.get(j)
                .zip(q_r.get(j))
                .map_or(T::zero(), |(a, b)| *a - *b)
        });
        let e_r_dot: [T; NA] = core::array::from_fn(|j| {
            rs.qd
                .get(j)
                .zip(self.est.arm_rate.get(j))
                .map_or(T::zero(), |(a, b)| *a - *b)
        });
        let lam = |j: usize| g.lambda.get(j).copied().unwrap_or_else(T::zero);
        // The desired joint rate qdot_rd + Lambda e_r, limited to the joint's rated speed
        // (`limits.arm_velocity`), and whether the limit holds it. Where it does not, the rate and
        // r = edot_r + Lambda e_r are exactly those of the unlimited law; a non-finite rate is left to
        // the final guard, as without the limit.
        let desired: [(T, bool); NA] = core::array::from_fn(|j| {
            let rate = rs
                .qd
                .get(j)
                .zip(e_r.get(j))
                .map_or(T::zero(), |(a, b)| *a + lam(j) * *b);
            let v = lim.arm_velocity.get(j).copied().unwrap_or_else(T::zero);
            match clamp_abs(rate, v) {
                (held, true) if rate.is_finite() => (held, true),
                _ => (rate, false),
            }
        });
        let r: [T; NA] =
            core::array::from_fn(|j| match (desired.get(j), self.est.arm_rate.get(j)) {
                (Some((rate, true)), Some(w)) => *rate - *w,
                _ => e_r_dot
                    .get(j)
                    .zip(e_r.get(j))
                    .map_or(T::zero(), |(d, x)| *d + lam(j) * *x),
            });

        // Configuration of the base frame: the axle midpoint sits at a in the base frame.
        let [ax, ay] = self.model.axle_offset();
        let (sn, cs) = kin.heading;
        let q = SVector::<T, NQ>::from_fn(|i, _| match i {
            0 => pose[0] - (cs * ax - sn * ay),
            1 => pose[1] - (sn * ax + cs * ay),
            2 => pose[2],
            _ => q_r.get(i - 3).copied().unwrap_or_else(T::zero),
        });

        // Networks.
        let mut nn_v = [T::zero(); 2];
        let mut nn_a = [T::zero(); NA];
        if cfg.mode.uses_nn() {
            let sig = SignalValues {
                vehicle: [
                    v_c,
                    v_c_dot,
                    e_c,
                    self.e_c_dot,
                    velocity,
                    self.est.wheel_speed.map(smooth_sign),
                ],
                arm: [
                    e_r,
                    e_r_dot,
                    r,
                    self.est.arm_rate,
                    rs.qd,
                    rs.qdd,
                    self.est.arm_rate.map(smooth_sign),
                ],
            };
            let [plan_v, plan_a] = &self.input_plans;
            let mut x = [T::zero(); NI];
            sig.fill_planned(plan_v, &mut x);
            nn_v = self.nn_vehicle.forward(&x);
            sig.fill_planned(plan_a, &mut x);
            nn_a = self.nn_arm.forward(&x);
        }

        // Reduced torque, feedback + networks + optional nominal model.
        let mut taubar = stack::<T, NV, NA>(
            [g.k4[0] * e_c[0] + nn_v[0], g.k4[1] * e_c[1] + nn_v[1]],
            &core::array::from_fn(|j| {
                let k5 = g.k5.get(j).copied().unwrap_or_else(T::zero);
                k5 * r.get(j).copied().unwrap_or_else(T::zero)
                    + nn_a.get(j).copied().unwrap_or_else(T::zero)
            }),
        );
        // Model terms at q, each evaluated once: Bbar serves the torque mapping, Mbar the monitor. The
        // computed-torque modes take their feedforward from the model's inverse dynamics; the other modes
        // need only Bbar (and Mbar when the monitor runs, Gbar with the gravity feedforward).
        let mut ff = SVector::<T, NV>::zeros();
        let (mbar, bbar) = if cfg.mode.uses_model() {
            let bbar = self.model.reduced_input_matrix(&q);
            let mbar = self.model.reduced_mass_matrix(&q);
            // A limited desired rate is constant: its derivative is zero (as for a limited v_c).
            let nu_d = stack::<T, NV, NA>(
                v_c,
                &core::array::from_fn(|j| desired.get(j).map_or(T::zero(), |(rate, _)| *rate)),
            );
            // The vehicle acceleration asked of the model is what the wheels can give: far from the
            // reference, with the wheels at their limit, the kinematic law's vdot_c asked for more, and
            // the arm's feedforward then countered a base acceleration that never came (arm7 at its
            // URDF 8 N m spun in place from (-5, -5) instead of converging). Nor more than the ground
            // takes: big13, 7 m off after a slip and turning at 3.9 rad/s, had vdot_c of hundreds of
            // m/s^2 when v_c left its limit, and its 2000 N m wheels were asked for 1 135 N m.
            let grip = traction_torque(&mbar, self.model.wheel_radius(), lim.traction_acceleration);
            let wheel_torque = if grip < lim.wheel_torque {
                grip
            } else {
                lim.wheel_torque
            };
            let nudot_d = stack::<T, NV, NA>(
                achievable_acceleration(v_c_dot, &bbar, &mbar, wheel_torque),
                &core::array::from_fn(|j| match desired.get(j) {
                    Some((_, true)) => T::zero(),
                    _ => rs
                        .qdd
                        .get(j)
                        .zip(e_r_dot.get(j))
                        .map_or(T::zero(), |(a, b)| *a + lam(j) * *b),
                }),
            );
            // The model's inverse dynamics tau_ff = Bbar^+ (Mbar nudot_d + Cbar(q, nu_d) nu_d + Gbar), Cbar
            // at nu_d; the feedforward enters taubar (and the telemetry) in reduced coordinates,
            // ff = Bbar tau_ff, which is Mbar nudot_d + Cbar nu_d + Gbar itself since Bbar is invertible
            // (checked in new).
            if let Some(tau_ff) = self.model.inverse_dynamics(&q, &nu_d, &nudot_d) {
                ff = bbar * tau_ff;
                if ff.iter().all(|x| x.is_finite()) {
                    taubar += ff;
                } else {
                    ff = SVector::zeros();
                }
            }
            (monitor.then_some(mbar), bbar)
        } else {
            if cfg.gravity_feedforward {
                let gbar = self.model.reduced_gravity_vector(&q);
                if gbar.iter().all(|x| x.is_finite()) {
                    ff = gbar;
                    taubar += ff;
                }
            }
            (
                monitor.then(|| self.model.reduced_mass_matrix(&q)),
                self.model.reduced_input_matrix(&q),
            )
        };

        // Torque mapping through Bbar = blockdiag(Bbar_v, I) (structure checked in new).
        let taubar_v = head(&taubar);
        let Some(tau_w) = wheel_block::<T, NV, NU>(&bbar).and_then(|b| solve_wheels(&b, taubar_v))
        else {
            self.fault.trip(FaultCode::SingularInput);
            *out = self.safe(Telemetry::at(time), FaultCode::SingularInput);
            return;
        };
        let mut saturated = false;
        let mut wheel_torque = [T::zero(); 2];
        let mut wheel_duty = [T::zero(); 2];
        // Proportional: both wheels scaled by one factor when either exceeds the limit, so a saturated
        // command still drives and turns in the proportion asked. Clamped wheel by wheel (below), a
        // large turning demand takes the whole limit with opposite signs and leaves no forward force.
        let tau_w = match cfg.wheel_saturation {
            WheelSaturation::Proportional => {
                let (t, scaled) = scale_to_limit(tau_w, lim.wheel_torque);
                saturated |= scaled;
                t
            }
            WheelSaturation::PerWheel => tau_w,
        };
        for (((tq, duty), t), w) in wheel_torque
            .iter_mut()
            .zip(wheel_duty.iter_mut())
            .zip(tau_w)
            .zip(self.est.wheel_speed)
        {
            let (tc, c1) = clamp_abs(t, lim.wheel_torque);
            let d = cfg.motor.duty_for_torque(tc, w);
            let (dc, c2) = clamp_abs(d, lim.duty);
            // The motor delivers less than asked when the duty clamps: report the torque it can give.
            *tq = if c2 {
                cfg.motor.torque_for_duty(dc, w)
            } else {
                tc
            };
            *duty = dc;
            saturated |= c1 || c2 || (d.abs() >= T::one());
        }
        // Joint by joint from its index: an iterator over the matrix's entries skipping the vehicle
        // part compiled to a loop with an out-of-line `nth` call and spilled registers around it
        // (about 100 instructions per step for the paper's robot).
        let mut arm_effort = [T::zero(); NA];
        for (j, (out, l)) in arm_effort.iter_mut().zip(lim.arm_effort.iter()).enumerate() {
            let (v, c) = clamp_abs(taubar.get(j + 2).copied().unwrap_or_else(T::zero), *l);
            *out = v;
            saturated |= c;
        }

        // Learning with the e-modification, frozen while saturated unless configured otherwise.
        let big_e = stack::<T, NV, NA>(e_c, &r);
        let e_norm = big_e.norm();
        let learning = cfg.mode.uses_nn()
            && (!saturated || cfg.saturation == SaturationPolicy::Learn)
            && self.ramp.0 == 0;
        if learning {
            self.nn_vehicle.update(&e_c, e_norm, g.k6, dt);
            self.nn_arm.update(&r, e_norm, g.k6, dt);
        }

        let v4 = match mbar {
            Some(m) if monitor => monitor::v4_reduced(&m, &e, kin.heading_error.1, &big_e, g.k2),
            _ => T::zero(),
        };
        // The output is built whole, in place, and sanitised there.
        *out = StepOutput {
            commands: Commands {
                wheel_duty,
                arm_effort,
            },
            telemetry: Telemetry {
                time,
                reference_time: rs.time,
                reference_pose: rs.pose,
                pose,
                velocity,
                e,
                v_c,
                v_c_dot,
                e_c,
                arm_reference: rs.q,
                e_r,
                r,
                nn_vehicle: nn_v,
                nn_arm: nn_a,
                feedforward_vehicle: head(&ff),
                feedforward_arm: core::array::from_fn(|j| {
                    ff.get(j + 2).copied().unwrap_or_else(T::zero)
                }),
                taubar_v,
                wheel_torque,
                wheel_speed: self.est.wheel_speed,
                weight_norms: [self.nn_vehicle.weight_norm(), self.nn_arm.weight_norm()],
                e_norm,
                v4,
                e_bound: self.e_bound,
                saturated,
                learning,
            },
            fault: FaultCode::None,
        };

        // Final guard: a non-finite internal value never reaches the actuators.
        let finite = wheel_duty
            .iter()
            .chain(arm_effort.iter())
            .all(|x| x.is_finite())
            && e_norm.is_finite();
        if !finite {
            self.nn_vehicle.reset();
            self.nn_arm.reset();
            self.fault.trip(FaultCode::NonFiniteState);
            *out = self.safe(out.telemetry, FaultCode::NonFiniteState);
            return;
        }
        self.hold_q = q;
        out.telemetry.sanitize();
    }

    /// The safe command of a faulted period ([`safe_output`]), with the telemetry of what the
    /// controller still knows: the estimate, the frozen reference and the network norms. Once the law
    /// has run, a sample fault ([`FaultCode::holds`]) first keeps the law's last command for
    /// `faults.hold_time`; the resumption ramp is armed and the e_c derivative restarts (its last value
    /// is stale).
    fn safe(&mut self, mut tel: Telemetry<T, NA>, fault: FaultCode) -> StepOutput<T, NA> {
        self.streak = 0;
        let hold = self.law_ran && fault.holds() && self.held < self.hold_steps;
        if self.law_ran {
            let n = self.resume_steps;
            self.ramp = (n, n);
            self.e_c_prev = None;
        }
        let arm_effort = safe_output::arm_effort::<T, D, NQ, NV, NU, NC, NA>(
            &self.model,
            &self.hold_q,
            &self.cfg,
        );
        tel.pose = self.est.odometry.pose;
        tel.velocity = self.est.velocity;
        tel.wheel_speed = self.est.wheel_speed;
        let rs = self.reference.sample();
        tel.reference_time = rs.time;
        tel.reference_pose = rs.pose;
        tel.arm_reference = rs.q;
        tel.weight_norms = [self.nn_vehicle.weight_norm(), self.nn_arm.weight_norm()];
        tel.e_bound = self.e_bound;
        let mut out = safe_output::output(arm_effort, tel, fault);
        if hold {
            // The robot keeps moving under the held command, so the reference moves on with it, by the
            // nominal period (the sample's own time stamp may be the fault).
            self.reference.advance(self.cfg.period);
            let rs = self.reference.sample();
            out.telemetry.reference_time = rs.time;
            out.telemetry.reference_pose = rs.pose;
            out.telemetry.arm_reference = rs.q;
            out.commands = self.law_commands;
            self.held += 1;
        }
        self.safe_commands = out.commands;
        out
    }
}

/// The number of control periods in `time`, rounded up (at most 10^6).
fn periods<T: RealField + Copy>(time: T, period: T) -> u32 {
    let n: f64 = nalgebra::try_convert((time / period).ceil()).unwrap_or(0.0);
    n.clamp(0.0, 1e6) as u32
}
