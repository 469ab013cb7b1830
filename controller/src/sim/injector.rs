//! Applies a fault schedule step by step: which faults are active at a control step, what they do to the
//! sample the controller reads, whether the controller misses the period, which actuator faults the
//! hardware sees and which payloads the plant carries.

use super::faults::{Fault, FaultKind};
use super::hardware::ActuatorFaults;
use crate::hardware::Sensors;

/// One active fault and what it captured at its first step (a frozen counter, a stuck joint).
#[derive(Clone, Debug)]
struct Active {
    index: usize,
    end: u64,
    held_count: Option<i32>,
    held_arm: Option<f64>,
}

/// The schedule and the faults active at the current step.
#[derive(Clone, Debug)]
pub struct Injector {
    faults: Vec<Fault>,
    windows: Vec<(u64, u64)>,
    next: usize,
    active: Vec<Active>,
    payload_changed: bool,
}

impl Injector {
    /// An injector for `faults` (sorted by start) at control period `period`, s.
    pub fn new(faults: Vec<Fault>, period: f64) -> Self {
        let windows = faults.iter().map(|f| f.steps(period)).collect();
        Self {
            faults,
            windows,
            next: 0,
            active: Vec::new(),
            payload_changed: false,
        }
    }

    /// The schedule.
    pub fn faults(&self) -> &[Fault] {
        &self.faults
    }

    /// The control-step windows [start, end) of the schedule, in its order.
    pub fn windows(&self) -> &[(u64, u64)] {
        &self.windows
    }

    /// Moves to control step k: faults ending at or before k leave, faults starting at or before k join.
    pub fn begin_step(&mut self, k: u64) {
        let before = self.payloads().count();
        let mut left_payload = false;
        self.active.retain(|a| {
            let keep = a.end > k;
            if !keep && matches!(self.faults[a.index].kind, FaultKind::Payload { .. }) {
                left_payload = true;
            }
            keep
        });
        while let Some(&(start, end)) = self.windows.get(self.next) {
            if start > k {
                break;
            }
            if end > k {
                self.active.push(Active {
                    index: self.next,
                    end,
                    held_count: None,
                    held_arm: None,
                });
            }
            self.next += 1;
        }
        self.payload_changed = left_payload || self.payloads().count() != before;
    }

    /// Whether the set of active payloads changed at this step (the plant model must be rebuilt).
    pub fn payload_changed(&self) -> bool {
        self.payload_changed
    }

    /// The active payloads: (parameter name, added mass).
    pub fn payloads(&self) -> impl Iterator<Item = (&str, f64)> {
        self.active
            .iter()
            .filter_map(|a| match &self.faults[a.index].kind {
                FaultKind::Payload { param, mass } => Some((param.as_str(), *mass)),
                _ => None,
            })
    }

    /// Whether the controller misses this period (an overrun is active).
    pub fn skips(&self) -> bool {
        self.active
            .iter()
            .any(|a| self.faults[a.index].kind == FaultKind::Overrun)
    }

    /// Whether any fault is active.
    pub fn any_active(&self) -> bool {
        !self.active.is_empty()
    }

    /// The actuator faults of this step.
    pub fn actuators(&self) -> ActuatorFaults {
        let mut out = ActuatorFaults::default();
        for a in &self.active {
            match self.faults[a.index].kind {
                FaultKind::MotorDead { wheel } => out.dead[wheel] = true,
                FaultKind::MotorSaturated { wheel, duty } => {
                    let l = out.duty_limit[wheel].map_or(duty, |d: f64| d.min(duty));
                    out.duty_limit[wheel] = Some(l);
                }
                FaultKind::WheelSlip {
                    wheel,
                    traction,
                    spin_inertia,
                } => out.slip[wheel] = Some((traction, spin_inertia)),
                _ => {}
            }
        }
        out
    }

    /// Applies the active sensor and clock faults to the sample the controller is about to read.
    pub fn corrupt<const NA: usize>(&mut self, s: &mut Sensors<f64, NA>) {
        for a in &mut self.active {
            match self.faults[a.index].kind {
                FaultKind::EncoderGlitch { wheel, counts } => {
                    s.wheel_counts[wheel] = s.wheel_counts[wheel].wrapping_add(counts);
                }
                FaultKind::EncoderFrozen { wheel } => {
                    s.wheel_counts[wheel] = *a.held_count.get_or_insert(s.wheel_counts[wheel]);
                }
                FaultKind::ArmNan { joint } => {
                    if let Some(q) = s.arm_positions.get_mut(joint) {
                        *q = f64::NAN;
                    }
                }
                FaultKind::ArmInf { joint } => {
                    if let Some(q) = s.arm_positions.get_mut(joint) {
                        *q = f64::INFINITY;
                    }
                }
                FaultKind::ArmStuck { joint } => {
                    if let Some(q) = s.arm_positions.get_mut(joint) {
                        *q = *a.held_arm.get_or_insert(*q);
                    }
                }
                FaultKind::TimeBackwards { offset } => s.time -= offset,
                FaultKind::TimeForward { offset } => s.time += offset,
                _ => {}
            }
        }
    }
}
