//! The arm's end stops: the hardware's mechanical stops at the URDF position limits of every revolute
//! or prismatic joint that has both limits.
//!
//! A stop is inelastic. When a plant step ends with joint j beyond its limit, q_j is put back on the
//! limit. The joint's rate into the stop is then removed by the impulse the stop applies, which keeps
//! the rest of the robot's momentum consistent (the impulse the plant's static friction applies is
//! built the same way): with P = Mbar^-1 and b_j the joint's column of Bbar (w_j = b_j^T nu),
//! delta nu = P b_j lambda with lambda = -w_j / (b_j^T P b_j), so that b_j^T (nu + delta nu) = 0.
//! A rate away from the stop is left as it is, so the joint leaves the stop freely.
//!
//! A joint inside its range is not touched: the check is two comparisons per joint, so a run that never
//! reaches a stop is bit for bit the same as without stops.

use model::Dynamics;
use nalgebra::SVector;

/// The limits of the arm joints of a model that have stops (both URDF limits finite, lower < upper),
/// by arm joint: entry j for q_{3 + j}, -inf and +inf for a joint without a stop, which no position
/// is beyond. Found once, when the plant is built: found from `D::ARM_JOINTS` at every plant step,
/// they cost about 18 instructions a step more. Read in joint order, the test whether any joint is
/// beyond a limit is two comparisons a joint and no branch (about 15 instructions a step on the
/// paper robot's two stops, against about 50 through a list of the bounded joints).
#[derive(Clone, Copy, Debug)]
pub struct Stops<const NU: usize> {
    lower: [f64; NU],
    upper: [f64; NU],
}

impl<const NU: usize> Stops<NU> {
    /// The stops of model type `D`.
    pub fn of<D, const NQ: usize, const NV: usize, const NC: usize>() -> Self
    where
        D: Dynamics<f64, NQ, NV, NU, NC>,
    {
        let mut lower = [f64::NEG_INFINITY; NU];
        let mut upper = [f64::INFINITY; NU];
        let bounded = D::ARM_JOINTS
            .iter()
            .enumerate()
            .filter(|(_, joint)| joint.is_bounded() && joint.lower < joint.upper);
        for (j, joint) in bounded {
            if let (Some(lo), Some(up)) = (lower.get_mut(j), upper.get_mut(j)) {
                (*lo, *up) = (joint.lower, joint.upper);
            }
        }
        Self { lower, upper }
    }
}

/// Puts every joint of `stops` (the bounded arm joints of `D::ARM_JOINTS`) that `q` has beyond a
/// limit back on that limit, and removes its rate into the stop from nu by the stop's impulse (see the module
/// documentation). Arm joint j is coordinate 3 + j of q and input 2 + j of Bbar. Returns whether a
/// joint was at a stop. Joints are handled one after the other; an impulse that gives another stopped
/// joint a small rate into its stop again is removed on the next pass (at most NA passes).
pub fn apply<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize>(
    model: &D,
    stops: &Stops<NU>,
    q: &mut SVector<f64, NQ>,
    nu: &mut SVector<f64, NV>,
) -> bool
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    // Nothing to do while every arm joint is within its limits (a NaN is beyond none, as below).
    let arm = q.as_slice().get(3..).unwrap_or(&[]);
    let beyond = arm
        .iter()
        .zip(&stops.lower)
        .zip(&stops.upper)
        .fold(false, |b, ((x, lo), up)| b | (x > up) | (x < lo));
    if !beyond {
        return false;
    }
    // (joint index, +1 at the upper stop, -1 at the lower one) for every joint at a stop.
    let mut at_stop = [(0usize, 0.0f64); NU];
    let mut n = 0;
    // A joint without a stop has infinite limits, which no position (NaN included) is beyond.
    for (j, (&lower, &upper)) in stops.lower.iter().zip(&stops.upper).enumerate() {
        let Some(qj) = q.get_mut(3 + j) else {
            continue;
        };
        let side = if *qj > upper {
            *qj = upper;
            1.0
        } else if *qj < lower {
            *qj = lower;
            -1.0
        } else {
            continue;
        };
        if let Some(slot) = at_stop.get_mut(n) {
            *slot = (j, side);
            n += 1;
        }
    }
    if n == 0 {
        return false;
    }
    let bbar = model.reduced_input_matrix(q);
    let Some(factor) = model.reduced_mass_factor(q) else {
        return true;
    };
    for _ in 0..n {
        let mut moved = false;
        for &(j, side) in at_stop.iter().take(n) {
            if 2 + j >= NU {
                continue;
            }
            let b = bbar.column(2 + j).into_owned();
            let w = b.dot(nu);
            if w * side <= 0.0 {
                continue;
            }
            let pb = model.solve_reduced_mass(&factor, &b);
            let a = b.dot(&pb);
            if a.is_finite() && a > 0.0 {
                *nu += pb * (-w / a);
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
    true
}
