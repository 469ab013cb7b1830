//! The stuck-arm-sensor residual: the motion the applied effort predicts, against a reading that does
//! not move.
//!
//! The estimator catches a sensor that sticks while its joint moves fast (a reading repeated to the bit
//! right after a period faster than `faults.arm_stale_speed`). A joint moving slowly when its sensor
//! sticks gives no such sign, but it still obeys its effort, and the law's effort grows as the
//! reference moves away from the stuck reading. While joint j's reading repeats to the bit, the residual
//! asks the model how the commands written for the period accelerate the joint if it were at rest:
//!
//!   a = Mbar^-1 (Bbar tau - Cbar nu nu - Gbar) at the arm's current reading (the base's pose from
//!   the last period the law ran, on which the reduced terms do not depend), nu the estimated
//!   velocities with the frozen joints' rates set to zero, tau the wheel torques of the written duties
//!   at the estimated wheel speeds (the controller's motor model) and the written arm efforts.
//!
//! Friction, which the controller does not know, may hold the joint: a friction force f_k of at most
//! F_k on every input coordinate k (F_k = `faults.arm_residual_effort` times that coordinate's effort or
//! wheel-torque limit, which also stands for the model's error) changes the joint's acceleration by at
//! most A_j = sum_k |(Mbar^-1 Bbar)_jk| F_k. The residual integrates the least motion this allows from
//! rest, a Coulomb law of level A_j on the acceleration a_j (the joint stays at rest while
//! |a_j| <= A_j, and one that would reverse stops instead), exactly over each period. The predicted
//! displacement x_j is so a lower bound of the motion; once |x_j| > `faults.arm_resolution` the sensor
//! is stuck (code `ArmStale`) and stays so until its reading changes. A reading that changes restarts
//! the prediction. The residual runs only once the law has run, so that the command is the
//! controller's own. A joint on (or beyond) a position limit whose predicted acceleration points
//! outwards is taken as held by its end stop, which the model does not have: no motion is predicted
//! for it.

use crate::config::Config;
use crate::hardware::Commands;
use model::Dynamics;
use nalgebra::{RealField, SVector};

/// The per-joint state of the residual.
#[derive(Clone, Copy, Debug)]
pub(super) struct ArmResidual<T, const NA: usize> {
    /// The previous reading (None before the first one, or after a non-finite one).
    previous: Option<[T; NA]>,
    /// Predicted least rate and displacement since the reading froze.
    rate: [T; NA],
    moved: [T; NA],
    /// Joints whose sensor the residual found stuck.
    stuck: [bool; NA],
    /// The commands written for the current period.
    applied: Commands<T, NA>,
}

impl<T: RealField + Copy, const NA: usize> ArmResidual<T, NA> {
    /// No reading seen, no effort applied.
    pub(super) fn new() -> Self {
        Self {
            previous: None,
            rate: [T::zero(); NA],
            moved: [T::zero(); NA],
            stuck: [false; NA],
            applied: Commands {
                wheel_duty: [T::zero(); 2],
                arm_effort: [T::zero(); NA],
            },
        }
    }

    /// Records the commands written at the end of a period (they act until the next sample).
    pub(super) fn written(&mut self, commands: &Commands<T, NA>) {
        self.applied = *commands;
    }

    /// Checks the reading of an accepted sample, dt s after the previous one, with the model at the
    /// configuration `q` of the last period the law ran with the arm's part replaced by the reading,
    /// the estimated velocities `nu` (the frozen joints' rates replaced by zero) and wheel speeds
    /// `wheel_speed` (rad/s); `active` is false until the law has run. True when a joint's sensor is
    /// stuck.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn check<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize>(
        &mut self,
        reading: &[T; NA],
        dt: T,
        active: bool,
        model: &D,
        q: &SVector<T, NQ>,
        nu: &SVector<T, NV>,
        wheel_speed: [T; 2],
        cfg: &Config<T, NA>,
    ) -> bool
    where
        D: Dynamics<T, NQ, NV, NU, NC>,
    {
        let previous = self.previous.replace(*reading);
        let frozen: [bool; NA] = core::array::from_fn(|j| {
            active
                && previous
                    .and_then(|p| p.get(j).copied())
                    .zip(reading.get(j))
                    .is_some_and(|(a, b)| a == *b)
        });
        if !frozen.contains(&true) {
            *self = Self {
                previous: Some(*reading),
                applied: self.applied,
                ..Self::new()
            };
            return false;
        }
        // The model only when a reading repeats: rare with a noisy sensor, short with a quiet one.
        // At the arm's current reading (the law's configuration is older when faults kept the law
        // from running) with the frozen joints at rest, the premise the residual tests: with the
        // configuration from before a 0.35 s fault and a frozen joint's filtered rate still at 17 rad/s
        // (arm7 whirled by its base, the joint pinned at its end stop), the Coriolis terms
        // predicted 660 rad/s^2 away from the stop that held it.
        let q = SVector::<T, NQ>::from_fn(|i, _| {
            i.checked_sub(3)
                .and_then(|j| reading.get(j))
                .copied()
                .unwrap_or(q[i])
        });
        let nu = SVector::<T, NV>::from_fn(|i, _| {
            if i.checked_sub(2).and_then(|j| frozen.get(j)) == Some(&true) {
                T::zero()
            } else {
                nu[i]
            }
        });
        let (q, nu) = (&q, &nu);
        let r = model.reduced_forward_terms(q, nu);
        let Some(factor) = model.factor_reduced_mass(&r.mbar) else {
            return self.stuck.contains(&true);
        };
        let lim = &cfg.limits;
        let share = cfg.faults.arm_residual_effort;
        let tau = SVector::<T, NU>::from_fn(|k, _| match k {
            0 | 1 => cfg.motor.torque_for_duty(
                self.applied
                    .wheel_duty
                    .get(k)
                    .copied()
                    .unwrap_or_else(T::zero),
                wheel_speed.get(k).copied().unwrap_or_else(T::zero),
            ),
            _ => self
                .applied
                .arm_effort
                .get(k - 2)
                .copied()
                .unwrap_or_else(T::zero),
        });
        let bound = SVector::<T, NU>::from_fn(|k, _| {
            share
                * match k {
                    0 | 1 => lim.wheel_torque,
                    _ => lim.arm_effort.get(k - 2).copied().unwrap_or_else(T::zero),
                }
        });
        let accel =
            model.solve_reduced_mass(&factor, &(model.reduced_input_map(&r.bbar, &tau) - r.bias));
        for j in 0..NA {
            let (Some(rate), Some(moved), Some(stuck)) = (
                self.rate.get_mut(j),
                self.moved.get_mut(j),
                self.stuck.get_mut(j),
            ) else {
                continue;
            };
            if !frozen.get(j).copied().unwrap_or(false) {
                *rate = T::zero();
                *moved = T::zero();
                *stuck = false;
                continue;
            }
            // Row 2 + j of Mbar^-1 Bbar (Mbar is symmetric): Bbar^T Mbar^-1 e_(2+j).
            let unit =
                SVector::<T, NV>::from_fn(|i, _| if i == j + 2 { T::one() } else { T::zero() });
            let row = model
                .reduced_input_map_transpose(&r.bbar, &model.solve_reduced_mass(&factor, &unit));
            let allowance = row
                .iter()
                .zip(bound.iter())
                .fold(T::zero(), |s, (p, f)| s + p.abs() * *f);
            let a = accel.get(j + 2).copied().unwrap_or_else(T::zero);
            if !(a.is_finite() && allowance.is_finite()) {
                continue;
            }
            // A joint on (or beyond) a position limit and pushed outwards may be held by its end
            // stop, a force the model does not have: no motion is predicted. Pushed inwards, it obeys
            // the residual like any other joint.
            let tolerance = cfg.faults.arm_resolution;
            let held = reading
                .get(j)
                .zip(lim.arm_position.get(j))
                .is_some_and(|(x, limits)| {
                    crate::faults::on_limit_towards(*x, *limits, a, tolerance)
                });
            if held {
                *rate = T::zero();
                *moved = T::zero();
                continue;
            }
            let (v, x) = least_motion(*rate, a, allowance, dt);
            *rate = v;
            *moved += x;
            *stuck |= moved.abs() > cfg.faults.arm_resolution;
        }
        self.stuck.contains(&true)
    }
}

/// One period dt of vdot = a - f, |f| <= A opposing the motion most, from rate v: the new rate and
/// the displacement. At rest the joint moves only when |a| > A; a moving joint that the friction
/// would reverse within the period stops where its rate reaches zero.
fn least_motion<T: RealField + Copy>(v: T, a: T, allowance: T, dt: T) -> (T, T) {
    let half = T::one() / (T::one() + T::one());
    let direction = if v != T::zero() {
        v.signum()
    } else if a.abs() > allowance {
        a.signum()
    } else {
        return (T::zero(), T::zero());
    };
    let net = a - allowance * direction;
    let v1 = v + net * dt;
    if v1 * direction < T::zero() {
        // Stops within the period, after v^2 / (2 |net|).
        return (T::zero(), -v * v * half / net);
    }
    (v1, (v + v1) * half * dt)
}
