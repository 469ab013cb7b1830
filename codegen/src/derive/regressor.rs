//! The identification regressor: Mbar(q) nudot + Cbar(q, nu) nu + Gbar(q) = Y(q, nu, nudot) theta.
//!
//! theta holds ten standard inertial parameters per lumped link, in `Robot::links` order:
//! (m, m c_x, m c_y, m c_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz) with c the centre of mass in link
//! axes and I_o = I_c + m (c^T c 1 - c c^T) the inertia about the link frame's origin (the joint
//! frame) in link axes. A spatial inertia about a frame's origin is (m, h = m c, I_o), linear in
//! these ten numbers, and the whole derivation (composite inertias, forces, folding, projection)
//! is linear in the spatial inertias, so the reduced left-hand side is linear in theta.
//!
//! The derivation is rerun with each link's own spatial inertia built from theta symbols
//! (`crba::recursion_with`); the kinematic parameters (the wheel radius `p.r`) stay the
//! model's symbols. Column j of Y is the left-hand side with theta_j = 1 and every other theta
//! symbol 0 (exact, the expression being linear); [`regressor`] checks the linearity numerically
//! before returning.

use super::crba::{Inertia, recursion_with};
use super::sample::Sampler;
use super::{Derived, constraints, coriolis_recursive, crba, fold, kinematics, params, reduce};
use crate::Error;
use crate::expr::{Arena, Evaluator, Id, Matrix};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use std::collections::BTreeMap;

/// The ten standard parameters of one link, as name prefixes (`m_<link>`, `mx_<link>`, ...).
pub const PREFIXES: [&str; 10] = ["m", "mx", "my", "mz", "xx", "xy", "xz", "yy", "yz", "zz"];

/// Random states and parameter sets at which Y theta must equal the derived left-hand side.
const LINEARITY_STATES: usize = 8;

/// The regressor of one model, in an arena holding the model's symbols.
#[derive(Clone, Debug)]
pub struct Regressor {
    /// The standard parameters' names, NTH = 10 per link.
    pub names: Vec<String>,
    /// The acceleration symbols `nudot.<velocity>` (NV).
    pub nudot: Vec<Id>,
    /// Y (NV x NTH), a function of (q, nu, nudot) and the kinematic parameters.
    pub y: Matrix,
}

/// A uniform double in [lo, hi) from 53 random bits.
pub(crate) fn uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    lo + (hi - lo) * u
}

/// Derives Y for `d` in `arena` (a copy of `d.arena`, so `d`'s symbols are valid in it).
///
/// # Errors
/// The derivation's errors, or [`Error::Generate`] when Y theta differs from the left-hand side
/// at a random state (the left-hand side would not be linear in theta).
pub fn regressor(arena: &mut Arena, d: &Derived) -> Result<Regressor, Error> {
    let robot = &d.robot;
    let a = arena;
    let p = params::build(a, robot);
    let mut names = Vec::with_capacity(10 * robot.links.len());
    let mut theta = Vec::with_capacity(10 * robot.links.len());
    let mut own = Vec::with_capacity(robot.links.len());
    for link in &robot.links {
        let s = params::sanitize(&link.name);
        let t: Vec<Id> = PREFIXES
            .iter()
            .map(|pre| {
                names.push(format!("{pre}_{s}"));
                a.sym(&format!("theta.{pre}_{s}"))
            })
            .collect();
        theta.extend_from_slice(&t);
        // Inertia's order is xx, yy, zz, xy, xz, yz.
        own.push(Inertia {
            m: t[0],
            h: [t[1], t[2], t[3]],
            i: [t[4], t[7], t[9], t[5], t[6], t[8]],
        });
    }
    let q = &d.q;
    let nf = 5 + robot.arm_joints.len();
    let kin = kinematics::tree(a, robot, &p, &q[3..])?;
    let rec = recursion_with(a, robot, &p, &q[3..], Some(&own))?;
    let (mf, gf) = crba::mass_and_gravity(a, &rec, robot.gravity, q[2], nf);
    let cons = constraints::derive(a, robot, &kin, q[2], p.wheel_radius)?;
    let qd_f = cons.t.mul(a, &Matrix::column(d.qd.clone())).data;
    let rates: BTreeMap<Id, Id> = q.iter().copied().zip(d.qd.iter().copied()).collect();
    let cf = coriolis_recursive::coriolis(a, &rec, q[2], &qd_f, &rates);
    let folded = fold::fold(a, &mf, &cf, &gf, &cons.t, &rates);
    let qd_sub = reduce::qd_of_nu(a, &cons.s, &d.qd, &d.nu);
    let q_rates: BTreeMap<Id, Id> = q.iter().map(|&x| (x, qd_sub[&rates[&x]])).collect();
    let red = reduce::reduce(a, &folded, &cons.s, &q_rates, &qd_sub);
    let nudot: Vec<Id> = super::velocity_names(robot)
        .iter()
        .map(|n| a.sym(&format!("nudot.{n}")))
        .collect();
    let m_nudot = red.mbar.mul(a, &Matrix::column(nudot.clone()));
    let c_nu = red.cbar.mul(a, &Matrix::column(d.nu.clone()));
    let lhs = m_nudot.add(a, &c_nu).add(a, &red.gbar);
    // The reduced terms do not depend on the base pose (the verifier proves it for the model):
    // like the generated reduced functions, Y is evaluated at zero yaw.
    let zero = a.num(0.0);
    let one = a.num(1.0);
    let nv = d.nu.len();
    let mut y = Matrix::zeros(a, nv, theta.len());
    for (j, &tj) in theta.iter().enumerate() {
        let mut map: BTreeMap<Id, Id> = theta.iter().map(|&t| (t, zero)).collect();
        map.insert(tj, one);
        map.insert(q[2], zero);
        let col = a.substitute(&lhs.data, &map);
        for (i, e) in col.into_iter().enumerate() {
            y.set(i, j, e);
        }
    }
    let at_zero_yaw: BTreeMap<Id, Id> = [(q[2], zero)].into_iter().collect();
    let lhs0 = a.substitute(&lhs.data, &at_zero_yaw);
    check_linear(a, d, &theta, &nudot, &y, &lhs0)?;
    Ok(Regressor { names, nudot, y })
}

/// Y theta = lhs at [`LINEARITY_STATES`] random states with random theta (to 1e-9 relative).
fn check_linear(
    a: &Arena,
    d: &Derived,
    theta: &[Id],
    nudot: &[Id],
    y: &Matrix,
    lhs: &[Id],
) -> Result<(), Error> {
    let mut roots = y.data.clone();
    roots.extend_from_slice(lhs);
    let ev = Evaluator::new(a, &roots);
    let mut sampler = Sampler::new(d, 0x1D_5EED);
    let mut rng = ChaCha8Rng::seed_from_u64(0x1D_0001);
    let (nv, nth) = (y.rows, y.cols);
    for _ in 0..LINEARITY_STATES {
        let mut env = sampler.next_state();
        for &s in nudot {
            env.insert(s, uniform(&mut rng, -2.0, 2.0));
        }
        let th: Vec<f64> = theta.iter().map(|_| uniform(&mut rng, -1.0, 1.0)).collect();
        for (&s, &v) in theta.iter().zip(&th) {
            env.insert(s, v);
        }
        let v = ev.eval_map(&env)?;
        let (yv, lv) = v.split_at(nv * nth);
        for i in 0..nv {
            let (mut sum, mut scale) = (0.0f64, 0.0f64);
            for j in 0..nth {
                let t = yv[i * nth + j] * th[j];
                sum += t;
                scale = scale.max(t.abs());
            }
            if (sum - lv[i]).abs() > 1e-9 * (scale + lv[i].abs()).max(1e-300) {
                return Err(Error::Generate {
                    path: d.robot.source.clone(),
                    element: format!("regressor row {i}"),
                    problem: format!(
                        "Y theta = {sum:e} but the left-hand side is {:e}: not linear in the inertial parameters",
                        lv[i]
                    ),
                });
            }
        }
    }
    Ok(())
}
