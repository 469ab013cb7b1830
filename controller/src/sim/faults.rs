//! Fault injection: the `faults:` entries of a scenario file, checked and expanded into a schedule of
//! control-step windows, and what each kind does to the sensors, the actuators, the timing or the plant.
//!
//! Every entry is `{ at, duration, kind, ... }` (times in s); `every: T` repeats it every T seconds
//! until the end of the run. Keys that do not apply to the kind are rejected, so a typo or a key meant
//! for another kind cannot be silently ignored. The kinds and their keys are listed in
//! [`KINDS`]; docs/faults.md describes each one and what the controller does about it.

use super::error::Error;
use serde::Deserialize;
use std::path::Path;

/// One `faults:` entry as written in the scenario file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultSpec {
    /// Start time, s.
    pub at: f64,
    /// Length of the fault, s (0: a single control period).
    #[serde(default)]
    pub duration: f64,
    /// Fault kind (one of [`KINDS`]).
    pub kind: String,
    /// Repeat period, s: the fault recurs at `at + n every` until the end of the run.
    #[serde(default)]
    pub every: Option<f64>,
    /// Wheel of an encoder, motor or slip fault: `right` or `left`.
    #[serde(default)]
    pub wheel: Option<String>,
    /// Arm joint (0-based) of an arm sensor fault.
    #[serde(default)]
    pub joint: Option<usize>,
    /// Counter jump of an encoder glitch, counts.
    #[serde(default)]
    pub counts: Option<i64>,
    /// Time-stamp offset of a clock fault, s.
    #[serde(default)]
    pub offset: Option<f64>,
    /// Largest |duty| a saturated motor driver passes, in [0, 1].
    #[serde(default)]
    pub duty: Option<f64>,
    /// Fraction of the wheel torque that still reaches the ground while the wheel slips, in [0, 1).
    #[serde(default)]
    pub traction: Option<f64>,
    /// Spin inertia of a slipping wheel about its axle, kg m^2.
    #[serde(default)]
    pub spin_inertia: Option<f64>,
    /// Link whose mass `m_<link>` a payload adds to.
    #[serde(default)]
    pub link: Option<String>,
    /// Payload mass, kg.
    #[serde(default)]
    pub mass: Option<f64>,
}

/// Every kind with the keys it takes beyond `at`, `duration` and `every`.
pub const KINDS: [(&str, &[&str]); 12] = [
    ("encoder_glitch", &["wheel", "counts"]),
    ("encoder_frozen", &["wheel"]),
    ("arm_nan", &["joint"]),
    ("arm_inf", &["joint"]),
    ("arm_stuck", &["joint"]),
    ("time_backwards", &["offset"]),
    ("time_forward", &["offset"]),
    ("overrun", &[]),
    ("motor_dead", &["wheel"]),
    ("motor_saturated", &["wheel", "duty"]),
    ("wheel_slip", &["wheel", "traction", "spin_inertia"]),
    ("payload", &["link", "mass"]),
];

/// What a fault does, with its parameters resolved (defaults filled in).
#[derive(Clone, Debug, PartialEq)]
pub enum FaultKind {
    /// The wheel's counter reads `counts` more than the truth while the fault lasts.
    EncoderGlitch {
        /// 0 right, 1 left.
        wheel: usize,
        /// Counter offset.
        counts: i32,
    },
    /// The wheel's counter holds the value it had when the fault began.
    EncoderFrozen {
        /// 0 right, 1 left.
        wheel: usize,
    },
    /// The joint's position reads NaN.
    ArmNan {
        /// Arm joint.
        joint: usize,
    },
    /// The joint's position reads +inf.
    ArmInf {
        /// Arm joint.
        joint: usize,
    },
    /// The joint's position holds the value it had when the fault began.
    ArmStuck {
        /// Arm joint.
        joint: usize,
    },
    /// The time stamp reads `offset` s less than the truth (a backwards step, then a forward one at the end).
    TimeBackwards {
        /// Offset, s.
        offset: f64,
    },
    /// The time stamp reads `offset` s more than the truth.
    TimeForward {
        /// Offset, s.
        offset: f64,
    },
    /// The controller misses every period of the fault: the last commands stay applied.
    Overrun,
    /// The wheel's motor gives no torque.
    MotorDead {
        /// 0 right, 1 left.
        wheel: usize,
    },
    /// The wheel's driver clips |duty| to `duty`.
    MotorSaturated {
        /// 0 right, 1 left.
        wheel: usize,
        /// Largest |duty| passed.
        duty: f64,
    },
    /// The wheel loses grip: only `traction` of its torque reaches the base, the rest spins it up.
    WheelSlip {
        /// 0 right, 1 left.
        wheel: usize,
        /// Fraction of the torque transmitted.
        traction: f64,
        /// Spin inertia, kg m^2.
        spin_inertia: f64,
    },
    /// The plant's `m_<link>` grows by `mass` (the controller's model does not).
    Payload {
        /// Parameter name `m_<link>`.
        param: String,
        /// Added mass, kg.
        mass: f64,
    },
}

/// One scheduled occurrence of a fault.
#[derive(Clone, Debug, PartialEq)]
pub struct Fault {
    /// The kind's name as written in the file.
    pub name: String,
    /// What it does.
    pub kind: FaultKind,
    /// Start, s.
    pub at: f64,
    /// Length, s.
    pub duration: f64,
    /// Index of the scenario entry it comes from.
    pub entry: usize,
}

impl Fault {
    /// Whether the kind acts on the actuators or the plant (the rest act on the sensors or the timing).
    pub fn is_actuator(&self) -> bool {
        matches!(
            self.kind,
            FaultKind::MotorDead { .. }
                | FaultKind::MotorSaturated { .. }
                | FaultKind::WheelSlip { .. }
                | FaultKind::Payload { .. }
        )
    }

    /// The control steps [start, end) the fault covers at control period `period` (s): from the first
    /// step at or after `at` to the first at or after `at + duration`, at least one step.
    pub fn steps(&self, period: f64) -> (u64, u64) {
        let first = |t: f64| (t / period - 1e-9).ceil().max(0.0) as u64;
        let start = first(self.at);
        (start, first(self.at + self.duration).max(start + 1))
    }
}

/// Default counter jump of a glitch: a quarter wheel turn at the paper's 24 000 counts per turn.
const GLITCH_COUNTS: i64 = 6000;
/// Default clock offset, s.
const CLOCK_OFFSET: f64 = 0.5;
/// Default saturation level of a driver.
const SATURATED_DUTY: f64 = 0.3;
/// Default spin inertia of a slipping wheel (a 0.5 kg, 6.3 cm disc), kg m^2.
const SPIN_INERTIA: f64 = 0.001;

/// Checks every entry of `specs` (of the scenario file `path`, `duration` s long) and expands the
/// repeated ones into a schedule sorted by start time.
pub fn schedule(specs: &[FaultSpec], duration: f64, path: &Path) -> Result<Vec<Fault>, Error> {
    let mut out = Vec::new();
    for (i, f) in specs.iter().enumerate() {
        let kind = resolve(f, i, path)?;
        let every = f.every.unwrap_or(f64::INFINITY);
        let mut at = f.at;
        while at < duration {
            out.push(Fault {
                name: f.kind.clone(),
                kind: kind.clone(),
                at,
                duration: f.duration,
                entry: i,
            });
            at += every;
        }
    }
    out.sort_by(|a, b| a.at.total_cmp(&b.at).then(a.entry.cmp(&b.entry)));
    Ok(out)
}

/// The entry's kind with its keys checked and its defaults filled in.
fn resolve(f: &FaultSpec, i: usize, path: &Path) -> Result<FaultKind, Error> {
    let bad = |key: &str, problem: String| Error::Scenario {
        path: path.to_path_buf(),
        element: if key.is_empty() {
            format!("faults[{i}]")
        } else {
            format!("faults[{i}].{key}")
        },
        problem,
    };
    let Some((_, allowed)) = KINDS.iter().find(|(k, _)| *k == f.kind) else {
        let names: Vec<&str> = KINDS.iter().map(|(k, _)| *k).collect();
        return Err(bad(
            "kind",
            format!(
                "unknown fault kind '{}' (known: {})",
                f.kind,
                names.join(", ")
            ),
        ));
    };
    let given = [
        ("wheel", f.wheel.is_some()),
        ("joint", f.joint.is_some()),
        ("counts", f.counts.is_some()),
        ("offset", f.offset.is_some()),
        ("duty", f.duty.is_some()),
        ("traction", f.traction.is_some()),
        ("spin_inertia", f.spin_inertia.is_some()),
        ("link", f.link.is_some()),
        ("mass", f.mass.is_some()),
    ];
    for (key, set) in given {
        if set && !allowed.contains(&key) {
            return Err(bad(
                key,
                format!(
                    "does not apply to kind '{}' (it takes: at, duration, every{}{})",
                    f.kind,
                    if allowed.is_empty() { "" } else { ", " },
                    allowed.join(", ")
                ),
            ));
        }
    }
    if !(f.at.is_finite() && f.at >= 0.0) {
        return Err(bad("at", format!("must be finite and >= 0, got {}", f.at)));
    }
    if !(f.duration.is_finite() && f.duration >= 0.0) {
        return Err(bad(
            "duration",
            format!("must be finite and >= 0, got {}", f.duration),
        ));
    }
    if let Some(e) = f.every
        && !(e.is_finite() && e > f.duration)
    {
        return Err(bad(
            "every",
            format!(
                "must be finite and longer than duration {}, got {e}",
                f.duration
            ),
        ));
    }
    let wheel = || match f.wheel.as_deref() {
        Some("right") => Ok(0),
        Some("left") => Ok(1),
        Some(w) => Err(bad("wheel", format!("must be right or left, got '{w}'"))),
        None => Err(bad("wheel", "is required (right or left)".into())),
    };
    let joint = || f.joint.ok_or_else(|| bad("joint", "is required".into()));
    let fraction = |key: &str, v: Option<f64>, default: f64, hi_open: bool| {
        let v = v.unwrap_or(default);
        let ok = v.is_finite() && v >= 0.0 && if hi_open { v < 1.0 } else { v <= 1.0 };
        if ok {
            Ok(v)
        } else {
            Err(bad(
                key,
                format!(
                    "must be in [0, 1{}, got {v}",
                    if hi_open { ")" } else { "]" }
                ),
            ))
        }
    };
    let offset = || {
        let v = f.offset.unwrap_or(CLOCK_OFFSET);
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(bad(
                "offset",
                format!("must be finite and positive, got {v}"),
            ))
        }
    };
    Ok(match f.kind.as_str() {
        "encoder_glitch" => {
            let c = f.counts.unwrap_or(GLITCH_COUNTS);
            let counts = i32::try_from(c)
                .ok()
                .filter(|c| *c != 0)
                .ok_or_else(|| bad("counts", format!("must be a nonzero 32-bit count, got {c}")))?;
            FaultKind::EncoderGlitch {
                wheel: wheel()?,
                counts,
            }
        }
        "encoder_frozen" => FaultKind::EncoderFrozen { wheel: wheel()? },
        "arm_nan" => FaultKind::ArmNan { joint: joint()? },
        "arm_inf" => FaultKind::ArmInf { joint: joint()? },
        "arm_stuck" => FaultKind::ArmStuck { joint: joint()? },
        "time_backwards" => FaultKind::TimeBackwards { offset: offset()? },
        "time_forward" => FaultKind::TimeForward { offset: offset()? },
        "overrun" => FaultKind::Overrun,
        "motor_dead" => FaultKind::MotorDead { wheel: wheel()? },
        "motor_saturated" => FaultKind::MotorSaturated {
            wheel: wheel()?,
            duty: fraction("duty", f.duty, SATURATED_DUTY, false)?,
        },
        "wheel_slip" => {
            let j = f.spin_inertia.unwrap_or(SPIN_INERTIA);
            if !(j.is_finite() && j > 0.0) {
                return Err(bad(
                    "spin_inertia",
                    format!("must be finite and positive, got {j}"),
                ));
            }
            FaultKind::WheelSlip {
                wheel: wheel()?,
                traction: fraction("traction", f.traction, 0.0, true)?,
                spin_inertia: j,
            }
        }
        "payload" => {
            let link = f
                .link
                .as_ref()
                .ok_or_else(|| bad("link", "is required (the link carrying the payload)".into()))?;
            let mass = f.mass.unwrap_or(1.0);
            if !(mass.is_finite() && mass > 0.0) {
                return Err(bad(
                    "mass",
                    format!("must be finite and positive, got {mass}"),
                ));
            }
            FaultKind::Payload {
                param: format!("m_{link}"),
                mass,
            }
        }
        _ => unreachable_kind(&f.kind, i, path)?,
    })
}

/// The error for a kind listed in [`KINDS`] but not resolved above (a programming error, reported
/// rather than panicking).
fn unreachable_kind(kind: &str, i: usize, path: &Path) -> Result<FaultKind, Error> {
    Err(Error::Scenario {
        path: path.to_path_buf(),
        element: format!("faults[{i}].kind"),
        problem: format!("kind '{kind}' is listed but not implemented"),
    })
}

/// Checks the joints named by the schedule against the robot's NA arm joints.
pub fn check_joints(faults: &[Fault], na: usize, path: &Path) -> Result<(), Error> {
    for f in faults {
        if let FaultKind::ArmNan { joint }
        | FaultKind::ArmInf { joint }
        | FaultKind::ArmStuck { joint } = f.kind
            && joint >= na
        {
            return Err(Error::Scenario {
                path: path.to_path_buf(),
                element: format!("faults[{}].joint", f.entry),
                problem: format!(
                    "joint {joint} does not exist: the robot has {na} arm joints (0..{na})"
                ),
            });
        }
    }
    Ok(())
}
