//! Runs a scenario: for each controller variant, the controller drives the plant through `SimHardware`.
//!
//! Timing: the controller runs at `controller_rate`; after each `Controller::run_once` (read sensors at
//! t_k, compute, write commands) the plant integrates one control period at `plant_rate` with the commands
//! held (zero-order hold). Metrics use every control step; the log keeps one row per `1 / log_rate`.
//!
//! Injected faults ([`super::faults`]) act through an [`Injector`]: at each control step it corrupts the
//! sample before the controller reads it, makes the controller miss the period (overrun: the commands
//! stay applied), sets the hardware's actuator faults and swaps the plant's model for one carrying the
//! active payloads. Each run reports the per-fault metrics of [`super::fault_metrics`].

use super::disturbance::Disturbance;
use super::error::Error;
use super::fault_metrics::{self, FaultReport, SKIPPED, StepRecord};
use super::faults;
use super::friction::{Friction, FrictionParams};
use super::hardware::{SensorConfig, SimHardware};
use super::injector::Injector;
use super::metrics::{Accumulator, Metrics, wrap_angle};
use super::plant::Plant;
use super::scenario::{RunSpec, Scenario, SinusoidSpec, mode_name, parse_mode};
use crate::config::Mode;
use crate::hardware::{Commands, Hardware, MotorModel};
use crate::{Config, Controller, FaultCode};
use model::Dynamics;
use nalgebra::SVector;

/// One logged instant of a run.
///
/// The parts whose length depends on the robot (the arm's NA entries, the NU torques, the NV friction
/// forces, the 2 + NA network outputs) share one buffer, read through the methods below: a vector
/// each made six allocations a row, about 40 % of a run logged at every control step.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Sensor time, s.
    pub t: f64,
    /// Reference pose of the axle midpoint (x, y, theta).
    pub reference: [f64; 3],
    /// True pose of the axle midpoint.
    pub pose: [f64; 3],
    /// Odometry estimate of the axle midpoint pose.
    pub estimate: [f64; 3],
    /// Position error, m, and heading error, rad.
    pub errors: [f64; 2],
    /// Velocity error e_c = (v_c - v, omega_c - omega) from the controller.
    pub e_c: [f64; 2],
    /// ||W1||_F, ||W2||_F.
    pub weight_norms: [f64; 2],
    /// V4, ||E|| and its ultimate bound.
    pub lyapunov: [f64; 3],
    /// Fault code.
    pub fault: u8,
    /// NA, NU and NV: where each part of `parts` ends.
    lens: [usize; 3],
    /// q_rd (NA), q_r (NA), r (NA), the torques (NU), the friction (NV), the network outputs (2 + NA).
    parts: Vec<f64>,
}

impl Row {
    /// A row with empty arm, torque, friction and network parts, to be filled by [`Row::with_parts`].
    fn new(t: f64) -> Self {
        Self {
            t,
            reference: [0.0; 3],
            pose: [0.0; 3],
            estimate: [0.0; 3],
            errors: [0.0; 2],
            e_c: [0.0; 2],
            weight_norms: [0.0; 2],
            lyapunov: [0.0; 3],
            fault: 0,
            lens: [0; 3],
            parts: Vec::new(),
        }
    }

    /// The row with its robot-sized parts: q_rd, q_r and r (NA each), the torques (NU), the friction
    /// (NV) and the network outputs (vehicle 2, then arm NA). `arm` and `r` are cut or padded with
    /// zeros to `arm_reference`'s length.
    fn with_parts(
        mut self,
        arm_reference: &[f64],
        arm: impl IntoIterator<Item = f64>,
        r: &[f64],
        torque: impl IntoIterator<Item = f64>,
        friction: impl IntoIterator<Item = f64>,
        nn: impl IntoIterator<Item = f64>,
    ) -> Self {
        let na = arm_reference.len();
        // 6 NA + 6 entries where NU = NV = 2 + NA (every simulated robot), with room to spare.
        let mut parts = Vec::with_capacity(6 * na + 16);
        parts.extend_from_slice(arm_reference);
        parts.extend(arm.into_iter().chain(core::iter::repeat(0.0)).take(na));
        parts.extend(r.iter().copied().chain(core::iter::repeat(0.0)).take(na));
        let before = parts.len();
        parts.extend(torque);
        let nu = parts.len() - before;
        parts.extend(friction);
        let nv = parts.len() - before - nu;
        parts.extend(nn);
        self.lens = [na, nu, nv];
        self.parts = parts;
        self
    }

    /// Part `k` of `parts` (in the order of [`Row::with_parts`]).
    fn part(&self, k: usize) -> &[f64] {
        let [na, nu, nv] = self.lens;
        let ends = [
            na,
            2 * na,
            3 * na,
            3 * na + nu,
            3 * na + nu + nv,
            self.parts.len(),
        ];
        let start = if k == 0 { 0 } else { ends[k - 1] };
        &self.parts[start..ends[k]]
    }

    /// Desired arm positions q_rd, rad (NA).
    pub fn arm_reference(&self) -> &[f64] {
        self.part(0)
    }

    /// True arm positions, rad (NA).
    pub fn arm(&self) -> &[f64] {
        self.part(1)
    }

    /// Arm filtered error r (NA).
    pub fn r(&self) -> &[f64] {
        self.part(2)
    }

    /// Joint torques applied to the plant (right wheel, left wheel, arm), N m (NU).
    pub fn torque(&self) -> &[f64] {
        self.part(3)
    }

    /// Friction in reduced coordinates Bbar f (v: N, omega: N m, arm: N m) (NV).
    pub fn friction(&self) -> &[f64] {
        self.part(4)
    }

    /// Network outputs (vehicle 2, arm NA), reduced coordinates.
    pub fn nn(&self) -> &[f64] {
        self.part(5)
    }
}

/// The identification log of a run (`identification_log: true`): one row per control step, what a
/// robot's log holds, then the plant's truth (simulation only), in the CSV's column order: the sensor
/// time t_k (s); the measured q (NQ: the odometry pose and the arm position sensors, noise included);
/// the wheel angles from the encoder counters (right, left; rad, quantised, unwrapped); the
/// controller's velocity estimate (v, omega) and wheel rate estimates (right, left); the joint torques
/// (NU) the plant receives during the control period from t_k; the plant's true q (NQ) and nu (NV) at
/// t_k, its mean nudot (NV) over that period, (nu(t_k+1) - nu(t_k)) / period, and the friction (NU,
/// joint units) it applied in the period's last plant step. NV = NU (the plant's requirement).
///
/// The rows are stored flat, one buffer for the run, so that logging a control step allocates
/// nothing: with a vector per field the log took a third of an identification run's time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct IdentLog {
    nq: usize,
    nu: usize,
    data: Vec<f64>,
}

impl IdentLog {
    /// An empty log for NQ coordinates and NU inputs, with room for `rows` rows.
    pub fn new(nq: usize, nu: usize, rows: usize) -> Self {
        Self {
            nq,
            nu,
            data: Vec::with_capacity(rows * Self::width_of(nq, nu)),
        }
    }

    /// Values per row: t, q (NQ), 2 wheel angles, 4 rate estimates, tau (NU), q (NQ), nu, nudot and
    /// friction (NU each).
    pub const fn width_of(nq: usize, nu: usize) -> usize {
        1 + nq + 6 + nu + nq + 3 * nu
    }

    /// (NQ, NU).
    pub fn dims(&self) -> (usize, usize) {
        (self.nq, self.nu)
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.data.len() / Self::width_of(self.nq, self.nu)
    }

    /// Whether no row was logged.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// The rows, each in the column order above.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.data.chunks_exact(Self::width_of(self.nq, self.nu))
    }

    /// Appends one row from its parts (the lengths as the column order says; a row of another width
    /// would shift every later one, so it is checked).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn push(
        &mut self,
        t: f64,
        q_meas: &[f64],
        wheel_angles: [f64; 2],
        rates: [f64; 4],
        tau: &[f64],
        q_true: &[f64],
        nu_true: &[f64],
        nudot_true: impl Iterator<Item = f64>,
        friction_true: &[f64],
    ) {
        let before = self.data.len();
        self.data.push(t);
        self.data.extend_from_slice(q_meas);
        self.data.extend_from_slice(&wheel_angles);
        self.data.extend_from_slice(&rates);
        self.data.extend_from_slice(tau);
        self.data.extend_from_slice(q_true);
        self.data.extend_from_slice(nu_true);
        self.data.extend(nudot_true);
        self.data.extend_from_slice(friction_true);
        debug_assert_eq!(self.data.len() - before, Self::width_of(self.nq, self.nu));
    }
}

/// The result of one controller variant.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// Metrics.
    pub metrics: Metrics,
    /// Logged rows.
    pub rows: Vec<Row>,
    /// The injected faults' metrics and the command checks.
    pub faults: FaultReport,
    /// The identification log, every control step (empty unless the scenario asks for it).
    pub ident: IdentLog,
    /// The plant's parameters by name (`Params::NAMES`; empty for a numeric model), set by
    /// `sim_run!`.
    pub plant_params: Vec<(String, f64)>,
    /// The controller's nominal parameters by name, set by `sim_run!`.
    pub nominal_params: Vec<(String, f64)>,
}

/// A plant model carrying the given payloads (parameter name, added mass), or None when the robot has
/// no such parameter; see [`run_scenario_with`].
pub type PayloadModel<'a, D> = &'a (dyn Fn(&[(&str, f64)]) -> Option<D> + Sync);

pub use super::parallel::Progress;

/// Wheel motor of a scenario: the paper's, or an ideal torque source.
///
/// The ideal motor is the same DC-motor model with a 10^6 rad/s no-load speed, so duty maps to torque
/// linearly and the back-EMF term is negligible: the controller's torque reaches the wheels, as in the
/// paper's simulation. Its stall torque is the smaller `effort` of the two `wheels` (the URDF's rated
/// wheel torque, N m) where the description gives one, 2000 N m otherwise (the paper's robot, which
/// rates no joint).
pub fn motor(s: &Scenario, wheels: &[model::ArmJoint; 2]) -> MotorModel<f64> {
    if s.motor_kind() == "ideal" {
        // The ideal source's stall torque (rated x w_nl / (w_nl - w_rated) = 2 x rated) is the
        // wheels' URDF effort where the description rates them, 2000 N m otherwise.
        let stall = crate::config::rated_wheel_torque(wheels).unwrap_or(2000.0);
        MotorModel {
            rated_torque: 0.5 * stall,
            rated_speed: 5e5,
            supply_voltage: 24.0,
            no_load_speed: 1e6,
            gear_ratio: 1.0,
        }
    } else {
        MotorModel::with_gear_ratio(s.motor.gear_ratio)
    }
}

/// Encoder counts per wheel turn: pulses per turn x quadrature x gear (1 for the ideal motor).
pub fn counts_per_turn(s: &Scenario) -> f64 {
    let gear = if s.motor_kind() == "ideal" {
        1.0
    } else {
        s.motor.gear_ratio
    };
    s.sensors.encoder_ppr * s.sensors.quadrature * gear
}

/// The simulated sensors of scenario `s`: its encoder resolution and arm noise, the noise seeded from
/// the scenario's seed (offset so that it does not repeat the plant's or the networks' streams). The
/// simulator and the processor-in-the-loop host use this one definition, so both see the same samples.
pub fn sensor_config(s: &Scenario) -> SensorConfig {
    SensorConfig {
        counts_per_turn: counts_per_turn(s),
        arm_noise_std: s.sensors.arm_noise_std,
        seed: s.seed.wrapping_add(2000),
    }
}

/// A controller configuration the controller rejects, as a scenario error.
pub(crate) fn controller_error(e: crate::Error) -> Error {
    Error::Scenario {
        path: "scenario".into(),
        element: "controller".into(),
        problem: e.to_string(),
    }
}

fn arm_reference<const NA: usize>(
    s: &Scenario,
    base: &[crate::config::Sinusoid<f64>; NA],
) -> [crate::config::Sinusoid<f64>; NA] {
    core::array::from_fn(|j| {
        s.reference
            .arm
            .get(j)
            .map_or(base[j], |a: &SinusoidSpec| a.to_sinusoid(1.0))
    })
}

/// The configuration a scenario starts from: `Config::paper()` for the paper's robot, otherwise
/// `Config::for_robot` of the nominal model (its joints and inertias).
pub fn base_config<
    D,
    const NQ: usize,
    const NV: usize,
    const NU: usize,
    const NC: usize,
    const NA: usize,
>(
    s: &Scenario,
    model: &D,
) -> Result<Config<f64, NA>, Error>
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    if s.robot == "paper" {
        return Ok(Config::paper());
    }
    Config::for_robot(model).map_err(|e| Error::Scenario {
        path: "scenario".into(),
        element: "robot".into(),
        problem: format!(
            "robot '{}' ({} arm joints): {e}",
            s.robot,
            D::ARM_JOINTS.len()
        ),
    })
}

/// The controller configuration of a scenario for one variant: [`base_config`] with the scenario's
/// rates, reference, motor, encoders, start pose, seeds and controller overrides.
pub fn config<
    D,
    const NQ: usize,
    const NV: usize,
    const NU: usize,
    const NC: usize,
    const NA: usize,
>(
    s: &Scenario,
    mode: Mode,
    model: &D,
) -> Result<Config<f64, NA>, Error>
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    let deg = core::f64::consts::PI / 180.0;
    let mut c = base_config::<D, NQ, NV, NU, NC, NA>(s, model)?;
    c.mode = mode;
    c.period = 1.0 / s.controller_rate;
    let r = &s.reference;
    c.reference.start = [r.start[0], r.start[1], r.start[2] * deg];
    c.reference.v = r.v.to_sinusoid(1.0);
    c.reference.omega = r.omega_deg.to_sinusoid(deg);
    c.reference.arm = arm_reference::<NA>(s, &c.reference.arm);
    c.gravity_feedforward = s.gravity_feedforward();
    c.motor = motor(s, &D::WHEEL_JOINTS);
    c.limits.wheel_torque = c.motor.gear_ratio * c.motor.stall_torque();
    // The URDF's rated wheel torque bounds the commands of any motor model (the paper's too).
    c = c.with_wheel_efforts(&D::WHEEL_JOINTS);
    c.estimator.counts_per_turn = counts_per_turn(s);
    c.estimator.initial_pose = [s.start.x, s.start.y, s.start.theta_deg * deg];
    c.nn_vehicle.seed = s.seed.wrapping_mul(2).wrapping_add(1);
    c.nn_arm.seed = s.seed.wrapping_mul(2).wrapping_add(2);
    let k = &s.controller;
    let vec_into = |name: &str, v: &Option<Vec<f64>>, out: &mut [f64]| -> Result<(), Error> {
        if let Some(v) = v {
            if v.len() != out.len() {
                return Err(Error::Scenario {
                    path: "scenario".into(),
                    element: format!("controller.{name}"),
                    problem: format!("needs {} entries, got {}", out.len(), v.len()),
                });
            }
            out.copy_from_slice(v);
        }
        Ok(())
    };
    if let Some(x) = k.k1 {
        c.gains.k1 = x;
    }
    if let Some(x) = k.k2 {
        c.gains.k2 = x;
    }
    if let Some(x) = k.k3 {
        c.gains.k3 = x;
    }
    if let Some(x) = k.k6 {
        c.gains.k6 = x;
    }
    vec_into("k4", &k.k4, &mut c.gains.k4)?;
    vec_into("k5", &k.k5, &mut c.gains.k5)?;
    vec_into("lambda", &k.lambda, &mut c.gains.lambda)?;
    if let Some(f) = k.learning_rate {
        c.nn_vehicle.learning_rate = f;
        c.nn_arm.learning_rate = f;
    }
    if let Some(f) = k.vehicle_learning_rate {
        c.nn_vehicle.learning_rate = f;
    }
    if let Some(w) = k.w_max {
        c.nn_vehicle.w_max = w;
        c.nn_arm.w_max = w;
    }
    if let Some(x) = k.velocity_filter {
        c.estimator.velocity_filter = x;
    }
    if let Some(x) = k.v_command {
        c.limits.v_command = x;
    }
    if let Some(x) = k.omega_command {
        c.limits.omega_command = x;
    }
    if let Some(x) = k.traction_acceleration {
        c.limits.traction_acceleration = x;
    }
    Ok(c)
}

/// Runs every run of `s` (or the variants named in `variants` when given) with the nominal model in the
/// controller (its networks sized NI, NH: see [`crate::Controller`]) and `plant_model` in the plant. `progress` gets the run label and its fraction done.
/// A scenario with payload faults needs [`run_scenario_with`] (here no parameter can be changed).
pub fn run_scenario<
    D,
    const NQ: usize,
    const NV: usize,
    const NU: usize,
    const NC: usize,
    const NA: usize,
    const NI: usize,
    const NH: usize,
>(
    s: &Scenario,
    nominal: &D,
    plant_model: &D,
    variants: Option<&[String]>,
    progress: Progress<'_>,
) -> Result<Vec<RunResult>, Error>
where
    D: Dynamics<f64, NQ, NV, NU, NC> + Clone + Send + Sync,
{
    run_scenario_with::<D, NQ, NV, NU, NC, NA, NI, NH>(
        s,
        nominal,
        plant_model,
        &|_| None,
        variants,
        progress,
    )
}

/// [`run_scenario`] with `payload` building the plant model for a set of payload faults (the
/// `sim_run!` macro passes the robot's parameters by name).
pub fn run_scenario_with<
    D,
    const NQ: usize,
    const NV: usize,
    const NU: usize,
    const NC: usize,
    const NA: usize,
    const NI: usize,
    const NH: usize,
>(
    s: &Scenario,
    nominal: &D,
    plant_model: &D,
    payload: PayloadModel<'_, D>,
    variants: Option<&[String]>,
    progress: Progress<'_>,
) -> Result<Vec<RunResult>, Error>
where
    D: Dynamics<f64, NQ, NV, NU, NC> + Clone + Send + Sync,
{
    let specs: Vec<RunSpec> = match variants {
        Some(names) => names
            .iter()
            .map(|n| RunSpec {
                controller: n.clone(),
                label: None,
                k6: None,
                learning_rate: None,
            })
            .collect(),
        None => s.runs.iter().map(|r| r.spec()).collect(),
    };
    let mut modes = Vec::with_capacity(specs.len());
    for spec in &specs {
        modes.push(parse_mode(&spec.controller).ok_or_else(|| Error::Scenario {
            path: "command line".into(),
            element: "--controller".into(),
            problem: format!(
                "unknown controller '{}' (feedback, nn, computed_torque, computed_torque_nn)",
                spec.controller
            ),
        })?);
    }
    // The runs are independent (each builds its own plant, controller and seeded noise from the
    // scenario), so they go on parallel threads; the results are the sequential ones, in order.
    super::parallel::map(specs.len(), progress, &|i, progress| {
        run_one::<D, NQ, NV, NU, NC, NA, NI, NH>(
            s,
            modes[i],
            &specs[i],
            nominal,
            plant_model,
            payload,
            progress,
        )
    })
}

/// Builds the plant of a scenario: q0 places the axle midpoint at the start pose
/// (base origin = p_axle - R(theta) a) and the arm at `start.arm`, joints it does not list at
/// `arm_centre` (the centres of the controller's arm references), with the scenario's friction and
/// disturbance.
pub fn plant<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize>(
    s: &Scenario,
    model: D,
    arm_centre: &[f64],
) -> Result<Plant<D, NQ, NV, NU, NC>, Error>
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    let th = s.start.theta_deg.to_radians();
    let a = model.axle_offset();
    let (sn, cs) = th.sin_cos();
    let mut q0 = SVector::<f64, NQ>::zeros();
    q0[0] = s.start.x - (cs * a[0] - sn * a[1]);
    q0[1] = s.start.y - (sn * a[0] + cs * a[1]);
    q0[2] = th;
    for (k, v) in arm_centre.iter().enumerate().take(NQ.saturating_sub(3)) {
        q0[3 + k] = *v;
    }
    for (k, v) in s.start.arm.iter().enumerate().take(NQ.saturating_sub(3)) {
        q0[3 + k] = *v;
    }
    let mut p = Plant::new(model, q0)?;
    if let Some(f) = &s.friction {
        let fp = FrictionParams {
            a0: f.a0,
            a1: f.a1,
            a2: f.a2,
            viscous: f.viscous,
        };
        p = p.with_friction(Friction {
            params: [fp; NU],
            dead_band: f.dead_band,
        });
    }
    if let Some(d) = &s.disturbance {
        let amp: [f64; NV] = d
            .amplitude
            .as_slice()
            .try_into()
            .map_err(|_| Error::Scenario {
                path: "scenario".into(),
                element: "disturbance.amplitude".into(),
                problem: format!("needs NV = {NV} entries, got {}", d.amplitude.len()),
            })?;
        p = p.with_disturbance(Disturbance::seeded(
            amp,
            d.f_min,
            d.f_max,
            s.seed.wrapping_add(1000),
        ));
    }
    Ok(p)
}

fn run_one<
    D,
    const NQ: usize,
    const NV: usize,
    const NU: usize,
    const NC: usize,
    const NA: usize,
    const NI: usize,
    const NH: usize,
>(
    s: &Scenario,
    mode: Mode,
    spec: &RunSpec,
    nominal: &D,
    plant_model: &D,
    payload: PayloadModel<'_, D>,
    progress: Progress<'_>,
) -> Result<RunResult, Error>
where
    D: Dynamics<f64, NQ, NV, NU, NC> + Clone,
{
    let name = spec.label();
    let mut cfg = config::<D, NQ, NV, NU, NC, NA>(s, mode, nominal)?;
    if let Some(k6) = spec.k6 {
        cfg.gains.k6 = k6;
    }
    if let Some(f) = spec.learning_rate {
        cfg.nn_vehicle.learning_rate = f;
        cfg.nn_arm.learning_rate = f;
    }
    let mut ctrl = Controller::<f64, D, NQ, NV, NU, NC, NA, NI, NH>::new(nominal.clone(), cfg)
        .map_err(controller_error)?;
    let sensors = sensor_config(s);
    let mut hw: SimHardware<D, NQ, NV, NU, NC, NA> = SimHardware::new(
        plant(s, plant_model.clone(), &cfg.reference.arm.map(|a| a.bias))?,
        motor(s, &D::WHEEL_JOINTS),
        sensors,
        1.0 / s.plant_rate,
    )?;
    let period = cfg.period;
    let steps = (s.duration * s.controller_rate).round() as u64;
    let log_every = ((s.controller_rate / s.log_rate).round() as u64).max(1);
    let a = plant_model.axle_offset();
    let mut acc = Accumulator::new(name, s.duration);
    acc.m.variant = mode_name(mode).into();
    let mut rows = Vec::with_capacity((steps / log_every + 1) as usize);
    let where_ = std::path::Path::new("scenario");
    let schedule = s.fault_schedule(where_)?;
    faults::check_joints(&schedule, NA, where_)?;
    let mut inj = Injector::new(schedule, period);
    // A run with injected faults keeps per-step records (and the values only they read); the
    // schedule is fixed for the run.
    let recording = !inj.faults().is_empty();
    let mut records = Vec::with_capacity(if recording { steps as usize } else { 0 });
    let mut report = FaultReport::default();
    let mut last_commands: Option<Commands<f64, NA>> = None;
    let mut last_reference = [0.0; 3];
    let mut weights = 0.0;
    let lim = cfg.limits;
    let mut ident = IdentLog::new(
        NQ,
        NU,
        if s.identification_log {
            steps as usize
        } else {
            0
        },
    );
    // Encoder counters unwrapped across the i32 wrap, as a logger on the robot would.
    let mut counts: Option<([i32; 2], [i64; 2])> = None;
    let cpt = sensors.counts_per_turn;
    let mut pose_sensor = s
        .sensors
        .pose_fix
        .as_ref()
        .map(|p| super::pose_fix::PoseFixSensor::new(p, s.seed.wrapping_add(3000)));
    let mut delivered = 0u64;
    // The controller writes each step's output here (a returned output was copied out each step).
    let mut out = crate::StepOutput::zero();
    for k in 0..steps {
        // A run without injected faults never has one active: the injector is not consulted (the
        // hardware keeps the no-fault default it was built with, and no sample is corrupted).
        if recording {
            inj.begin_step(k);
            if inj.payload_changed() {
                let list: Vec<(&str, f64)> = inj.payloads().collect();
                let model = if list.is_empty() {
                    plant_model.clone()
                } else {
                    payload(&list).ok_or_else(|| Error::Scenario {
                        path: where_.into(),
                        element: "faults".into(),
                        problem: format!(
                            "robot '{}' has no parameter {} for a payload (a payload needs a robot \
                             generated with symbolic parameters and a link name it has)",
                            s.robot,
                            list.iter().map(|(p, _)| *p).collect::<Vec<_>>().join(", ")
                        ),
                    })?
                };
                hw.plant.model = model;
                // Re-setting the state drops the model terms the plant kept for the old model.
                let st = *hw.plant.state();
                hw.plant.set_state(st);
            }
            hw.faults = inj.actuators();
        }
        let st = *hw.plant.state();
        let (sn, cs) = st.q[2].sin_cos();
        let pose = [
            st.q[0] + cs * a[0] - sn * a[1],
            st.q[1] + sn * a[0] + cs * a[1],
            st.q[2],
        ];
        if recording && inj.skips() {
            // A missed period: no sample is read, no command written; the last commands stay applied.
            let ep = ((last_reference[0] - pose[0]).powi(2)
                + (last_reference[1] - pose[1]).powi(2))
            .sqrt();
            records.push(StepRecord {
                t: st.time,
                position_error: ep,
                code: SKIPPED,
                jump: 0.0,
                weights,
            });
            hw.advance(period)?;
            continue;
        }
        let mut sample = hw.read();
        if recording {
            inj.corrupt(&mut sample);
        }
        let wc = sample.wheel_counts;
        let unwrapped = match counts {
            None => wc.map(i64::from),
            Some((prev, acc)) => {
                core::array::from_fn(|i| acc[i] + i64::from(wc[i].wrapping_sub(prev[i])))
            }
        };
        counts = Some((wc, unwrapped));
        // V4 only where it is read: the logged rows, the last step (the final metrics) and every
        // step of a run with injected faults (a skipped last period leaves an earlier step's V4 as
        // the final one).
        let monitor = recording || k % log_every == 0 || k + 1 == steps;
        ctrl.step_into(&sample, monitor, &mut out);
        hw.write(&out.commands);
        if let Some(p) = pose_sensor.as_mut() {
            for fix in p.poll(st.time, period, pose) {
                ctrl.pose_fix(&fix);
                delivered += 1;
            }
        }
        let tel = &out.telemetry;
        let c = &out.commands;
        report.count(c, &lim);
        // The command jump, the last reference and the weights feed the per-fault records only.
        let mut jump = 0.0;
        if recording {
            jump = last_commands.map_or(0.0, |p| fault_metrics::command_jump(&p, c, &lim));
            last_commands = Some(*c);
            last_reference = tel.reference_pose;
            weights = tel.weight_norms[0].hypot(tel.weight_norms[1]);
        }
        // The controller's own q_rd at this instant (the same sinusoids at the same time).
        let arm_ref = tel.arm_reference;
        let arm_err = (0..NA)
            .map(|j| (arm_ref[j] - st.q[3 + j]).powi(2))
            .sum::<f64>()
            .sqrt();
        let ep = ((tel.reference_pose[0] - pose[0]).powi(2)
            + (tel.reference_pose[1] - pose[1]).powi(2))
        .sqrt();
        let eh = wrap_angle(tel.reference_pose[2] - pose[2]);
        if recording {
            records.push(StepRecord {
                t: st.time,
                position_error: ep,
                code: out.fault as u8,
                jump,
                weights,
            });
        }
        acc.m.steps += 1;
        // The start-up is the unbroken run of `Starting` and `Recovering` samples from the first
        // step; any other code, or one after the law first ran, is a fault.
        let starting = acc.m.steps == acc.m.startup_steps + 1
            && matches!(out.fault, FaultCode::Starting | FaultCode::Recovering);
        if out.fault == FaultCode::None {
            acc.add_errors(st.time, ep, eh, arm_err);
        } else if starting {
            acc.m.startup_steps += 1;
        } else {
            acc.m.fault_steps += 1;
        }
        let m = &mut acc.m;
        m.max_weight_norm_vehicle = m.max_weight_norm_vehicle.max(tel.weight_norms[0]);
        m.max_weight_norm_arm = m.max_weight_norm_arm.max(tel.weight_norms[1]);
        m.final_weight_norm_vehicle = tel.weight_norms[0];
        m.final_weight_norm_arm = tel.weight_norms[1];
        m.v4_final = tel.v4;
        m.e_norm_final = tel.e_norm;
        m.e_bound_final = tel.e_bound;
        m.max_constraint_residual = m
            .max_constraint_residual
            .max(hw.plant.constraint_residual().amax());
        if k % log_every == 0 {
            let q = st.q;
            let friction = hw.plant.model.reduced_input_matrix(&q) * hw.plant.friction_output();
            rows.push(
                Row {
                    reference: tel.reference_pose,
                    pose,
                    estimate: tel.pose,
                    errors: [ep, eh],
                    e_c: tel.e_c,
                    weight_norms: tel.weight_norms,
                    lyapunov: [tel.v4, tel.e_norm, tel.e_bound],
                    fault: out.fault as u8,
                    ..Row::new(st.time)
                }
                .with_parts(
                    &arm_ref,
                    (0..NA).map(|j| q[3 + j]),
                    &tel.r,
                    hw.applied_torque().iter().copied(),
                    friction.iter().copied(),
                    tel.nn_vehicle.iter().chain(tel.nn_arm.iter()).copied(),
                ),
            );
        }
        hw.advance(period)?;
        let tau = hw.applied_torque();
        m_peak(&mut acc.m, &tau);
        if s.identification_log {
            let after = hw.plant.state();
            let tel = &out.telemetry;
            let mut q_meas = [0.0; NQ];
            for (x, v) in q_meas
                .iter_mut()
                .zip(tel.pose.iter().chain(&sample.arm_positions))
            {
                *x = *v;
            }
            let turn = core::f64::consts::TAU / cpt;
            ident.push(
                st.time,
                &q_meas,
                unwrapped.map(|c| c as f64 * turn),
                [
                    tel.velocity[0],
                    tel.velocity[1],
                    tel.wheel_speed[0],
                    tel.wheel_speed[1],
                ],
                tau.as_slice(),
                st.q.as_slice(),
                st.nu.as_slice(),
                (after.nu - st.nu).iter().map(|d| d / period),
                hw.plant.friction_output().as_slice(),
            );
        }
        if k % 1000 == 0 {
            progress(name, k as f64 / steps as f64);
        }
    }
    report.faults = fault_metrics::compute(
        inj.faults(),
        inj.windows(),
        &records,
        period,
        plant_model.wheel_radius(),
        cfg.faults.recovery_samples,
        &|c| {
            FaultCode::from_u8(c)
                .map_or("skipped", FaultCode::name)
                .to_string()
        },
    );
    if pose_sensor.is_some() {
        let c = ctrl.pose_fix_counts();
        report.pose_fixes = Some(fault_metrics::PoseFixReport {
            delivered,
            fused: c.fused.into(),
            outliers: c.outliers.into(),
            dropped: u64::from(c.too_old) + u64::from(c.not_finite),
        });
    }
    progress(name, 1.0);
    Ok(RunResult {
        metrics: acc.finish(),
        rows,
        faults: report,
        ident,
        plant_params: Vec::new(),
        nominal_params: Vec::new(),
    })
}

fn m_peak<const NU: usize>(m: &mut Metrics, tau: &SVector<f64, NU>) {
    for (i, t) in tau.iter().enumerate() {
        if i < 2 {
            m.peak_wheel_torque = m.peak_wheel_torque.max(t.abs());
        } else {
            m.peak_arm_effort = m.peak_arm_effort.max(t.abs());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Row, RunResult};
    use crate::sim::output;

    /// Each robot-sized part of a row (NA = 2, NU = NV = 4) reads back as given, and every value lands
    /// in the CSV column its header names: the parts share one buffer, so an off-by-one in its bounds
    /// would hand a plot the wrong series or move a column.
    #[test]
    fn row_parts_land_in_their_named_columns() {
        let row = Row {
            reference: [1.0, 2.0, 3.0],
            pose: [4.0, 5.0, 6.0],
            estimate: [7.0, 8.0, 9.0],
            errors: [10.0, 11.0],
            e_c: [12.0, 13.0],
            weight_norms: [14.0, 15.0],
            lyapunov: [16.0, 17.0, 18.0],
            fault: 3,
            ..Row::new(0.5)
        }
        .with_parts(
            &[20.0, 21.0],
            [22.0, 23.0, 99.0],
            &[24.0],
            [30.0, 31.0, 32.0, 33.0],
            [40.0, 41.0, 42.0, 43.0],
            [50.0, 51.0, 52.0, 53.0],
        );
        // `arm` is cut to NA and `r` padded with zeros; the plots read each part on its own.
        assert_eq!(row.arm_reference(), &[20.0, 21.0]);
        assert_eq!(row.arm(), &[22.0, 23.0]);
        assert_eq!(row.r(), &[24.0, 0.0]);
        assert_eq!(row.torque(), &[30.0, 31.0, 32.0, 33.0]);
        assert_eq!(row.friction(), &[40.0, 41.0, 42.0, 43.0]);
        assert_eq!(row.nn(), &[50.0, 51.0, 52.0, 53.0]);
        let run = RunResult {
            metrics: Default::default(),
            rows: vec![row],
            faults: Default::default(),
            ident: Default::default(),
            plant_params: Vec::new(),
            nominal_params: Vec::new(),
        };
        let csv = output::csv(&[run]);
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().expect("header").split(',').collect();
        let values: Vec<&str> = lines.next().expect("row").split(',').collect();
        assert_eq!(header.len(), values.len(), "{csv}");
        let at = |name: &str| values[header.iter().position(|h| *h == name).expect(name)];
        let expect = [
            ("t", "0.5"),
            ("theta_ref", "3"),
            ("theta_est", "9"),
            ("e_c_omega", "13"),
            ("q0_ref", "20"),
            ("q1_ref", "21"),
            ("q0", "22"),
            ("q1", "23"),
            ("r0", "24"),
            ("r1", "0"),
            ("tau_wheel_r", "30"),
            ("tau_arm1", "33"),
            ("friction_v", "40"),
            ("friction_arm1", "43"),
            ("nn_v", "50"),
            ("nn_arm1", "53"),
            ("w2_norm", "15"),
            ("e_bound", "18"),
            ("fault", "3"),
        ];
        for (name, v) in expect {
            assert_eq!(at(name), v, "column {name}");
        }
    }
}
