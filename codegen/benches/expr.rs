//! Criterion benchmark of the expression engine on a 7-link spatial chain.
//!
//! The set: forward kinematics of a chain of 7 revolute joints about alternating
//! z, y, x axes with constant link offsets (end-effector rotation and position),
//! the 12x7 Jacobian of those 12 entries, and its time derivative along the joint
//! rates: what a dynamics derivation does per link, at arm scale.
//! Run: `cargo bench -p codegen --bench expr`.

use codegen::expr::emit::{FnSpec, Output, emit_fn, render_file};
use codegen::expr::{Arena, Id, Matrix, dag_ops};
use criterion::{Criterion, criterion_group, criterion_main};
use quote::quote;
use std::collections::BTreeMap;
use std::hint::black_box;
use std::time::Instant;

const LINKS: usize = 7;

fn rot(a: &mut Arena, axis: usize, t: Id) -> Matrix {
    let (c, s) = (a.cos(t), a.sin(t));
    let ns = a.neg(s);
    let (o, z) = (a.num(1.0), a.num(0.0));
    let data = match axis {
        0 => vec![o, z, z, z, c, ns, z, s, c],
        1 => vec![c, z, s, z, o, z, ns, z, c],
        _ => vec![c, ns, z, s, c, z, z, z, o],
    };
    Matrix {
        rows: 3,
        cols: 3,
        data,
    }
}

/// Rotation and position of the end effector: 12 expressions.
fn kinematics(a: &mut Arena, q: &[Id]) -> Vec<Id> {
    let mut r = Matrix::identity(a, 3);
    let mut p = Matrix::zeros(a, 3, 1);
    for (i, &qi) in q.iter().enumerate() {
        let ri = rot(a, [2, 1, 0][i % 3], qi);
        r = r.mul(a, &ri);
        let off: Vec<Id> = [
            0.05 + 0.01 * i as f64,
            -0.02 * i as f64,
            0.3 - 0.013 * i as f64,
        ]
        .iter()
        .map(|&v| a.num(v))
        .collect();
        let d = r.mul(a, &Matrix::column(off));
        p = p.add(a, &d);
    }
    let mut out = r.data;
    out.extend(p.data);
    out
}

/// The Jacobian (row-major, 12 x LINKS) of `f` by `q`.
fn jacobian(a: &mut Arena, f: &[Id], q: &[Id]) -> Vec<Id> {
    let cols: Vec<Vec<Id>> = q.iter().map(|&x| a.diff_many(f, x)).collect();
    (0..f.len())
        .flat_map(|i| cols.iter().map(move |c| c[i]))
        .collect()
}

struct Set {
    arena: Arena,
    q: Vec<Id>,
    qd: Vec<Id>,
    outputs: Vec<Output>,
}

fn build_all() -> Set {
    let mut a = Arena::default();
    let q: Vec<Id> = (0..LINKS).map(|i| a.sym(&format!("q.{i}"))).collect();
    let qd: Vec<Id> = (0..LINKS).map(|i| a.sym(&format!("qd.{i}"))).collect();
    let fk = kinematics(&mut a, &q);
    let j = jacobian(&mut a, &fk, &q);
    let rates: BTreeMap<Id, Id> = q.iter().copied().zip(qd.iter().copied()).collect();
    let jd = a.time_derivative(&j, &rates);
    let outputs = vec![
        Output {
            name: "fk".into(),
            rows: 12,
            cols: 1,
            data: fk,
        },
        Output {
            name: "jacobian".into(),
            rows: 12,
            cols: LINKS,
            data: j,
        },
        Output {
            name: "jacobian_dot".into(),
            rows: 12,
            cols: LINKS,
            data: jd,
        },
    ];
    Set {
        arena: a,
        q,
        qd,
        outputs,
    }
}

fn spec(s: &Set) -> FnSpec {
    let mut bindings: Vec<(Id, proc_macro2::TokenStream)> =
        s.q.iter()
            .enumerate()
            .map(|(i, &x)| (x, quote!(q[#i])))
            .collect();
    bindings.extend(s.qd.iter().enumerate().map(|(i, &x)| (x, quote!(qd[#i]))));
    FnSpec {
        name: "chain7".into(),
        doc: "Kinematics, Jacobian and its time derivative of a 7-link chain.".into(),
        args: quote!(q: &nalgebra::SVector<T, 7>, qd: &nalgebra::SVector<T, 7>),
        bindings,
        outputs: s.outputs.clone(),
        sin_cos: None,
        sin_cos_batch: None,
        prelude: Vec::new(),
        prelude_ops: Default::default(),
        ret_struct: None,
    }
}

fn emit(s: &Set) -> String {
    let (ts, _) = emit_fn(&s.arena, &spec(s)).expect("emit");
    render_file(ts).expect("render")
}

/// One-off size and throughput report, printed before the timed runs.
fn report() {
    let t = Instant::now();
    let s = build_all();
    let build = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let (ts, stats) = emit_fn(&s.arena, &spec(&s)).expect("emit");
    let src = render_file(ts).expect("render");
    let em = t.elapsed().as_secs_f64();
    let n = s.arena.len();
    let all: Vec<Id> = s
        .outputs
        .iter()
        .flat_map(|o| o.data.iter().copied())
        .collect();
    eprintln!(
        "chain7: {n} nodes, {:.1} bytes/node (Node = {} bytes), build+diff {:.1} ms ({:.2} M nodes/s), emit+render {:.1} ms, \
         {} lines; ops tree {} / dag {} / emitted {}; {} temporaries",
        s.arena.heap_bytes() as f64 / n as f64,
        std::mem::size_of::<codegen::expr::Node>(),
        build * 1e3,
        n as f64 / build / 1e6,
        em * 1e3,
        src.lines().count(),
        stats.ops_before.total,
        dag_ops(&s.arena, &all).total,
        stats.ops_after.total,
        stats.temporaries
    );
}

fn bench(c: &mut Criterion) {
    report();
    c.bench_function("chain7/build_kinematics", |b| {
        b.iter(|| {
            let mut a = Arena::default();
            let q: Vec<Id> = (0..LINKS).map(|i| a.sym(&format!("q.{i}"))).collect();
            black_box(kinematics(&mut a, &q));
        })
    });
    c.bench_function("chain7/build_diff_all", |b| {
        b.iter(|| black_box(build_all().arena.len()))
    });
    let s = build_all();
    c.bench_function("chain7/emit_render", |b| {
        b.iter(|| black_box(emit(&s).len()))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
