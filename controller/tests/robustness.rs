//! Arbitrary sensor inputs (NaN, inf, random clocks and counters) never produce a non-finite or
//! out-of-limit output, and the network weights stay within their documented bound.

mod common;

use common::fixture::{Ctl, Fixture};
use controller::nn::{NnConfig, Rvfl};
use controller::{Config, FaultCode, Mode, Sensors, StepOutput};
use proptest::prelude::*;

/// A float that is usually ordinary and sometimes NaN, +-inf, huge or tiny.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -4.0..4.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => prop::num::f64::ANY,
    ]
}

/// A perturbation applied to an otherwise sane sample.
#[derive(Clone, Debug)]
enum Glitch {
    None,
    Time(f64),
    Counts(i32, i32),
    Arm(f64, f64),
}

fn glitch() -> impl Strategy<Value = Glitch> {
    prop_oneof![
        8 => Just(Glitch::None),
        1 => wild().prop_map(Glitch::Time),
        1 => (any::<i32>(), any::<i32>()).prop_map(|(a, b)| Glitch::Counts(a, b)),
        1 => (wild(), wild()).prop_map(|(a, b)| Glitch::Arm(a, b)),
    ]
}

fn check(out: &StepOutput<f64, 2>, cfg: &Config<f64, 2>) -> Result<(), TestCaseError> {
    let c = &out.commands;
    for d in c.wheel_duty {
        prop_assert!(d.is_finite() && d.abs() <= cfg.limits.duty, "duty {d}");
    }
    for (a, l) in c.arm_effort.iter().zip(cfg.limits.arm_effort) {
        prop_assert!(a.is_finite() && a.abs() <= l, "arm effort {a}");
    }
    let t = &out.telemetry;
    let scalars = [t.time, t.reference_time, t.e_norm, t.v4, t.e_bound];
    let arrays: [&[f64]; 20] = [
        &t.reference_pose,
        &t.pose,
        &t.velocity,
        &t.e,
        &t.v_c,
        &t.v_c_dot,
        &t.e_c,
        &t.e_r,
        &t.r,
        &t.nn_vehicle,
        &t.nn_arm,
        &t.feedforward_vehicle,
        &t.feedforward_arm,
        &t.taubar_v,
        &t.wheel_torque,
        &t.wheel_speed,
        &t.weight_norms,
        &c.wheel_duty,
        &c.arm_effort,
        &scalars,
    ];
    for a in arrays {
        prop_assert!(
            a.iter().all(|x| x.is_finite()),
            "non-finite telemetry {a:?}"
        );
    }
    for w in t.wheel_torque {
        prop_assert!(w.abs() <= cfg.limits.wheel_torque * (1.0 + 1e-12));
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn outputs_are_finite_and_limited(
        mode in prop_oneof![Just(Mode::Feedback), Just(Mode::Neural), Just(Mode::ComputedTorque), Just(Mode::ComputedTorqueNeural)],
        steps in prop::collection::vec((glitch(), -30i32..30, -30i32..30, -0.05..0.05f64, -0.05..0.05f64, 0.8..1.2f64), 1..120),
    ) {
        let mut cfg = Config::<f64, 2>::paper();
        cfg.mode = mode;
        cfg.faults.recovery_samples = 1;
        // Without the hold every faulted step writes zero duty (the hold is checked in closed_loop.rs
        // and, with its limits, by the fault soak).
        cfg.faults.hold_time = 0.0;
        let mut ctl = Ctl::new(Fixture::default(), cfg).unwrap();
        let (mut t, mut counts, mut arm) = (0.0, [0i32; 2], [0.0f64; 2]);
        for (g, dr, dl, a1, a2, jitter) in steps {
            t += 0.01 * jitter;
            counts = [counts[0].wrapping_add(dr), counts[1].wrapping_add(dl)];
            arm = [(arm[0] + a1).clamp(-3.0, 3.0), (arm[1] + a2).clamp(-3.0, 3.0)];
            let mut s = Sensors { time: t, wheel_counts: counts, arm_positions: arm };
            match g {
                Glitch::None => {}
                Glitch::Time(x) => s.time = x,
                Glitch::Counts(a, b) => s.wheel_counts = [a, b],
                Glitch::Arm(a, b) => s.arm_positions = [a, b],
            }
            let out = ctl.step(&s);
            check(&out, &cfg)?;
            if out.fault != FaultCode::None {
                prop_assert_eq!(out.commands.wheel_duty, [0.0, 0.0]);
            }
        }
    }
}

/// Long random excitation with the projection alone (k6 = 0) and with the e-modification alone
/// (w_max huge): the norms never exceed w_max, respectively sqrt(L + 1) / k6.
#[test]
fn weights_stay_bounded_under_long_random_excitation() {
    use rand_chacha::ChaCha8Rng;
    use rand_core::{Rng, SeedableRng};
    let mut chacha = ChaCha8Rng::seed_from_u64(7);
    let mut uniform = move |lo: f64, hi: f64| {
        lo + (hi - lo) * ((chacha.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    };
    for (k6, w_max) in [(0.0, 3.0), (1.0, 1e9), (0.5, 1e9), (2.0, 1.0)] {
        let mut cfg = NnConfig::<f64>::paper_vehicle();
        cfg.w_max = w_max;
        cfg.learning_rate = 100.0;
        let mut net = Rvfl::<f64, 2, 18, 18>::new(&cfg, 18);
        let bound = net.weight_bound(k6);
        let expected = if k6 > 0.0 {
            (19.0f64.sqrt() / k6).min(w_max)
        } else {
            w_max
        };
        assert!((bound - expected).abs() < 1e-12);
        let mut peak: f64 = 0.0;
        for _ in 0..25_000 {
            let x: [f64; 18] = std::array::from_fn(|_| uniform(-50.0, 50.0));
            let e = [uniform(-20.0, 20.0), uniform(-20.0, 20.0)];
            // ||E|| includes the arm error as well, so it is at least ||e||; sometimes pass less on purpose.
            let big_e = (e[0] * e[0] + e[1] * e[1]).sqrt() * uniform(0.5, 3.0);
            net.forward(&x);
            net.update(&e, big_e, k6, 0.01);
            let n = net.weight_norm();
            assert!(n.is_finite());
            peak = peak.max(n);
            if k6 > 0.0 {
                for row in net.weights() {
                    assert!((row[0] * row[0] + row[1] * row[1]).sqrt() <= 1.0 / k6 * (1.0 + 1e-12));
                }
            }
        }
        assert!(
            peak <= bound * (1.0 + 1e-12),
            "k6 {k6}: peak {peak} > bound {bound}"
        );
        // The excitation is strong enough to reach a good part of the bound: the test can fail.
        assert!(
            peak > 0.3 * bound,
            "k6 {k6}: peak {peak} far below bound {bound}"
        );
    }
}

#[test]
fn invalid_configs_are_rejected() {
    let mut cfg = Config::<f64, 2>::paper();
    cfg.gains.k1 = f64::NAN;
    assert!(matches!(
        Ctl::new(Fixture::default(), cfg),
        Err(controller::Error::Config {
            field: "gains.k1",
            ..
        })
    ));
    let mut cfg = Config::<f64, 2>::paper();
    cfg.nn_arm.hidden = 0;
    assert!(Ctl::new(Fixture::default(), cfg).is_err());
    // Networks larger than the controller type's capacity (18 inputs, 18 hidden units) are refused,
    // naming the network and both sizes.
    let mut cfg = Config::<f64, 2>::paper();
    cfg.nn_arm.hidden = 24;
    let e = Ctl::new(Fixture::default(), cfg).expect_err("24 hidden units in an NH = 18 network");
    assert!(matches!(
        e,
        controller::Error::NetworkSize {
            field: "nn_arm",
            inputs: 18,
            hidden: 24,
            input_capacity: 18,
            hidden_capacity: 18,
        }
    ));
    assert!(
        e.to_string()
            .starts_with("config field nn_arm: 18 inputs and 24 hidden units")
    );
    let mut cfg = Config::<f64, 2>::paper();
    cfg.nn_vehicle.inputs[9] = Some((controller::nn::Signal::Nu, 1.0));
    assert!(matches!(
        Ctl::new(Fixture::default(), cfg),
        Err(controller::Error::NetworkSize {
            field: "nn_vehicle",
            inputs: 20,
            ..
        })
    ));
    let mut cfg = Config::<f64, 2>::paper();
    cfg.limits.arm_position[1] = (1.0, -1.0);
    assert!(Ctl::new(Fixture::default(), cfg).is_err());
    let bad = Fixture {
        r: 0.0,
        ..Fixture::default()
    };
    assert!(Ctl::new(bad, Config::paper()).is_err());
}

#[test]
fn fast_tanh_is_close_to_tanh_and_bounded() {
    use controller::nn::fast_tanh;
    let mut worst: f64 = 0.0;
    for i in -200_000..=200_000 {
        let x = i as f64 * 1e-4;
        let y = fast_tanh(x);
        assert!(y.abs() <= 1.0);
        worst = worst.max((y - x.tanh()).abs());
        let y32 = fast_tanh(x as f32);
        assert!(
            y32.abs() <= 1.0 && (f64::from(y32) - x.tanh()).abs() < 2e-6,
            "f32 at {x}"
        );
    }
    assert!(worst < 1e-6, "max error {worst}");
    for x in [1e300, -1e300, f64::INFINITY, f64::NEG_INFINITY] {
        assert!((fast_tanh(x).abs() - 1.0).abs() < 1e-6);
    }
    // Odd and monotone on a grid.
    let mut prev = -1.0;
    for i in -1000..=1000 {
        let x = i as f64 * 0.01;
        assert_eq!(fast_tanh(-x), -fast_tanh(x));
        assert!(fast_tanh(x) >= prev);
        prev = fast_tanh(x);
    }
}

/// The forward pass against a direct evaluation of W^T (1, tanh(V^T (1, x))) with the exact tanh, and the
/// tuning step against the written-out update; V is reproducible from the seed.
#[test]
fn forward_and_update_match_direct_evaluation() {
    let cfg = NnConfig::<f64>::paper_arm();
    let mut net = Rvfl::<f64, 2, 18, 18>::new(&cfg, 18);
    let again = Rvfl::<f64, 2, 18, 18>::new(&cfg, 18);
    let other = Rvfl::<f64, 2, 18, 18>::new(&NnConfig { seed: 99, ..cfg }, 18);
    assert_eq!(net.sizes(), (18, 18));
    let bound = 1.0 / 18f64.sqrt();
    let mut differs = false;
    for k in 0..18 {
        for j in 0..19 {
            let v = net.first_layer(k, j).unwrap();
            assert!(v.abs() <= bound && v == again.first_layer(k, j).unwrap());
            differs |= v != other.first_layer(k, j).unwrap();
        }
    }
    assert!(differs && net.first_layer(18, 0).is_none() && net.first_layer(0, 19).is_none());
    let x: Vec<f64> = (0..18).map(|i| (i as f64 * 0.7).sin() * 2.0).collect();
    let sigma: Vec<f64> = std::iter::once(1.0)
        .chain((0..18).map(|k| {
            let z = net.first_layer(k, 0).unwrap()
                + (0..18)
                    .map(|j| net.first_layer(k, j + 1).unwrap() * x[j])
                    .sum::<f64>();
            z.tanh()
        }))
        .collect();
    assert_eq!(net.forward(&x), [0.0, 0.0]);
    // One update from W = 0 with ||E|| = 2 and k6 = 0.5: W = dt f sigma e^T / (1 + dt f k6 ||E||).
    let (e, dt, f) = ([0.3, -0.4], 0.01, 1.0);
    net.update(&e, 2.0, 0.5, dt);
    let leak = 1.0 / (1.0 + dt * f * 0.5 * 2.0);
    for (k, row) in net.weights().enumerate() {
        for i in 0..2 {
            assert!((row[i] - dt * f * sigma[k] * e[i] * leak).abs() < 1e-8);
        }
    }
    let y = net.forward(&x);
    for (i, yi) in y.iter().enumerate() {
        let direct: f64 = net.weights().zip(&sigma).map(|(w, s)| w[i] * s).sum();
        assert!((yi - direct).abs() < 1e-8, "{yi} vs {direct}");
    }
}
