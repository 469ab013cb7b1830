//! Stick-slip friction checks: rest below breakaway, motion above it against an independent ODE,
//! no sign chattering while sliding, and a clean stop.
#![cfg(feature = "sim")]

mod common_sim;

use common_sim::Rig;
use controller::sim::{Friction, FrictionParams, Plant, SlipMode};
use nalgebra::SVector;

type RigPlant = Plant<Rig, 5, 4, 4, 1>;

const DT: f64 = 1e-3;

fn at_rest(friction: FrictionParams) -> RigPlant {
    RigPlant::new(Rig::default(), SVector::from([0.5, -0.5, 0.3, 0.2, -0.1]))
        .expect("dimensions fit")
        .with_friction(Friction::uniform(friction))
}

/// Torques below the breakaway level 0.22 N m, on one wheel, both wheels and an arm joint, leave the
/// robot exactly where it was: no creep after 2 s.
#[test]
fn below_breakaway_stays_at_rest_without_drift() {
    for tau in [
        [0.1, 0.0, 0.0, 0.0],
        [0.2, 0.21, 0.0, 0.0],
        [0.0, 0.0, 0.219, -0.15],
        [0.15, -0.15, 0.1, 0.1],
    ] {
        let mut p = at_rest(FrictionParams::PAPER);
        let q0 = p.state().q;
        let tau = SVector::from(tau);
        for _ in 0..2_000 {
            p.step(&tau, DT).expect("integrates");
        }
        let s = p.state();
        assert_eq!(s.q, q0, "tau {tau:?}: drifted to {}", s.q);
        assert_eq!(s.wheel_angles, [0.0, 0.0]);
        assert!(p.modes().iter().all(|m| *m == SlipMode::Stick));
        // The holding force equals the applied torque (nothing else acts on a body at rest).
        let f = p.friction_output();
        assert!((f - tau).norm() < 1e-9, "holding force {f} for tau {tau}");
    }
}

/// Above breakaway the robot drives straight; its speed follows the independent 1-D ODE
/// (m + 2 I_w / r^2) vdot = (2 / r) (tau - a0 - a1 exp(-a2 v / r)), integrated here by fine Euler steps,
/// and the arm joint follows j1 qddot = tau - a0 - a1 exp(-a2 qdot).
#[test]
fn above_breakaway_moves_like_the_slip_law() {
    let fp = FrictionParams::PAPER;
    let rig = Rig::default();
    let mut p = at_rest(fp);
    let tau = SVector::from([0.5, 0.5, 0.4, 0.0]);
    for _ in 0..1_000 {
        p.step(&tau, DT).expect("integrates");
    }
    let (mut v, mut qd) = (0.0_f64, 0.0_f64);
    let h = 1e-6;
    let m_eff = rig.m + 2.0 * rig.iw / (rig.r * rig.r);
    for _ in 0..1_000_000 {
        let fw = fp.a0 + fp.a1 * (-fp.a2 * (v / rig.r).abs()).exp();
        v += h * 2.0 / rig.r * (0.5 - fw) / m_eff;
        let fa = fp.a0 + fp.a1 * (-fp.a2 * qd.abs()).exp();
        qd += h * (0.4 - fa) / rig.j1;
    }
    let nu = p.state().nu;
    assert!((nu[0] - v).abs() < 1e-4 * v, "v = {} vs ODE {v}", nu[0]);
    assert!(nu[1].abs() < 1e-12, "omega = {}", nu[1]);
    assert!(
        (nu[2] - qd).abs() < 1e-4 * qd,
        "qdot1 = {} vs ODE {qd}",
        nu[2]
    );
    assert_eq!(p.modes()[0], SlipMode::SlipPositive);
    assert_eq!(p.modes()[3], SlipMode::Stick);
}

/// Steady sliding under torque + viscous friction: the friction output never changes sign and the mode
/// never leaves SlipPositive once the joint has broken away.
#[test]
fn steady_sliding_does_not_chatter() {
    let fp = FrictionParams {
        viscous: 5.0,
        ..FrictionParams::PAPER
    };
    let mut p = at_rest(fp);
    let tau = SVector::from([0.0, 0.0, 0.3, 0.0]);
    let mut broke_away = None;
    for k in 0..3_000 {
        p.step(&tau, DT).expect("integrates");
        if broke_away.is_none() && p.modes()[2] == SlipMode::SlipPositive {
            broke_away = Some(k);
        }
        if let Some(k0) = broke_away
            && k > k0
        {
            assert_eq!(p.modes()[2], SlipMode::SlipPositive, "step {k}");
            assert!(
                p.friction_output()[2] > 0.0,
                "step {k}: friction {}",
                p.friction_output()[2]
            );
        }
    }
    assert_eq!(broke_away, Some(0));
    // Steady state (time constant j1 / b = 0.2 s): 0.3 = 0.2 + 0.02 exp(-0.01 w) + 5 w, solved by bisection as the oracle.
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if fp.slip(mid, 1.0) < 0.3 {
            lo = mid
        } else {
            hi = mid
        }
    }
    assert!(
        (p.state().nu[2] - lo).abs() < 1e-6,
        "steady rate {} vs {lo}",
        p.state().nu[2]
    );
}

/// A wheel rolling freely decelerates under friction, stops, and then stays stopped: no sign flips of
/// the friction after the stop and no creep.
#[test]
fn coasting_robot_stops_cleanly() {
    let mut p = at_rest(FrictionParams::PAPER);
    p.set_velocity(SVector::from([0.3, 0.0, 0.5, -0.2]));
    let zero = SVector::<f64, 4>::zeros();
    let mut stop = None;
    for k in 0..3_000 {
        p.step(&zero, DT).expect("integrates");
        if stop.is_none() && p.modes().iter().all(|m| *m == SlipMode::Stick) {
            stop = Some((k, p.state().q));
        }
    }
    let (k_stop, q_stop) = stop.expect("the robot stops");
    // v0 / decel with decel = (2/r) 0.22 / m_eff bounds the stopping time from below.
    assert!(k_stop > 100, "stopped after {k_stop} steps");
    assert_eq!(p.state().q, q_stop, "crept after stopping");
    assert_eq!(p.state().nu, SVector::<f64, 4>::zeros());
    assert!(p.friction_output().norm() < 1e-12);
}

/// The literal paper law and the slip law agree away from zero; breakaway is a0 + a1.
#[test]
fn slip_law_matches_the_paper() {
    let fp = FrictionParams::PAPER;
    for w in [-50.0, -1.0, -1e-3, 1e-3, 2.0, 80.0_f64] {
        let expect = w.signum() * (0.2 + 0.02 * (-0.01 * w.abs()).exp());
        assert!((fp.literal(w) - expect).abs() < 1e-15);
        assert!((fp.slip(w, w.signum()) - expect).abs() < 1e-15);
    }
    assert_eq!(fp.literal(0.0), 0.0);
    assert!((fp.breakaway() - 0.22).abs() < 1e-15);
}

/// Friction never does positive work: on arm7 (ten coordinates, nine with friction) driven by
/// square-wave torques above breakaway, so that its joints reverse every few tenths of a second and
/// push each other through the mass matrix, every coordinate that slides at a step's start (outside
/// the dead band) gets a friction force that opposes its rate, -f w <= 0 (`friction_output` has the
/// sign of the rate it resists). A coordinate released from a stick test slid towards the force it
/// had needed to stay, even when it was moving the other way; its friction then pushed it along,
/// step after step, until it stuck dead from a speed friction cannot stop within a step.
#[test]
fn friction_always_opposes_a_sliding_coordinate() {
    use model::{Dynamics, arm7};
    let model = arm7::Model::default();
    let mut q0 = SVector::<f64, { arm7::NQ }>::zeros();
    for (j, joint) in arm7::ARM_JOINTS.iter().enumerate() {
        q0[3 + j] = 0.5 * (joint.lower + joint.upper);
    }
    let friction = Friction::<{ arm7::NU }>::uniform(FrictionParams::PAPER);
    let mut p = Plant::<_, { arm7::NQ }, { arm7::NV }, { arm7::NU }, { arm7::NC }>::new(model, q0)
        .expect("dimensions fit")
        .with_friction(friction);
    // Square waves of incommensurate periods, a few times each input's breakaway (0.22 N m).
    let amplitude = [1.5, -1.2, 6.0, 5.0, 4.0, 3.0, 0.8, 0.7, 0.5];
    let period = [0.9, 1.3, 0.37, 0.53, 0.29, 0.41, 0.23, 0.31, 0.19];
    let (mut sliding, mut checked) = (0usize, 0usize);
    for k in 0..6_000 {
        let t = k as f64 * DT;
        let tau = SVector::<f64, { arm7::NU }>::from_fn(|i, _| {
            let phase = (t / period[i]).fract();
            if phase < 0.5 {
                amplitude[i]
            } else {
                -amplitude[i]
            }
        });
        let s = *p.state();
        let w = model.reduced_input_matrix(&s.q).transpose() * s.nu;
        p.step(&tau, DT).expect("integrates");
        let f = p.friction_output();
        for i in 0..arm7::NU {
            checked += 1;
            if p.modes()[i] == SlipMode::Stick || w[i].abs() < friction.dead_band {
                continue;
            }
            sliding += 1;
            assert!(
                f[i] * w[i] > 0.0,
                "step {k}, input {i}: friction {} on a coordinate moving at {} rad/s (mode {:?})",
                f[i],
                w[i],
                p.modes()[i]
            );
        }
    }
    // The drive keeps most coordinates sliding most of the time, so the check has something to see.
    assert!(
        sliding > checked / 2,
        "{sliding} of {checked} coordinate steps slid"
    );
}
