//! Deep DAGs: every pass is iterative, so a 1_000_000-deep chain cannot overflow the stack.
//!
//! The chain is e_0 = x, e_{k+1} = (e_k + c) * y, alternating sums and products so
//! that nothing flattens. Closed forms are the oracle:
//! e_n = y^n x + c (y + ... + y^n) and de_n/dx = y^n.

use codegen::expr::emit::{FnSpec, Output, emit_fn, render_file};
use codegen::expr::nf::{self, NfError, NfLimits};
use codegen::expr::{Arena, Evaluator, Id, dag_ops, tree_ops};
use quote::quote;
use std::collections::BTreeMap;

fn chain(a: &mut Arena, n: usize) -> (Id, Id, Id, Id) {
    let (x, y) = (a.sym("x"), a.sym("y"));
    let c = a.num(0.5);
    let mut e = x;
    for _ in 0..n {
        let s = a.add(&[e, c]);
        e = a.mul(&[s, y]);
    }
    (e, x, y, c)
}

fn closed_form(n: i32, x: f64, y: f64, c: f64) -> (f64, f64) {
    let yn = y.powi(n);
    // c (y + ... + y^n) = c y (1 - y^n) / (1 - y).
    (yn * x + c * y * (1.0 - yn) / (1.0 - y), yn)
}

/// A million in release; in debug builds (unoptimised, for fast `cargo test`)
/// 200_000, which is still far past what any recursion fits in a 2 MiB test
/// thread stack. `cargo test --release -p codegen --test expr_deep` runs the million.
const N: usize = if cfg!(debug_assertions) {
    200_000
} else {
    1_000_000
};

#[test]
fn deep_chain_without_recursion() {
    let mut a = Arena::with_capacity(8 * N);
    let (e, x, y, _) = chain(&mut a, N);
    let (xv, yv) = (0.75, 1.0 - 1e-6);
    let env: BTreeMap<Id, f64> = [(x, xv), (y, yv)].into_iter().collect();
    let (want, want_d) = closed_form(N as i32, xv, yv, 0.5);

    let got = Evaluator::new(&a, &[e]).eval_map(&env).unwrap()[0];
    assert!(
        (got - want).abs() <= 1e-6 * want.abs(),
        "value {got} vs {want}"
    );

    let d = a.diff(e, x);
    let got_d = Evaluator::new(&a, &[d]).eval_map(&env).unwrap()[0];
    assert!(
        (got_d - want_d).abs() <= 1e-6 * want_d,
        "derivative {got_d} vs {want_d}"
    );

    // Substituting y -> 1 turns the chain into x + n c.
    let one = a.num(1.0);
    let s = a.substitute(&[e], &[(y, one)].into_iter().collect())[0];
    let got_s = Evaluator::new(&a, &[s]).eval_map(&env).unwrap()[0];
    assert_eq!(got_s, xv + 0.5 * N as f64);

    let ops = dag_ops(&a, &[e]);
    assert_eq!((ops.add, ops.mul), (N as u64, N as u64));
    assert_eq!(tree_ops(&a, &[e]).total, 2 * N as u64);

    // The normal form has n + 1 terms: with a limit of 50 it stops early.
    assert!(matches!(
        nf::is_zero(&a, e, &NfLimits { max_terms: 50 }),
        Err(NfError::TooLarge { .. })
    ));
}

#[test]
fn deep_chain_emits_shallow_code() {
    const N: usize = 20_000;
    let mut a = Arena::default();
    let (e, x, y, _) = chain(&mut a, N);
    let spec = FnSpec {
        name: "deep".into(),
        doc: "A deep chain.".into(),
        args: quote!(x: T, y: T),
        bindings: vec![(x, quote!(x)), (y, quote!(y))],
        outputs: vec![Output {
            name: "e".into(),
            rows: 1,
            cols: 1,
            data: vec![e],
        }],
        sin_cos: None,
        sin_cos_batch: None,
        prelude: Vec::new(),
        prelude_ops: Default::default(),
        ret_struct: None,
    };
    let (ts, stats) = emit_fn(&a, &spec).unwrap();
    // Inline depth is cut by temporaries: about N / MAX_INLINE_DEPTH of them.
    assert!(
        stats.temporaries >= N / 25 && stats.temporaries <= N / 5,
        "{} temporaries",
        stats.temporaries
    );
    let src = render_file(ts).unwrap();
    assert!(src.lines().count() > stats.temporaries);
}

#[test]
fn emission_errors_name_the_problem() {
    let mut a = Arena::default();
    let (x, y) = (a.sym("q.x"), a.sym("q.y"));
    let e = a.mul(&[x, y]);
    let mut spec = FnSpec {
        name: "f".into(),
        doc: String::new(),
        args: quote!(x: T),
        bindings: vec![(x, quote!(x))],
        outputs: vec![Output {
            name: "e".into(),
            rows: 1,
            cols: 1,
            data: vec![e],
        }],
        sin_cos: None,
        sin_cos_batch: None,
        prelude: Vec::new(),
        prelude_ops: Default::default(),
        ret_struct: None,
    };
    let err = emit_fn(&a, &spec).unwrap_err().to_string();
    assert!(err.contains("q.y") && err.contains("'f'"), "{err}");
    spec.bindings.push((y, quote!(y)));
    spec.name = "not an ident".into();
    assert!(
        emit_fn(&a, &spec)
            .unwrap_err()
            .to_string()
            .contains("not a Rust identifier")
    );
    spec.name = "f".into();
    spec.outputs[0].rows = 2;
    assert!(
        emit_fn(&a, &spec)
            .unwrap_err()
            .to_string()
            .contains("1 entries for 2x1")
    );
    // Division by a zero constant yields an infinite literal: an error, not invalid code.
    let z = a.num(0.0);
    let inf = a.pow(z, -1);
    spec.outputs[0] = Output {
        name: "e".into(),
        rows: 1,
        cols: 1,
        data: vec![a.mul(&[inf, x])],
    };
    assert!(
        emit_fn(&a, &spec)
            .unwrap_err()
            .to_string()
            .contains("non-finite")
    );
    // The interpreter names an unbound symbol too.
    let ev = Evaluator::new(&a, &[e]);
    let env: BTreeMap<Id, f64> = [(x, 1.0)].into_iter().collect();
    assert!(ev.eval_map(&env).unwrap_err().to_string().contains("q.y"));
}
