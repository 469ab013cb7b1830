//! Scenario files (YAML): the plant, its sensors and motors, the reference, and the controller runs.
//!
//! Every key has a default (the paper's section 5), unknown keys are rejected so that a typo cannot be
//! silently ignored, and [`Scenario::load`] reports errors as `file: key: problem`. The schema is
//! documented key by key in `docs/results.md` and in the scenarios under `scenarios/`.

use super::error::Error;
use super::faults::{self, Fault, FaultSpec};
use crate::config::{Mode, Sinusoid};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One scenario: a robot, a plant variant, sensors, a reference and the controller variants to run.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short description printed with the results.
    #[serde(default)]
    pub description: String,
    /// Generated model module (`model::ROBOTS`); the paper's robot runs `Config::paper()`, every other
    /// robot `Config::for_arm` of its joints.
    #[serde(default = "default_robot")]
    pub robot: String,
    /// Simulated time, s.
    #[serde(default = "default_duration")]
    pub duration: f64,
    /// Plant RK4 rate, Hz.
    #[serde(default = "default_plant_rate")]
    pub plant_rate: f64,
    /// Controller rate, Hz (zero-order hold in between).
    #[serde(default = "default_controller_rate")]
    pub controller_rate: f64,
    /// CSV logging rate, Hz (metrics use every control step).
    #[serde(default = "default_log_rate")]
    pub log_rate: f64,
    /// Seed of every random source (network weights, noise, disturbance) of the scenario.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Controller runs: a variant name (`feedback`, `nn`, `computed_torque`, `computed_torque_nn`) or
    /// `{controller, label, k6, learning_rate}` to run a variant with other tuning under its own label.
    #[serde(default = "default_runs")]
    pub runs: Vec<RunEntry>,
    /// Parameter overrides applied to both the nominal model and the plant (a robot variant).
    #[serde(default)]
    pub params: BTreeMap<String, f64>,
    /// How the plant differs from the nominal model.
    #[serde(default)]
    pub plant: PlantSpec,
    /// Initial pose of the robot's axle midpoint and arm.
    #[serde(default)]
    pub start: Start,
    /// Friction on wheels and arm joints; absent means none.
    #[serde(default)]
    pub friction: Option<FrictionSpec>,
    /// Disturbance taubar_d; absent means none.
    #[serde(default)]
    pub disturbance: Option<DisturbanceSpec>,
    /// Sensors.
    #[serde(default)]
    pub sensors: SensorSpec,
    /// Wheel motors.
    #[serde(default)]
    pub motor: MotorSpec,
    /// Reference trajectory.
    #[serde(default)]
    pub reference: ReferenceSpec,
    /// Controller settings that differ from the paper's.
    #[serde(default)]
    pub controller: ControllerSpec,
    /// Injected faults (`{ at, duration, kind, ... }`, [`super::faults`]); absent means none.
    #[serde(default)]
    pub faults: Vec<FaultSpec>,
    /// A parameter file (`robot:` and `params:`, as `cargo xtask identify --out` writes it) applied to
    /// the controller's nominal model only, after `params`; relative paths are from the scenario
    /// file's folder. Absent: the nominal model keeps the description's values.
    #[serde(default)]
    pub nominal_params_file: Option<PathBuf>,
    /// Write, per run, the identification log `identification_<run>.csv` (every control step:
    /// measured q, encoder angles, estimated wheel rates, applied torques and the plant's true q, nu,
    /// nudot), the plant's true parameters `plant_params.yaml` and the controller's nominal ones
    /// `nominal_params.yaml` beside `log.csv`.
    #[serde(default)]
    pub identification_log: bool,
}

/// One entry of `runs`: a bare variant name or a labelled, retuned variant.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum RunEntry {
    /// A variant with the scenario's controller settings.
    Name(String),
    /// A variant with its own label and tuning.
    Spec(RunSpec),
}

/// A labelled controller run with per-run tuning on top of the scenario's `controller` settings.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// Variant name.
    pub controller: String,
    /// Name of the run in tables, files and plots (default: the variant name).
    #[serde(default)]
    pub label: Option<String>,
    /// e-modification gain k6 of this run.
    #[serde(default)]
    pub k6: Option<f64>,
    /// Learning rate F = f I of this run.
    #[serde(default)]
    pub learning_rate: Option<f64>,
}

impl RunEntry {
    /// The entry as a full spec.
    pub fn spec(&self) -> RunSpec {
        match self {
            RunEntry::Name(n) => RunSpec {
                controller: n.clone(),
                label: None,
                k6: None,
                learning_rate: None,
            },
            RunEntry::Spec(s) => s.clone(),
        }
    }
}

impl RunSpec {
    /// The run's label.
    pub fn label(&self) -> &str {
        self.label.as_deref().unwrap_or(&self.controller)
    }
}

/// The "true" plant relative to the nominal model.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantSpec {
    /// Factor on every mass `m_<link>` of the plant (1 = nominal).
    #[serde(default = "one")]
    pub mass_scale: f64,
    /// Factor on every inertia entry `i??_<link>` of the plant.
    #[serde(default = "one")]
    pub inertia_scale: f64,
    /// Plant-only parameter overrides, applied after the scales.
    #[serde(default)]
    pub params: BTreeMap<String, f64>,
    /// A seeded per-link perturbation of the plant, applied after the scales and before `params`.
    #[serde(default)]
    pub perturbation: Option<PerturbationSpec>,
}

/// Per link, the plant's mass, centre-of-mass offsets and inertia tensor (about the centre of mass)
/// each multiplied by 1 + fraction or 1 - fraction, the sign drawn from a seeded stream: three draws
/// per link in the declaration order of the model's parameters. One factor for the whole tensor keeps
/// it positive definite and within the triangle inequality.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PerturbationSpec {
    /// Relative change of every perturbed quantity, in [0, 1).
    pub fraction: f64,
    /// Seed of the sign stream.
    #[serde(default = "default_seed")]
    pub seed: u64,
}

/// Initial pose: axle midpoint (x, y) in m, heading in degrees, arm joint positions.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Start {
    /// Axle midpoint x, m.
    pub x: f64,
    /// Axle midpoint y, m.
    pub y: f64,
    /// Heading, degrees.
    #[serde(default)]
    pub theta_deg: f64,
    /// Arm joint positions, rad (or m); missing entries are zero.
    #[serde(default)]
    pub arm: Vec<f64>,
}

/// The paper's friction law on each wheel spin rate and arm joint rate.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionSpec {
    /// Coulomb level a0, N m.
    #[serde(default = "a0")]
    pub a0: f64,
    /// Exponential amplitude a1, N m.
    #[serde(default = "a1")]
    pub a1: f64,
    /// Exponential decay a2, s/rad.
    #[serde(default = "a2")]
    pub a2: f64,
    /// Viscous coefficient, N m s/rad.
    #[serde(default)]
    pub viscous: f64,
    /// Stick dead band, rad/s.
    #[serde(default = "dead_band")]
    pub dead_band: f64,
}

/// Seeded bounded disturbance on the reduced dynamics.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceSpec {
    /// Bound per reduced coordinate (v: N, omega: N m, arm: N m), NV entries.
    pub amplitude: Vec<f64>,
    /// Lowest frequency, Hz.
    #[serde(default = "f_min")]
    pub f_min: f64,
    /// Highest frequency, Hz.
    #[serde(default = "f_max")]
    pub f_max: f64,
}

/// Encoders and arm position sensors.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSpec {
    /// Encoder counts per wheel turn: pulses per motor turn x quadrature x gear ratio of the motor.
    /// The paper: 600 pulses/turn, x4 quadrature, behind the gear.
    #[serde(default = "ppr")]
    pub encoder_ppr: f64,
    /// Quadrature factor.
    #[serde(default = "quadrature")]
    pub quadrature: f64,
    /// Standard deviation of the arm position noise, rad.
    #[serde(default)]
    pub arm_noise_std: f64,
    /// An absolute pose sensor (`{ rate, noise, heading_noise, latency, outliers, outlier_size }`,
    /// [`super::pose_fix`]); absent means none.
    #[serde(default)]
    pub pose_fix: Option<super::pose_fix::PoseFixSpec>,
}

/// The wheel motor: the paper's, or an ideal torque source (no back-EMF limit; its stall torque is the
/// wheels' URDF effort, or 2000 N m where the description rates no wheel: [`super::run::motor`]).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorSpec {
    /// `paper` or `ideal`; absent: `paper` for the paper's robot, `ideal` for every other robot
    /// ([`Scenario::motor_kind`]).
    #[serde(default)]
    pub kind: Option<String>,
    /// Gear ratio (paper motor).
    #[serde(default = "gear")]
    pub gear_ratio: f64,
}

/// Reference trajectory: v_r(t) in m/s, omega_r(t) in deg/s, arm sinusoids in rad.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// Reference start pose (x, y, theta in degrees).
    #[serde(default)]
    pub start: [f64; 3],
    /// v_r(t) = bias + amp sin(freq t + phase), m/s.
    #[serde(default = "v_ref")]
    pub v: SinusoidSpec,
    /// omega_r(t) in deg/s.
    #[serde(default = "omega_ref")]
    pub omega_deg: SinusoidSpec,
    /// Arm q_d(t) per joint, rad; missing joints take the paper's sin / cos(0.698 t).
    #[serde(default)]
    pub arm: Vec<SinusoidSpec>,
}

/// bias + amp sin(freq t + phase).
#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SinusoidSpec {
    /// Constant part.
    #[serde(default)]
    pub bias: f64,
    /// Amplitude.
    #[serde(default)]
    pub amp: f64,
    /// Angular frequency, rad/s.
    #[serde(default)]
    pub freq: f64,
    /// Phase, rad.
    #[serde(default)]
    pub phase: f64,
}

/// Controller settings; absent keys keep `Config::paper()`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// Gains k1..k6 and Lambda (vectors per channel).
    #[serde(default)]
    pub k1: Option<f64>,
    /// k2.
    #[serde(default)]
    pub k2: Option<f64>,
    /// k3.
    #[serde(default)]
    pub k3: Option<f64>,
    /// k4 (2 entries).
    #[serde(default)]
    pub k4: Option<Vec<f64>>,
    /// k5 (NA entries).
    #[serde(default)]
    pub k5: Option<Vec<f64>>,
    /// k6.
    #[serde(default)]
    pub k6: Option<f64>,
    /// Lambda (NA entries).
    #[serde(default)]
    pub lambda: Option<Vec<f64>>,
    /// Learning rate F = f I of both networks.
    #[serde(default)]
    pub learning_rate: Option<f64>,
    /// Learning rate F = f I of the vehicle network alone, applied after `learning_rate`; absent: the
    /// vehicle network keeps `learning_rate`.
    #[serde(default)]
    pub vehicle_learning_rate: Option<f64>,
    /// Projection radius of ||W||_F.
    #[serde(default)]
    pub w_max: Option<f64>,
    /// Velocity-estimate filter time constant, s.
    #[serde(default)]
    pub velocity_filter: Option<f64>,
    /// |v_c| limit, m/s.
    #[serde(default)]
    pub v_command: Option<f64>,
    /// |omega_c| limit, rad/s.
    #[serde(default)]
    pub omega_command: Option<f64>,
    /// The ground's grip mu g, m/s^2 (`Limits::traction_acceleration`; default 9.81): the computed-torque
    /// feedforward asks each wheel for at most the torque it takes.
    #[serde(default)]
    pub traction_acceleration: Option<f64>,
    /// Gravity feedforward taubar += Gbar(q) in the feedback and NN modes (`Config::gravity_feedforward`);
    /// absent: off for the paper's robot, on for every other robot.
    #[serde(default)]
    pub gravity_feedforward: Option<bool>,
}

fn default_robot() -> String {
    "paper".into()
}
fn default_duration() -> f64 {
    100.0
}
fn default_plant_rate() -> f64 {
    1000.0
}
fn default_controller_rate() -> f64 {
    1000.0
}
fn default_log_rate() -> f64 {
    20.0
}
fn default_seed() -> u64 {
    1
}
fn default_runs() -> Vec<RunEntry> {
    vec![
        RunEntry::Name("feedback".into()),
        RunEntry::Name("nn".into()),
    ]
}
fn one() -> f64 {
    1.0
}
fn a0() -> f64 {
    0.2
}
fn a1() -> f64 {
    0.02
}
fn a2() -> f64 {
    0.01
}
fn dead_band() -> f64 {
    1e-4
}
fn f_min() -> f64 {
    0.05
}
fn f_max() -> f64 {
    1.0
}
fn ppr() -> f64 {
    600.0
}
fn quadrature() -> f64 {
    4.0
}
fn gear() -> f64 {
    10.0
}
fn v_ref() -> SinusoidSpec {
    SinusoidSpec {
        bias: 1.0,
        ..SinusoidSpec::default()
    }
}
fn omega_ref() -> SinusoidSpec {
    SinusoidSpec {
        bias: -1.0,
        amp: 6.0,
        freq: 0.0139,
        phase: 0.0,
    }
}

impl Default for PlantSpec {
    fn default() -> Self {
        Self {
            mass_scale: 1.0,
            inertia_scale: 1.0,
            params: BTreeMap::new(),
            perturbation: None,
        }
    }
}
impl Default for Start {
    fn default() -> Self {
        Self {
            x: -5.0,
            y: -5.0,
            theta_deg: 0.0,
            arm: Vec::new(),
        }
    }
}
impl Default for SensorSpec {
    fn default() -> Self {
        Self {
            encoder_ppr: ppr(),
            quadrature: quadrature(),
            arm_noise_std: 0.0,
            pose_fix: None,
        }
    }
}
impl Default for MotorSpec {
    fn default() -> Self {
        Self {
            kind: None,
            gear_ratio: gear(),
        }
    }
}
impl Default for ReferenceSpec {
    fn default() -> Self {
        Self {
            start: [0.0; 3],
            v: v_ref(),
            omega_deg: omega_ref(),
            arm: Vec::new(),
        }
    }
}

impl SinusoidSpec {
    /// As the controller's sinusoid, with every value multiplied by `scale` (deg -> rad).
    pub fn to_sinusoid(self, scale: f64) -> Sinusoid<f64> {
        Sinusoid {
            bias: self.bias * scale,
            amp: self.amp * scale,
            freq: self.freq,
            phase: self.phase,
        }
    }
}

/// Parses a controller variant name.
pub fn parse_mode(name: &str) -> Option<Mode> {
    match name {
        "feedback" => Some(Mode::Feedback),
        "nn" => Some(Mode::Neural),
        "computed_torque" => Some(Mode::ComputedTorque),
        "computed_torque_nn" => Some(Mode::ComputedTorqueNeural),
        _ => None,
    }
}

/// The variant's name as used in files and tables.
pub fn mode_name(mode: Mode) -> &'static str {
    match mode {
        Mode::Feedback => "feedback",
        Mode::Neural => "nn",
        Mode::ComputedTorque => "computed_torque",
        Mode::ComputedTorqueNeural => "computed_torque_nn",
    }
}

/// The default scenario of a robot without a scenario file; `__ROBOT__` stands for its name.
///
/// The paper's vehicle reference (eq. 75: v_r = 1 m/s, omega_r = -1 + 6 sin(0.0139 t) deg/s) from the
/// paper's start pose (-5 m, -5 m), the arm references of `Config::for_arm` (sinusoids of the paper's
/// frequency inside the URDF limits; the arm starts at their centres), the paper's friction law on every
/// wheel and arm joint, ideal actuators with fine encoders at 1 kHz (as the paper's consistent
/// scenarios), the NN tuning of those scenarios (k6 = 0.1, F = 10 I), and four controllers: `feedback` and
/// `nn` (with the gravity feedforward on every robot but the paper's), `computed_torque` and
/// `computed_torque_nn` (the same two with the nominal model's whole feedforward
/// Mbar nudot_d + Cbar nu_d + Gbar, which a real arm's coupling into the base needs).
pub const DEFAULT_SCENARIO: &str = "\
description: \"Default scenario of __ROBOT__: eq. (75) from (-5, -5), arm sinusoids inside the URDF limits, friction\"
robot: __ROBOT__
runs: [feedback, nn, computed_torque, computed_torque_nn]
duration: 100.0
plant_rate: 1000.0
controller_rate: 1000.0
start: { x: -5.0, y: -5.0, theta_deg: 0.0 }
sensors: { encoder_ppr: 250000, quadrature: 4 }
motor: { kind: ideal }
friction: { a0: 0.2, a1: 0.02, a2: 0.01 }
controller: { k6: 0.001, learning_rate: 10.0, vehicle_learning_rate: 50.0, w_max: 100.0 }
";

impl Scenario {
    /// The default scenario ([`DEFAULT_SCENARIO`]) of `robot`.
    pub fn default_for(robot: &str) -> Result<Self, Error> {
        let text = DEFAULT_SCENARIO.replace("__ROBOT__", robot);
        Self::parse(&text, Path::new(&format!("<default scenario of {robot}>")))
    }

    /// The motor kind: `motor.kind`, or the robot's default (`paper` for the paper's robot, else `ideal`).
    pub fn motor_kind(&self) -> &str {
        match &self.motor.kind {
            Some(k) => k,
            None if self.robot == "paper" => "paper",
            None => "ideal",
        }
    }

    /// Whether the controller feeds Gbar(q) forward: `controller.gravity_feedforward`, or the robot's
    /// default (off for the paper's robot, on otherwise).
    pub fn gravity_feedforward(&self) -> bool {
        self.controller
            .gravity_feedforward
            .unwrap_or(self.robot != "paper")
    }

    /// Reads and validates a scenario file.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        Self::parse(&text, path)
    }

    /// Parses and validates scenario text; `path` names the file in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Self, Error> {
        let s: Scenario = yaml_serde::from_str(text).map_err(|e| Error::Scenario {
            path: path.to_path_buf(),
            element: "yaml".into(),
            problem: e.to_string(),
        })?;
        s.validate(path)?;
        Ok(s)
    }

    fn validate(&self, path: &Path) -> Result<(), Error> {
        let bad = |element: &str, problem: String| Error::Scenario {
            path: PathBuf::from(path),
            element: element.into(),
            problem,
        };
        let positive = |element: &str, x: f64| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(bad(
                    element,
                    format!("must be finite and positive, got {x}"),
                ))
            }
        };
        positive("duration", self.duration)?;
        positive("plant_rate", self.plant_rate)?;
        positive("controller_rate", self.controller_rate)?;
        positive("log_rate", self.log_rate)?;
        let ratio = self.plant_rate / self.controller_rate;
        if ratio < 1.0 - 1e-9 || (ratio - ratio.round()).abs() > 1e-9 {
            return Err(bad(
                "controller_rate",
                format!(
                    "plant_rate {} must be a whole multiple of it",
                    self.plant_rate
                ),
            ));
        }
        if self.runs.is_empty() {
            return Err(bad("runs", "lists no controller variant".into()));
        }
        let mut labels = std::collections::BTreeSet::new();
        for (i, r) in self.runs.iter().enumerate() {
            let r = r.spec();
            if parse_mode(&r.controller).is_none() {
                return Err(bad(
                    &format!("runs[{i}]"),
                    format!(
                        "unknown controller '{}' (feedback, nn, computed_torque, computed_torque_nn)",
                        r.controller
                    ),
                ));
            }
            if !labels.insert(r.label().to_string()) {
                return Err(bad(
                    &format!("runs[{i}]"),
                    format!("label '{}' is used twice", r.label()),
                ));
            }
            for (k, v) in [("k6", r.k6), ("learning_rate", r.learning_rate)] {
                if v.is_some_and(|v| !(v.is_finite() && v >= 0.0)) {
                    return Err(bad(
                        &format!("runs[{i}].{k}"),
                        "must be finite and non-negative".into(),
                    ));
                }
            }
        }
        positive("plant.mass_scale", self.plant.mass_scale)?;
        positive("plant.inertia_scale", self.plant.inertia_scale)?;
        if let Some(p) = &self.plant.perturbation
            && !(p.fraction.is_finite() && (0.0..1.0).contains(&p.fraction))
        {
            return Err(bad(
                "plant.perturbation.fraction",
                format!("must be in [0, 1), got {}", p.fraction),
            ));
        }
        if let Some(f) = &self.friction {
            for (k, v) in [
                ("a0", f.a0),
                ("a1", f.a1),
                ("a2", f.a2),
                ("viscous", f.viscous),
                ("dead_band", f.dead_band),
            ] {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(bad(
                        &format!("friction.{k}"),
                        format!("must be finite and non-negative, got {v}"),
                    ));
                }
            }
        }
        if let Some(d) = &self.disturbance {
            if d.amplitude.iter().any(|a| !(a.is_finite() && *a >= 0.0)) {
                return Err(bad(
                    "disturbance.amplitude",
                    "entries must be finite and non-negative".into(),
                ));
            }
            if !(d.f_min.is_finite() && d.f_max.is_finite() && 0.0 <= d.f_min && d.f_min <= d.f_max)
            {
                return Err(bad("disturbance", "need 0 <= f_min <= f_max".into()));
            }
        }
        positive("sensors.encoder_ppr", self.sensors.encoder_ppr)?;
        positive("sensors.quadrature", self.sensors.quadrature)?;
        if !(self.sensors.arm_noise_std.is_finite() && self.sensors.arm_noise_std >= 0.0) {
            return Err(bad(
                "sensors.arm_noise_std",
                "must be finite and non-negative".into(),
            ));
        }
        if let Some(p) = &self.sensors.pose_fix {
            p.validate(path)?;
        }
        if self.motor_kind() != "paper" && self.motor_kind() != "ideal" {
            return Err(bad(
                "motor.kind",
                format!("unknown motor '{}' (paper, ideal)", self.motor_kind()),
            ));
        }
        positive("motor.gear_ratio", self.motor.gear_ratio)?;
        let all_finite = self
            .params
            .values()
            .chain(self.plant.params.values())
            .all(|v| v.is_finite());
        if !all_finite {
            return Err(bad("params", "values must be finite".into()));
        }
        faults::schedule(&self.faults, self.duration, path)?;
        Ok(())
    }

    /// The fault schedule: every `faults:` entry, repeated ones expanded, sorted by start time.
    pub fn fault_schedule(&self, path: &Path) -> Result<Vec<Fault>, Error> {
        faults::schedule(&self.faults, self.duration, path)
    }
}
