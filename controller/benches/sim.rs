//! Criterion benchmark: the paper's 100 s scenario with the plant at 1 kHz (RK4, friction), no file output.
//!
//! Each sample is one whole 100 s run, timed by this thread's CPU time (`/proc/thread-self/schedstat`,
//! so time spent waiting for a core on a loaded machine is excluded); the wall-clock figure is printed
//! once per case as well.

use controller::sim::scenario::Scenario;
use criterion::{Criterion, criterion_group, criterion_main};
use model::paper;
use std::path::Path;
use std::time::{Duration, Instant};

fn scenario(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join(format!("{name}.yaml"));
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// CPU time of the calling thread, or None where /proc does not provide it.
fn thread_cpu() -> Option<Duration> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace()
        .next()?
        .parse()
        .ok()
        .map(Duration::from_nanos)
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("sim_100s");
    group.sample_size(10);
    let cases = [
        ("fig7_friction_nn", "nn", 1000.0),
        ("fig7_friction_nn", "feedback", 1000.0),
        ("fig7_friction_nn", "nn", 100.0),
        ("fig9_experiment", "nn", 100.0),
    ];
    for (name, variant, rate) in cases {
        let mut s = scenario(name);
        s.controller_rate = rate;
        s.duration = 100.0;
        let (nominal, plant) =
            controller::sim_models!(paper, &s, Path::new(name)).unwrap_or_else(|e| panic!("{e}"));
        let variants = vec![variant.to_string()];
        let once = |s: &Scenario| {
            controller::run_robot!(
                run_scenario,
                paper,
                s,
                &nominal,
                &plant,
                Some(&variants),
                &mut |_, _| {}
            )
            .unwrap_or_else(|e| panic!("{e}"))
        };
        let t0 = Instant::now();
        std::hint::black_box(once(&s));
        eprintln!(
            "{name}/{variant}/ctrl {rate} Hz: one run {:.3} s wall",
            t0.elapsed().as_secs_f64()
        );
        group.bench_function(format!("{name}/{variant}/plant_1kHz/ctrl_{rate}Hz"), |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let (c0, w0) = (thread_cpu(), Instant::now());
                    std::hint::black_box(once(&s));
                    total += match (c0, thread_cpu()) {
                        (Some(a), Some(b)) => b.saturating_sub(a),
                        _ => w0.elapsed(),
                    };
                }
                total
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
