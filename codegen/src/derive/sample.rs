//! Seeded random states (q, qd, nu, parameters at their defaults) for numeric property checks.

use super::Derived;
use crate::description::JointKind;
use crate::expr::Id;
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// A deterministic source of states for one derived model.
#[derive(Clone, Debug)]
pub struct Sampler {
    rng: ChaCha8Rng,
    /// (symbol, lower, upper) for every q, qd and nu symbol.
    ranges: Vec<(Id, f64, f64)>,
    /// Fixed bindings: the parameters at their defaults.
    fixed: BTreeMap<Id, f64>,
}

impl Sampler {
    /// Positions within joint limits (theta and continuous joints in [-pi, pi], x, y in
    /// [-5, 5] m, unlimited prismatic joints in [-0.5, 0.5] m), rates in [-2, 2].
    pub fn new(d: &Derived, seed: u64) -> Sampler {
        let robot = &d.robot;
        let mut ranges = vec![(d.q[0], -5.0, 5.0), (d.q[1], -5.0, 5.0), (d.q[2], -PI, PI)];
        for (k, &j) in robot.arm_joints.iter().enumerate() {
            let joint = &robot.joints[j];
            let (lo, hi) = match (joint.kind, joint.limit) {
                (JointKind::Continuous, _) => (-PI, PI),
                (_, Some(l)) if l.lower.is_finite() && l.upper.is_finite() && l.lower < l.upper => {
                    (l.lower, l.upper)
                }
                (JointKind::Prismatic, _) => (-0.5, 0.5),
                _ => (-PI, PI),
            };
            ranges.push((d.q[3 + k], lo, hi));
        }
        ranges.extend(d.qd.iter().chain(&d.nu).map(|&s| (s, -2.0, 2.0)));
        let fixed = d.params.iter().map(|p| (p.symbol, p.default)).collect();
        Sampler {
            rng: ChaCha8Rng::seed_from_u64(seed),
            ranges,
            fixed,
        }
    }

    /// The next state as a symbol -> value map.
    pub fn next_state(&mut self) -> BTreeMap<Id, f64> {
        let mut env = self.fixed.clone();
        for &(s, lo, hi) in &self.ranges {
            // 53 random bits give a uniform double in [0, 1).
            let u = (self.rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
            env.insert(s, lo + (hi - lo) * u);
        }
        env
    }
}
