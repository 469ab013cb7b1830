//! Plant checks against closed forms: energy conservation, the constraint, straight lines and circles.
#![cfg(feature = "sim")]

mod common_sim;

use common_sim::Rig;
use controller::sim::{Disturbance, Plant};
use model::Dynamics;
use nalgebra::SVector;

type RigPlant = Plant<Rig, 5, 4, 4, 1>;

fn plant(rig: Rig, q0: [f64; 5], nu0: [f64; 4]) -> RigPlant {
    let mut p = RigPlant::new(rig, SVector::from(q0)).expect("dimensions fit");
    p.set_velocity(SVector::from(nu0));
    p
}

/// With no torques, no friction and no gravity the kinetic energy 1/2 nu^T Mbar nu is a constant of the
/// motion (Property 3: nu^T (Mbar_dot - 2 Cbar) nu = 0); RK4 at 1 kHz must keep it to 1e-6 over 10 s.
#[test]
fn energy_is_conserved_without_torques_friction_or_gravity() {
    let mut p = plant(
        Rig::default(),
        [0.3, -0.2, 0.4, 0.1, -0.5],
        [0.7, 0.9, 1.1, -0.6],
    );
    let e0 = p.kinetic_energy();
    let zero = SVector::<f64, 4>::zeros();
    let mut worst = 0.0_f64;
    for _ in 0..10_000 {
        p.step(&zero, 1e-3).expect("integrates");
        worst = worst.max(((p.kinetic_energy() - e0) / e0).abs());
    }
    assert!(worst < 1e-6, "relative energy drift {worst:e}");
    // The Coriolis coupling m d omega must actually have exchanged energy between v and omega.
    let nu = p.state().nu;
    assert!((nu[0] - 0.7).abs() > 1e-2, "v did not change: {nu}");
}

/// With gravity on the pendulum joint the total energy T + ml g (1 - cos q2) is conserved.
#[test]
fn total_energy_is_conserved_with_gravity() {
    let rig = Rig {
        g: 9.81,
        ml: 0.5,
        ..Rig::default()
    };
    let mut p = plant(rig, [0.0, 0.0, 0.0, 0.0, 1.0], [0.2, -0.3, 0.5, 0.0]);
    let energy = |p: &RigPlant| p.kinetic_energy() + rig.ml * rig.g * (1.0 - p.state().q[4].cos());
    let e0 = energy(&p);
    let zero = SVector::<f64, 4>::zeros();
    let mut worst = 0.0_f64;
    for _ in 0..10_000 {
        p.step(&zero, 1e-3).expect("integrates");
        worst = worst.max(((energy(&p) - e0) / e0).abs());
    }
    assert!(worst < 1e-6, "relative energy drift {worst:e}");
}

/// A(q) qdot = A(q) S(q) nu vanishes to rounding along a driven run with friction and disturbances.
#[test]
fn constraint_holds_along_a_driven_run() {
    use controller::sim::{Friction, FrictionParams};
    let mut p = plant(Rig::default(), [1.0, 2.0, 0.3, 0.0, 0.0], [0.0; 4])
        .with_friction(Friction::uniform(FrictionParams::PAPER))
        .with_disturbance(Disturbance::seeded([0.5, 0.2, 0.1, 0.1], 0.1, 2.0, 7));
    for k in 0..5_000 {
        let t = k as f64 * 1e-3;
        let tau = SVector::<f64, 4>::new(0.6 + 0.3 * t.sin(), 0.4, 0.5 * (2.0 * t).cos(), 0.3);
        p.step(&tau, 1e-3).expect("integrates");
        let res = p.constraint_residual()[0].abs();
        let speed = p.state().nu.norm().max(1.0);
        assert!(res <= 1e-13 * speed, "step {k}: A qdot = {res:e}");
    }
    assert!(p.state().nu[0].abs() > 0.1, "the run did not move");
}

/// Equal constant wheel rates with d = 0 drive a straight line: x = x0 + v t cos(theta0), and the wheel
/// angles are v t / r.
#[test]
fn straight_line_matches_closed_form() {
    let rig = Rig {
        d: 0.0,
        ..Rig::default()
    };
    let th = 0.7_f64;
    let v = 0.8;
    let mut p = plant(rig, [1.0, -1.0, th, 0.0, 0.0], [v, 0.0, 0.0, 0.0]);
    let zero = SVector::<f64, 4>::zeros();
    for _ in 0..2_000 {
        p.step(&zero, 1e-3).expect("integrates");
    }
    let s = p.state();
    let t = 2.0;
    assert!((s.q[0] - (1.0 + v * t * th.cos())).abs() < 1e-12);
    assert!((s.q[1] - (-1.0 + v * t * th.sin())).abs() < 1e-12);
    assert!((s.wheel_angles[0] - v * t / rig.r).abs() < 1e-9);
    assert!((s.wheel_angles[1] - v * t / rig.r).abs() < 1e-9);
}

/// Constant v and omega (d = 0, so Cbar = 0) trace a circle of radius v / omega; the wheel angles are
/// (v +- l omega) t / r.
#[test]
fn circle_matches_closed_form() {
    let rig = Rig {
        d: 0.0,
        ..Rig::default()
    };
    let (v, w) = (0.5, 0.4);
    let mut p = plant(rig, [0.0, 0.0, 0.0, 0.0, 0.0], [v, w, 0.0, 0.0]);
    let zero = SVector::<f64, 4>::zeros();
    for _ in 0..5_000 {
        p.step(&zero, 1e-3).expect("integrates");
    }
    let t = 5.0;
    let s = p.state();
    let rho = v / w;
    assert!(
        (s.q[0] - rho * (w * t).sin()).abs() < 1e-9,
        "x = {}",
        s.q[0]
    );
    assert!(
        (s.q[1] - rho * (1.0 - (w * t).cos())).abs() < 1e-9,
        "y = {}",
        s.q[1]
    );
    assert!((s.q[2] - w * t).abs() < 1e-12);
    assert!((s.wheel_angles[0] - (v + rig.l * w) * t / rig.r).abs() < 1e-9);
    assert!((s.wheel_angles[1] - (v - rig.l * w) * t / rig.r).abs() < 1e-9);
}

/// The disturbance is bounded by its amplitude, reproducible for a seed and differs between seeds.
#[test]
fn disturbance_is_bounded_and_seeded() {
    let amp = [1.0, 0.5, 0.2, 0.0];
    let a = Disturbance::<4>::seeded(amp, 0.1, 5.0, 3);
    let b = Disturbance::<4>::seeded(amp, 0.1, 5.0, 3);
    let c = Disturbance::<4>::seeded(amp, 0.1, 5.0, 4);
    let mut peak = [0.0_f64; 4];
    let mut differs = false;
    for k in 0..20_000 {
        let t = k as f64 * 1e-3;
        let (da, db, dc) = (a.at(t), b.at(t), c.at(t));
        assert_eq!(da, db);
        differs |= (da - dc).norm() > 1e-6;
        for i in 0..4 {
            assert!(da[i].abs() <= amp[i] + 1e-12);
            peak[i] = peak[i].max(da[i].abs());
        }
    }
    assert!(differs);
    assert!(peak[0] > 0.3 && peak[3] == 0.0, "peaks {peak:?}");
}

/// Sanity of the fixture itself against docs/design.md: A S = 0 at an arbitrary configuration.
#[test]
fn fixture_null_space_annihilates_constraint() {
    let rig = Rig::default();
    let q = SVector::<f64, 5>::new(0.1, 0.2, 1.3, 0.4, 0.5);
    let a_s = rig.constraint_matrix(&q) * rig.null_space(&q);
    assert!(a_s.norm() < 1e-15);
}

/// One RK4 step of qdot = S(q) nu, nudot = reduced_forward_dynamics(q, nu, tau), every stage evaluated
/// directly (its own sines and cosines): the reference the plant's step with rotated stage angles must
/// follow.
fn reference_rk4<D, const NQ: usize, const NV: usize, const NU: usize>(
    m: &D,
    q: SVector<f64, NQ>,
    nu: SVector<f64, NV>,
    tau: &SVector<f64, NU>,
    dt: f64,
) -> (SVector<f64, NQ>, SVector<f64, NV>)
where
    D: Dynamics<f64, NQ, NV, NU, 1>,
{
    let f = |q: &SVector<f64, NQ>, nu: &SVector<f64, NV>| {
        let nud = m
            .reduced_forward_dynamics(q, nu, tau)
            .expect("Mbar positive definite");
        (m.null_space(q) * nu, nud)
    };
    let (a1, b1) = f(&q, &nu);
    let (a2, b2) = f(&(q + a1 * (0.5 * dt)), &(nu + b1 * (0.5 * dt)));
    let (a3, b3) = f(&(q + a2 * (0.5 * dt)), &(nu + b2 * (0.5 * dt)));
    let (a4, b4) = f(&(q + a3 * dt), &(nu + b3 * dt));
    let w = dt / 6.0;
    (
        q + (a1 + a2 * 2.0 + a3 * 2.0 + a4) * w,
        nu + (b1 + b2 * 2.0 + b3 * 2.0 + b4) * w,
    )
}

/// The plant's RK4 stages 2 to 4 take their angles' sines and cosines by rotating the first stage's
/// (`model::trig::rotate`); a step of 0.1 s (increments beyond the rotation's range) evaluates them
/// instead. Either way each plant step must be what a direct evaluation of every stage gives from the
/// same state, to rounding, over 1 s of a generated robot under varying torques (steps that end with an
/// arm joint beyond its limits, where the plant's end stops act, are not compared).
fn rotated_stages_follow_the_direct_rk4<D, const NQ: usize, const NV: usize, const NU: usize>(
    m: D,
    dt: f64,
) where
    D: Dynamics<f64, NQ, NV, NU, 1> + Clone,
{
    // The arm at the middle of each joint's range (offset a little), so that the run stays inside.
    let q0: SVector<f64, NQ> = SVector::from_fn(|i, _| {
        let wiggle = 0.2 * ((i as f64) * 0.7 + 0.3).sin();
        match D::ARM_JOINTS.get(i.wrapping_sub(3)) {
            Some(a) if a.lower.is_finite() && a.upper.is_finite() => {
                0.5 * (a.lower + a.upper) + 0.1 * wiggle * (a.upper - a.lower)
            }
            _ => wiggle,
        }
    });
    // Rates that take each joint across a fifth of its range in a second at most.
    let nu0: SVector<f64, NV> = SVector::from_fn(|i, _| {
        let reach = match D::ARM_JOINTS.get(i.wrapping_sub(2)) {
            Some(a) if a.lower.is_finite() && a.upper.is_finite() => 0.2 * (a.upper - a.lower),
            _ => 0.4,
        };
        reach * ((i as f64) * 1.3 + 0.5).cos()
    });
    let mut p = Plant::<D, NQ, NV, NU, 1>::new(m.clone(), q0).expect("dimensions fit");
    p.set_velocity(nu0);
    let inside = |q: &SVector<f64, NQ>| {
        D::ARM_JOINTS
            .iter()
            .enumerate()
            .all(|(j, a)| q[3 + j] > a.lower && q[3 + j] < a.upper)
    };
    let steps = (1.0 / dt).round() as usize;
    let mut compared = 0;
    for k in 0..steps {
        let t = k as f64 * dt;
        let before = *p.state();
        // The torques that hold the present motion (gravity and bias), plus a varying part on the
        // wheels: the base turns and accelerates, the arm keeps its rates and stays in its ranges.
        let hold = m
            .inverse_dynamics(&before.q, &before.nu, &SVector::zeros())
            .expect("Bbar has full rank");
        let tau: SVector<f64, NU> = SVector::from_fn(|i, _| {
            hold[i]
                + if i < 2 {
                    0.3 * ((i as f64) + 2.0 * t).sin()
                } else {
                    0.0
                }
        });
        p.step(&tau, dt).expect("integrates");
        let (q, nu) = reference_rk4(&m, before.q, before.nu, &tau, dt);
        if !inside(&q) {
            continue;
        }
        compared += 1;
        let s = p.state();
        let scale = q.amax().max(nu.amax()).max(1.0);
        let (dq, dnu) = ((s.q - q).amax(), (s.nu - nu).amax());
        assert!(
            dq <= 1e-13 * scale && dnu <= 1e-12 * scale,
            "{}: step {k} at dt = {dt}: |dq| = {dq:e}, |dnu| = {dnu:e}",
            D::NAME
        );
    }
    assert!(
        compared * 2 > steps,
        "{}: only {compared} of {steps} steps inside the limits",
        D::NAME
    );
    // The run must have moved the angles well beyond rounding.
    assert!(
        (p.state().q - q0).amax() > 0.05,
        "{}: the robot did not move",
        D::NAME
    );
}

#[test]
fn rotated_stage_trigonometry_integrates_what_direct_evaluation_does() {
    rotated_stages_follow_the_direct_rk4::<_, 5, 4, 4>(model::paper::Model::<f64>::default(), 1e-3);
    rotated_stages_follow_the_direct_rk4::<_, 10, 9, 9>(model::arm7::Model::<f64>::default(), 1e-3);
    rotated_stages_follow_the_direct_rk4::<_, 13, 12, 12>(
        model::big13::Model::<f64>::default(),
        1e-3,
    );
    // 0.1 s steps: the stage increments exceed the rotation's range and are evaluated directly.
    rotated_stages_follow_the_direct_rk4::<_, 5, 4, 4>(model::paper::Model::<f64>::default(), 0.1);
}
