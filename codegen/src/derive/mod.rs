//! Symbolic derivation of the constrained dynamics M, C, G, A, S, B and the reduced model.
//!
//! Pipeline (one algorithm per file): [`params`] (symbols or numbers) ->
//! [`crba`] (M_f and G_f by the composite-rigid-body recursion in joint frames of the full
//! tree q_f = (x, y, theta, phi_R, phi_L, q_r)) -> [`kinematics`] (base-frame forward kinematics
//! and Jacobians) -> [`coriolis_recursive`] (C_f by Echeandia and Wensing's composite recursion
//! in the same joint frames) -> [`constraints`] (T, A, S from the wheel geometry) -> [`fold`]
//! (M, C, G, B) -> [`reduce`] (Mbar, Cbar, Gbar, Bbar); [`verify`](mod@verify) checks the structural
//! properties before anything is emitted.
//!
//! [`check`] holds the independent constructions the tests compare the pipeline with (M_f and
//! G_f from the energies, C_f from the body Jacobians and from the Christoffel symbols); the
//! derivation never calls them.

pub mod check;
pub mod constraints;
pub mod coriolis_recursive;
pub mod crba;
pub mod fold;
pub mod frames;
pub mod kinematics;
pub mod params;
pub mod reduce;
pub mod regressor;
pub mod regressor_base;
mod rnea;
pub mod sample;
pub mod verify;

pub use verify::{Method, PropertyCheck, VerifyOptions, VerifyReport, verify, verify_with};

use crate::Error;
use crate::description::Robot;
use crate::expr::{Arena, Id, Matrix};
use std::collections::BTreeMap;

/// A named inertial parameter (symbolic mode only).
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// Rust field identifier, e.g. `m_base_link` or `r`.
    pub field: String,
    /// The symbol `p.<field>`.
    pub symbol: Id,
    /// The description's value.
    pub default: f64,
    /// One-line documentation with the unit.
    pub doc: String,
}

/// The axle geometry in the base frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    /// The symbol `p.r`, or a constant in numeric mode.
    pub wheel_radius: Id,
    /// l: half the distance between the wheel centres, m (positive when the right wheel is at smaller y).
    pub axle_half_length: f64,
    /// a = (a_x, a_y): the axle midpoint in the base frame, m (the paper's d is -a_x).
    pub axle_offset: [f64; 2],
    /// s_R, s_L: +1 when the wheel's joint axis points along +y of the base frame, -1 along -y.
    pub wheel_signs: [f64; 2],
}

/// The derived symbolic model; every matrix lives in `arena`.
#[derive(Clone, Debug)]
pub struct Derived {
    /// The expression arena.
    pub arena: Arena,
    /// The description it came from.
    pub robot: Robot,
    /// Symbols `q.x`, `q.y`, `q.theta`, `q.<arm joint>` (NQ = 3 + n).
    pub q: Vec<Id>,
    /// Symbols `qd.<same>` (NQ).
    pub qd: Vec<Id>,
    /// Symbols `nu.v`, `nu.omega`, `nu.<arm joint>` (NV = 2 + n).
    pub nu: Vec<Id>,
    /// Symbolic mode: every inertial parameter and the wheel radius; numeric mode: empty.
    pub params: Vec<Param>,
    /// M (NQ x NQ).
    pub m: Matrix,
    /// C (NQ x NQ), a function of (q, qd).
    pub c: Matrix,
    /// G (NQ x 1).
    pub g: Matrix,
    /// b = C qd + G (NQ x 1), a function of (q, qd), by recursive Newton-Euler (never forming C).
    pub bias: Matrix,
    /// A (NC x NQ).
    pub a: Matrix,
    /// S (NQ x NV).
    pub s: Matrix,
    /// B (NQ x NU), NU = 2 + n.
    pub b: Matrix,
    /// Mbar (NV x NV).
    pub mbar: Matrix,
    /// Cbar (NV x NV), a function of (q, nu).
    pub cbar: Matrix,
    /// Gbar (NV x 1).
    pub gbar: Matrix,
    /// Bbar (NV x NU).
    pub bbar: Matrix,
    /// Axle geometry.
    pub geometry: Geometry,
    /// The entries of Mbar, Cbar, Gbar, Bbar (in that order, row-major) as derived, before the
    /// base yaw was set to 0 in them; [`verify()`] checks that this changed nothing.
    pub reduced_with_yaw: Vec<Id>,
}

/// The coordinate names of q: `x`, `y`, `theta`, then the arm joints in order.
pub fn coordinate_names(robot: &Robot) -> Vec<String> {
    let mut names: Vec<String> = ["x", "y", "theta"].iter().map(|s| s.to_string()).collect();
    names.extend(
        robot
            .arm_joints
            .iter()
            .map(|&j| robot.joints[j].name.clone()),
    );
    names
}

/// The velocity names of nu: `v`, `omega`, then the arm joints in order.
pub fn velocity_names(robot: &Robot) -> Vec<String> {
    let mut names: Vec<String> = ["v", "omega"].iter().map(|s| s.to_string()).collect();
    names.extend(
        robot
            .arm_joints
            .iter()
            .map(|&j| robot.joints[j].name.clone()),
    );
    names
}

/// Rejects numbers the expression arena cannot hold (the loader already refuses them;
/// a `Robot` built in code might not have been through it).
fn check_numbers(robot: &Robot) -> Result<(), Error> {
    let bad = |element: String, problem: &str| Error::Invalid {
        path: robot.source.clone(),
        element,
        problem: problem.to_owned(),
    };
    for l in &robot.links {
        let finite =
            l.mass.is_finite() && l.com.iter().chain(l.inertia.iter()).all(|x| x.is_finite());
        if !finite {
            return Err(bad(
                format!("link '{}'", l.name),
                "inertial values are not finite",
            ));
        }
    }
    for j in &robot.joints {
        let finite = j
            .origin_rotation
            .iter()
            .chain(j.origin_translation.iter())
            .chain(j.axis.iter());
        if !finite.into_iter().all(|x| x.is_finite()) {
            return Err(bad(
                format!("joint '{}'", j.name),
                "origin or axis is not finite",
            ));
        }
        if j.axis.norm() < 1e-12 {
            return Err(bad(format!("joint '{}'", j.name), "joint axis is zero"));
        }
    }
    let radius_ok = robot.wheel_radius.is_finite() && robot.wheel_radius > 0.0;
    if !radius_ok || !robot.gravity.is_finite() {
        return Err(bad(
            "base.wheel_radius".to_owned(),
            "wheel radius must be finite and positive, gravity finite",
        ));
    }
    Ok(())
}

/// The full tree up to C_f, shared by [`derive`] and [`check::routes`] (same symbols in the same order,
/// so both see identical expressions).
struct FullTree {
    a: Arena,
    q: Vec<Id>,
    qd: Vec<Id>,
    nu: Vec<Id>,
    p: params::ParamSet,
    /// Base-frame kinematics (the constraints and the cross-check routes use them).
    kin: kinematics::TreeKin,
    gf: Matrix,
    /// M_f by composite rigid bodies.
    mf: Matrix,
    cons: constraints::Constraints,
    /// qd_f = T qd, so C_f is evaluated on the rolling manifold.
    qd_f: Vec<Id>,
    rates: BTreeMap<Id, Id>,
    /// C_f by the composite recursion (what `derive` uses).
    cf: Matrix,
    /// b = C qd + G by recursive Newton-Euler, folded.
    bias: Matrix,
}

fn full_tree(robot: &Robot) -> Result<FullTree, Error> {
    check_numbers(robot)?;
    let mut a = Arena::with_capacity(1 << 16);
    let names = coordinate_names(robot);
    let q: Vec<Id> = names.iter().map(|n| a.sym(&format!("q.{n}"))).collect();
    let qd: Vec<Id> = names.iter().map(|n| a.sym(&format!("qd.{n}"))).collect();
    let nu: Vec<Id> = velocity_names(robot)
        .iter()
        .map(|n| a.sym(&format!("nu.{n}")))
        .collect();
    let nf = 5 + robot.arm_joints.len();
    let p = params::build(&mut a, robot);
    let kin = kinematics::tree(&mut a, robot, &p, &q[3..])?;
    let rec = crba::recursion(&mut a, robot, &p, &q[3..])?;
    let (mf, gf) = crba::mass_and_gravity(&mut a, &rec, robot.gravity, q[2], nf);
    let cons = constraints::derive(&mut a, robot, &kin, q[2], p.wheel_radius)?;
    let qd_f = cons.t.mul(&mut a, &Matrix::column(qd.clone())).data;
    let rates: BTreeMap<Id, Id> = q.iter().copied().zip(qd.iter().copied()).collect();
    let cf = coriolis_recursive::coriolis(&mut a, &rec, q[2], &qd_f, &rates);
    let bias = rnea::bias(&mut a, &rec, q[2], &cons.t, &qd_f, &rates, robot.gravity);
    Ok(FullTree {
        a,
        q,
        qd,
        nu,
        p,
        kin,
        gf,
        mf,
        cons,
        qd_f,
        rates,
        cf,
        bias,
    })
}

/// Derives the constrained and reduced dynamics of `robot` (see the module documentation).
///
/// Dimensions: NQ = 3 + n (q), NV = NU = 2 + n (nu, tau), NC = 1, NF = NQ + 2 (q_f).
pub fn derive(robot: &Robot) -> Result<Derived, Error> {
    let FullTree {
        mut a,
        q,
        qd,
        nu,
        p,
        gf,
        mf,
        cons,
        rates,
        cf,
        bias,
        ..
    } = full_tree(robot)?;
    let folded = fold::fold(&mut a, &mf, &cf, &gf, &cons.t, &rates);
    let qd_sub = reduce::qd_of_nu(&mut a, &cons.s, &qd, &nu);
    let q_rates: BTreeMap<Id, Id> = q.iter().map(|&x| (x, qd_sub[&rates[&x]])).collect();
    let red = reduce::reduce(&mut a, &folded, &cons.s, &q_rates, &qd_sub);
    // Flat ground and vertical gravity make the reduced dynamics in the body velocities nu
    // invariant under moving and yawing the whole robot, so Mbar, Cbar, Gbar, Bbar depend on
    // q_r only: evaluating them at theta = 0 drops the yaw terms that would cancel at run time.
    let reduced_with_yaw: Vec<Id> = [&red.mbar, &red.cbar, &red.gbar, &red.bbar]
        .iter()
        .flat_map(|m| m.data.iter().copied())
        .collect();
    let zero = a.num(0.0);
    let at_zero_yaw: BTreeMap<Id, Id> = [(q[2], zero)].into_iter().collect();
    let mut yaw_free = |m: &Matrix| Matrix {
        rows: m.rows,
        cols: m.cols,
        data: a.substitute(&m.data, &at_zero_yaw),
    };
    let (mbar, cbar, gbar, bbar) = (
        yaw_free(&red.mbar),
        yaw_free(&red.cbar),
        yaw_free(&red.gbar),
        yaw_free(&red.bbar),
    );
    Ok(Derived {
        arena: a,
        robot: robot.clone(),
        q,
        qd,
        nu,
        params: p.params,
        m: folded.m,
        c: folded.c,
        g: folded.g,
        bias,
        a: cons.a,
        s: cons.s,
        b: folded.b,
        mbar,
        cbar,
        gbar,
        bbar,
        geometry: cons.geometry,
        reduced_with_yaw,
    })
}
