//! One full controller step on the generated paper model: estimator, kinematic law, both 18-18-2
//! networks, tuning update, model-based torque mapping, limits and the V4 monitor; f64 and f32.

use controller::{Config, Controller, Mode, Sensors};
use criterion::{Criterion, criterion_group, criterion_main};
use model::paper::Model;
use nalgebra::RealField;
use std::hint::black_box;
use std::time::{Duration, Instant};

type Paper<T> = Controller<T, Model<T>, 5, 4, 4, 1, 2>;

/// A sane sample k of a slowly moving synthetic robot, so that the control law runs on every call.
fn sample<T: RealField + Copy>(k: u64) -> Sensors<T, 2> {
    let t = k as f64 * 0.01;
    let counts = [(k * 7) as i32, (k * 6) as i32];
    let arm = [0.3 * (0.5 * t).sin(), 0.2 * (0.3 * t).cos()];
    Sensors { time: nalgebra::convert::<f64, T>(t), wheel_counts: counts, arm_positions: arm.map(nalgebra::convert::<f64, T>) }
}

/// Times `step` in chunks of at most 20 000 periods on a fresh controller (so f32 time stamps stay
/// precise), and checks that no step of the timed loop was a fault (the law ran every time).
fn bench_mode<T: RealField + Copy>(c: &mut Criterion, name: &str, model: Model<T>, mode: Mode) {
    let mut cfg = Config::<T, 2>::paper();
    cfg.mode = mode;
    c.bench_function(name, |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            let mut left = iters;
            while left > 0 {
                let n = left.min(20_000);
                left -= n;
                let mut ctl = Paper::<T>::new(model, cfg).expect("paper configuration is valid");
                for k in 0..10 {
                    ctl.step(&sample::<T>(k));
                }
                let samples: Vec<Sensors<T, 2>> = (10..10 + n).map(sample::<T>).collect();
                let mut faults = 0u64;
                let start = Instant::now();
                for s in &samples {
                    let out = ctl.step(black_box(s));
                    faults += u64::from(out.fault.is_fault());
                    black_box(out);
                }
                total += start.elapsed();
                assert_eq!(faults, 0, "{name}: the law did not run on every step");
            }
            total
        })
    });
}

fn steps(c: &mut Criterion) {
    let m64 = Model::<f64>::default();
    let m32 = Model::<f32>::new(m64.params.cast::<f32>());
    bench_mode(c, "step_f64_neural", m64, Mode::Neural);
    bench_mode(c, "step_f32_neural", m32, Mode::Neural);
    bench_mode(c, "step_f64_feedback", m64, Mode::Feedback);
    bench_mode(c, "step_f64_computed_torque_neural", m64, Mode::ComputedTorqueNeural);
}

criterion_group!(benches, steps);
criterion_main!(benches);
