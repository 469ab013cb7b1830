//! One full controller step on the generated paper model: estimator, kinematic law, both 18-18-2
//! networks, tuning update, model-based torque mapping, limits and the V4 monitor; f64 and f32.
//! Each case is timed twice: by this thread's CPU time (group `cpu`) and by the wall clock (group `wall`).

use controller::nn::{NnConfig, Rvfl, fast_tanh};
use controller::{Config, Mode, Sensors};
use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use model::paper::Model;
use nalgebra::RealField;
use std::hint::black_box;
use std::time::{Duration, Instant};

type Paper<T> = controller::controller_type!(T, model::paper);

/// A sane sample k of a slowly moving synthetic robot, so that the control law runs on every call.
fn sample<T: RealField + Copy>(k: u64) -> Sensors<T, 2> {
    let t = k as f64 * 0.01;
    let counts = [(k * 7) as i32, (k * 6) as i32];
    let arm = [0.3 * (0.5 * t).sin(), 0.2 * (0.3 * t).cos()];
    Sensors {
        time: nalgebra::convert::<f64, T>(t),
        wheel_counts: counts,
        arm_positions: arm.map(nalgebra::convert::<f64, T>),
    }
}

/// CPU time of this thread (Linux: sum_exec_runtime in /proc/thread-self/schedstat, ns), so that the
/// figures do not include time spent waiting for a core on a loaded machine; None elsewhere.
fn thread_cpu_time() -> Option<Duration> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace()
        .next()?
        .parse::<u64>()
        .ok()
        .map(Duration::from_nanos)
}

/// Which clock times the loop.
#[derive(Clone, Copy)]
enum Clock {
    Wall,
    ThreadCpu,
}

/// Times `step` in chunks of at most 20 000 periods on a fresh controller (so f32 time stamps stay
/// precise), and checks that no step of the timed loop was a fault (the law ran every time).
/// The thread CPU clock only advances at scheduler ticks, so CPU-timed samples run at least 100 000
/// steps and are scaled back to the requested iteration count.
fn bench_mode<T: RealField + Copy>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    model: Model<T>,
    mode: Mode,
    clock: Clock,
) {
    let mut cfg = Config::<T, 2>::paper();
    cfg.mode = mode;
    if name.ends_with("no_monitor") {
        cfg.monitor.enabled = false;
    }
    g.bench_function(name, |b| {
        b.iter_custom(|iters| {
            let run = match clock {
                Clock::Wall => iters,
                Clock::ThreadCpu => iters.max(100_000),
            };
            let mut total = Duration::ZERO;
            let mut left = run;
            while left > 0 {
                let n = left.min(20_000);
                left -= n;
                let mut ctl = Paper::<T>::new(model, cfg).expect("paper configuration is valid");
                for k in 0..10 {
                    ctl.step(&sample::<T>(k));
                }
                let samples: Vec<Sensors<T, 2>> = (10..10 + n).map(sample::<T>).collect();
                let mut faults = 0u64;
                let (start, cpu0) = (Instant::now(), thread_cpu_time());
                for s in &samples {
                    let out = ctl.step(black_box(s));
                    faults += u64::from(out.fault.is_fault());
                    black_box(out);
                }
                let wall = start.elapsed();
                total += match (clock, cpu0, thread_cpu_time()) {
                    (Clock::ThreadCpu, Some(a), Some(b)) => b.saturating_sub(a),
                    _ => wall,
                };
                assert_eq!(faults, 0, "{name}: the law did not run on every step");
            }
            total.mul_f64(iters as f64 / run as f64)
        })
    });
}

fn steps(c: &mut Criterion) {
    let m64 = Model::<f64>::default();
    let m32 = Model::<f32>::new(m64.params().cast::<f32>());
    for (group, clock) in [("cpu", Clock::ThreadCpu), ("wall", Clock::Wall)] {
        let mut g = c.benchmark_group(group);
        if let Clock::ThreadCpu = clock {
            g.sample_size(20);
        }
        bench_mode(&mut g, "step_f64_neural", m64, Mode::Neural, clock);
        bench_mode(&mut g, "step_f32_neural", m32, Mode::Neural, clock);
        bench_mode(&mut g, "step_f64_feedback", m64, Mode::Feedback, clock);
        bench_mode(
            &mut g,
            "step_f64_computed_torque_neural",
            m64,
            Mode::ComputedTorqueNeural,
            clock,
        );
        bench_mode(
            &mut g,
            "step_f64_neural_no_monitor",
            m64,
            Mode::Neural,
            clock,
        );
        g.finish();
    }
    // One network alone (18 inputs, 18 hidden units, 2 outputs): forward pass plus tuning step.
    let mut net = Rvfl::<f64, 2, 18, 18>::new(&NnConfig::paper_vehicle(), 18);
    let x: [f64; 32] = std::array::from_fn(|i| (i as f64 * 0.37).sin());
    let mut g = c.benchmark_group("parts");
    g.bench_function("rvfl_18_18_2_forward_update_f64_wall", |b| {
        b.iter(|| {
            let y = net.forward(black_box(&x));
            net.update(&[0.1, -0.2], 0.5, 1.0, 0.01);
            black_box(y)
        })
    });
    g.bench_function("fast_tanh_f64_wall", |b| {
        b.iter(|| fast_tanh(black_box(0.37f64)))
    });
    g.bench_function("libm_tanh_f64_wall", |b| {
        b.iter(|| black_box(0.37f64).tanh())
    });
    g.finish();
}

criterion_group!(benches, steps);
criterion_main!(benches);
