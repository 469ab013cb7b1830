//! The safe command written while a fault is active: zero wheel duty, and zero or gravity-holding arm
//! effort at the last configuration where the law ran, clamped to the effort limits.

use super::torque::clamp_abs;
use crate::config::{Config, SafeArm};
use crate::faults::FaultCode;
use crate::hardware::Commands;
use crate::telemetry::{StepOutput, Telemetry};
use model::Dynamics;
use nalgebra::{RealField, SVector};

/// The arm effort of the safe command: Gbar_r(q_hold) under [`SafeArm::Hold`], zero otherwise.
pub(super) fn arm_effort<
    T,
    D,
    const NQ: usize,
    const NV: usize,
    const NU: usize,
    const NC: usize,
    const NA: usize,
>(
    model: &D,
    hold_q: &SVector<T, NQ>,
    cfg: &Config<T, NA>,
) -> [T; NA]
where
    T: RealField + Copy,
    D: Dynamics<T, NQ, NV, NU, NC>,
{
    let mut arm_effort = [T::zero(); NA];
    if cfg.faults.safe_arm == SafeArm::Hold {
        let g = model.reduced_gravity_vector(hold_q);
        for ((out, lim), gi) in arm_effort
            .iter_mut()
            .zip(cfg.limits.arm_effort.iter())
            .zip(g.iter().skip(2))
        {
            *out = clamp_abs(*gi, *lim).0;
        }
    }
    arm_effort
}

/// The step output of a faulted period: zero duty, the given arm effort, sanitised telemetry.
pub(super) fn output<T: RealField + Copy, const NA: usize>(
    arm_effort: [T; NA],
    mut tel: Telemetry<T, NA>,
    fault: FaultCode,
) -> StepOutput<T, NA> {
    tel.sanitize();
    StepOutput {
        commands: Commands {
            wheel_duty: [T::zero(); 2],
            arm_effort,
        },
        telemetry: tel,
        fault,
    }
}
