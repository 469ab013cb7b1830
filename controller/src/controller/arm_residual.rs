//! The stuck-arm-sensor residual: the motion the applied effort predicts, against a reading that does
//! not move.
//!
//! The estimator catches a sensor that sticks while its joint moves fast (a reading repeated to the bit
//! right after a period faster than `faults.arm_stale_speed`). A joint moving slowly when its sensor
//! sticks gives no such sign, but it still obeys its effort, and the law's effort grows as the
//! reference moves away from the stuck reading. While joint j's reading repeats to the bit, the residual
//! integrates the least motion the applied effort u_j can produce from rest,
//!
//!   m_j vdot_j = u_j - g_j - f_j,   |f_j| <= F_j,
//!
//! with m_j = Mbar_jj and g_j = Gbar_j, the model's reduced inertia and gravity at the last
//! configuration where the law ran, and f_j the friction of level F_j that opposes the motion most (a
//! Coulomb law: the joint stays at rest while |u_j - g_j| <= F_j). F_j = `faults.arm_residual_effort`
//! times the joint's effort limit stands for the friction, the coupling with the other joints and the
//! model's error, none of which the controller knows. Integrated exactly over each period for the
//! effort written in it (a joint that would reverse stops instead), the predicted displacement
//! x_j is a lower bound of the motion; once |x_j| > `faults.arm_resolution` the sensor is stuck
//! (code `ArmStale`) and stays so until its reading changes. A reading that changes restarts the
//! prediction. The residual runs only once the law has run, so that the effort is the controller's own.

use crate::config::Config;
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
    /// The arm effort written for the current period.
    applied: [T; NA],
}

impl<T: RealField + Copy, const NA: usize> ArmResidual<T, NA> {
    /// No reading seen, no effort applied.
    pub(super) fn new() -> Self {
        Self {
            previous: None,
            rate: [T::zero(); NA],
            moved: [T::zero(); NA],
            stuck: [false; NA],
            applied: [T::zero(); NA],
        }
    }

    /// Records the arm effort written at the end of a period (it acts until the next sample).
    pub(super) fn written(&mut self, effort: &[T; NA]) {
        self.applied = *effort;
    }

    /// Checks the reading of an accepted sample, dt s after the previous one, with the model at the
    /// configuration `q` of the last period the law ran; `active` is false until the law has run.
    /// True when a joint's sensor is stuck.
    pub(super) fn check<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize>(
        &mut self,
        reading: &[T; NA],
        dt: T,
        active: bool,
        model: &D,
        q: &SVector<T, NQ>,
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
        let g = model.reduced_gravity_vector(q);
        let m = model.reduced_mass_matrix(q);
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
            let mass = m.get((j + 2, j + 2)).copied().unwrap_or_else(T::zero);
            let force = self.applied.get(j).copied().unwrap_or_else(T::zero)
                - g.get(j + 2).copied().unwrap_or_else(T::zero);
            let allowance = cfg.faults.arm_residual_effort
                * cfg.limits.arm_effort.get(j).copied().unwrap_or_else(T::zero);
            if !(mass.is_finite() && mass > T::zero() && force.is_finite()) {
                continue;
            }
            let (v, x) = least_motion(*rate, force, allowance, mass, dt);
            *rate = v;
            *moved += x;
            *stuck |= moved.abs() > cfg.faults.arm_resolution;
        }
        self.stuck.contains(&true)
    }
}

/// One period dt of m vdot = F - f, |f| <= F_a opposing the motion most, from rate v: the new rate
/// and the displacement. At rest the joint moves only when |F| > F_a; a moving joint that the
/// friction would reverse within the period stops where its rate reaches zero.
fn least_motion<T: RealField + Copy>(v: T, force: T, allowance: T, mass: T, dt: T) -> (T, T) {
    let half = T::one() / (T::one() + T::one());
    let direction = if v != T::zero() {
        v.signum()
    } else if force.abs() > allowance {
        force.signum()
    } else {
        return (T::zero(), T::zero());
    };
    let a = (force - allowance * direction) / mass;
    let v1 = v + a * dt;
    if v1 * direction < T::zero() || (v == T::zero() && a * direction <= T::zero()) {
        // Stops within the period, after v^2 / (2 |a|).
        let x = if a == T::zero() {
            T::zero()
        } else {
            -v * v * half / a
        };
        return (T::zero(), x);
    }
    (v1, (v + v1) * half * dt)
}
