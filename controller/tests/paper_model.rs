//! The controller on the generated paper model (`model::paper`): construction in f64 and f32 (by value
//! and in place), V4 against the separately generated reduced mass matrix, and closed-loop tracking
//! on the RK4 plant.

mod common;

use common::plant::Plant;
use controller::config::Sinusoid;
use controller::{Config, Hardware, Mode, MotorModel};
use model::Dynamics;
use model::paper::Model;
use nalgebra::{SVector, Vector4};

type Paper<T> = controller::controller_type!(T, model::paper);

/// The paper's 1 kg m^2 wheels on 5 cm radius make 2 I_w / r^2 = 800 kg of apparent mass, far beyond
/// what the paper's 20 mN m motors move: these tests use a gear of 30 and a modest speed. For the same
/// reason k4 = 40 would give the velocity loop a time constant Mbar_vv / k4 = 20 s; k4_v = 800 makes it 1 s.
fn config(mode: Mode) -> Config<f64, 2> {
    let mut cfg = Config::<f64, 2>::paper();
    cfg.mode = mode;
    cfg.motor = MotorModel::with_gear_ratio(30.0);
    cfg.limits.wheel_torque = cfg.motor.gear_ratio * cfg.motor.stall_torque();
    cfg.estimator.counts_per_turn = 2400.0 * 30.0;
    cfg.gains.k4 = [800.0, 40.0];
    cfg.reference.v = Sinusoid {
        bias: 0.3,
        amp: 0.0,
        freq: 0.0,
        phase: 0.0,
    };
    cfg
}

#[test]
fn builds_in_f64_and_f32() {
    assert!(Paper::<f64>::new(Model::default(), Config::paper()).is_ok());
    let m32 = Model::<f32>::new(Model::<f64>::default().params().cast::<f32>());
    assert!(Paper::<f32>::new(m32, Config::paper()).is_ok());
}

#[test]
fn computed_torque_tracks_the_paper_robot() {
    let model = Model::<f64>::default();
    let cfg = config(Mode::ComputedTorque);
    let mut ctl = Paper::new(model, cfg).unwrap();
    let [ax, _] = model.axle_offset();
    let mut plant = Plant::new(
        model,
        SVector::from([-ax, 0.0, 0.0, 0.0, 1.0]),
        cfg.estimator.counts_per_turn,
    );
    plant.motor = cfg.motor;
    let (mut pos2, mut arm2, mut n, mut checked_v4) = (0.0, 0.0, 0, 0);
    for i in 0..2000 {
        let s = plant.read();
        let out = ctl.step(&s);
        plant.write(&out.commands);
        let t = out.telemetry;
        if out.fault.is_fault() {
            continue;
        }
        // V4 with Mbar = S^T M S from the generated reduced mass matrix (a separately generated function).
        let q = SVector::from([
            plant.q[0],
            plant.q[1],
            t.pose[2],
            s.arm_positions[0],
            s.arm_positions[1],
        ]);
        let big_e = Vector4::new(t.e_c[0], t.e_c[1], t.r[0], t.r[1]);
        let [e1, e2, e3] = t.e;
        let v1 = 0.5 * (e1 * e1 + e2 * e2) + (1.0 - e3.cos()) / cfg.gains.k2;
        let v4 = v1 + 0.5 * (big_e.transpose() * model.reduced_mass_matrix(&q) * big_e).x;
        assert!(
            (t.v4 - v4).abs() < 1e-9 * (1.0 + v4.abs()),
            "V4 {} vs {v4}",
            t.v4
        );
        checked_v4 += 1;
        if i >= 1000 {
            let mid = plant.midpoint();
            pos2 += (mid[0] - t.reference_pose[0]).powi(2) + (mid[1] - t.reference_pose[1]).powi(2);
            let qd: [f64; 2] =
                std::array::from_fn(|j| cfg.reference.arm[j].value(t.reference_time));
            arm2 += (qd[0] - s.arm_positions[0]).powi(2) + (qd[1] - s.arm_positions[1]).powi(2);
            n += 1;
        }
    }
    let (pos, arm) = ((pos2 / n as f64).sqrt(), (arm2 / n as f64 / 2.0).sqrt());
    eprintln!("paper model, computed torque: position RMS {pos:.4} m, arm RMS {arm:.4} rad");
    assert!(checked_v4 > 1900);
    assert!(pos < 0.02, "position RMS {pos}");
    assert!(arm < 0.02, "arm RMS {arm}");
}

/// `new_in` (the firmware's construction, in f32) builds in its slot the controller `new` returns:
/// the same networks and, on a closed loop of the paper robot, commands equal to the bit on every
/// step. An invalid configuration is refused with the same error as `new`.
#[test]
fn new_in_builds_the_controller_new_returns() {
    let model = Model::<f64>::default();
    let cfg = config(Mode::Neural);
    let m32 = Model::<f32>::new(model.params().cast::<f32>());
    let c32 = controller::sim::pil::config_f32(&cfg);
    let mut by_value = Paper::<f32>::new(m32, c32).expect("valid");
    let mut slot = std::mem::MaybeUninit::uninit();
    let in_place = Paper::<f32>::new_in(&mut slot, m32, c32).expect("valid");
    for k in 0..18 {
        for j in 0..=18 {
            let v = by_value.nn_vehicle().first_layer(k, j);
            assert!(v.is_some() && v == in_place.nn_vehicle().first_layer(k, j));
            assert_eq!(
                by_value.nn_arm().first_layer(k, j),
                in_place.nn_arm().first_layer(k, j)
            );
        }
    }
    let [ax, _] = model.axle_offset();
    let mut plant = Plant::new(
        model,
        SVector::from([-ax, 0.0, 0.0, 0.0, 1.0]),
        cfg.estimator.counts_per_turn,
    );
    plant.motor = cfg.motor;
    let mut ran = 0;
    for _ in 0..1000 {
        let s = plant.read();
        let s32 = controller::Sensors {
            time: s.time as f32,
            wheel_counts: s.wheel_counts,
            arm_positions: s.arm_positions.map(|x| x as f32),
        };
        let (a, b) = (by_value.step(&s32), in_place.step(&s32));
        let bits = |c: &controller::Commands<f32, 2>| {
            c.wheel_duty
                .iter()
                .chain(c.arm_effort.iter())
                .map(|x| x.to_bits())
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&a.commands), bits(&b.commands));
        assert_eq!(a.fault, b.fault);
        ran += usize::from(!a.fault.is_fault());
        plant.write(&controller::Commands {
            wheel_duty: a.commands.wheel_duty.map(f64::from),
            arm_effort: a.commands.arm_effort.map(f64::from),
        });
    }
    assert!(ran > 900, "the law ran on {ran} of 1000 steps");
    let mut bad = c32;
    bad.nn_arm.hidden = 19;
    let mut slot = std::mem::MaybeUninit::uninit();
    let e = Paper::<f32>::new_in(&mut slot, m32, bad).expect_err("19 hidden units in NH = 18");
    assert_eq!(Some(e), Paper::<f32>::new(m32, bad).err());
}
