//! Criterion benchmark: the paper's 100 s scenario (plant 1 kHz RK4, controller 1 kHz), without file output.

use controller::sim::scenario::Scenario;
use controller::sim::{paper_params, run};
use criterion::{Criterion, criterion_group, criterion_main};
use std::path::Path;

fn scenario(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios").join(format!("{name}.yaml"));
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("sim");
    group.sample_size(10);
    for (name, variant) in [("fig7_friction_nn", "nn"), ("fig7_friction_nn", "feedback"), ("fig9_experiment", "nn")] {
        let s = scenario(name);
        let path = Path::new(name);
        let (nominal, plant) = paper_params::models(&s, path).unwrap_or_else(|e| panic!("{e}"));
        let variants = vec![variant.to_string()];
        group.bench_function(format!("{name}/{variant}/{}s", s.duration), |b| {
            b.iter(|| {
                run::run_scenario::<_, 5, 4, 4, 1, 2>(&s, &nominal, &plant, Some(&variants), &mut |_, _| {})
                    .unwrap_or_else(|e| panic!("{e}"))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
