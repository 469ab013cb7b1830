//! Emits expression sets with the engine into OUT_DIR for `tests/emitted_code.rs`.
//!
//! The same `expression_sets` function is compiled into the test (through a
//! `#[path]` module), so the test can rebuild the arena, evaluate it with the
//! interpreter and re-emit it to check that emission is byte-identical across
//! processes.

use codegen::expr::emit::{FnSpec, Output, emit_fn, render_file};
use codegen::expr::{Arena, Id, Matrix};
use quote::quote;

/// Elementary rotation about axis 0 (x), 1 (y) or 2 (z) by the symbol `t`.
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

/// The expression sets: (arena, function specs).
///
/// - `rot_zyx`: R = Rz(a) Ry(b) Rx(c) and the 9x3 Jacobian of its row-major entries;
/// - `mixed`: constants (exact and inexact in binary), negative powers, shared
///   subexpressions and negated terms;
/// - `zero_and_unit`: an all-zero output, a unit constant and a bare symbol.
pub fn expression_sets() -> (Arena, Vec<FnSpec>) {
    let mut a = Arena::default();
    let q: Vec<Id> = ["a", "b", "c"].iter().map(|n| a.sym(n)).collect();
    let (rz, ry, rx) = (
        rot(&mut a, 2, q[0]),
        rot(&mut a, 1, q[1]),
        rot(&mut a, 0, q[2]),
    );
    let rzy = rz.mul(&mut a, &ry);
    let r = rzy.mul(&mut a, &rx);
    let mut jac = Vec::with_capacity(27);
    let cols: Vec<Vec<Id>> = q.iter().map(|&x| a.diff_many(&r.data, x)).collect();
    for i in 0..9 {
        for c in &cols {
            jac.push(c[i]);
        }
    }
    let rot_spec = FnSpec {
        name: "rot_zyx".into(),
        doc: "Rz(a) Ry(b) Rx(c) and the Jacobian of its row-major entries by (a, b, c).".into(),
        args: quote!(q: &nalgebra::SVector<T, 3>),
        bindings: q
            .iter()
            .enumerate()
            .map(|(i, &s)| (s, quote!(q[#i])))
            .collect(),
        outputs: vec![
            Output {
                name: "r".into(),
                rows: 3,
                cols: 3,
                data: r.data.clone(),
            },
            Output {
                name: "jacobian".into(),
                rows: 9,
                cols: 3,
                data: jac,
            },
        ],
        // sin and cos of all three angles from one batched call at the start: compiled and checked.
        sin_cos: Some(quote!(::model::trig::sin_cos)),
        sin_cos_batch: Some(quote!(::model::trig::sin_cos_n)),
        prelude: Vec::new(),
        prelude_ops: Default::default(),
        ret_struct: None,
    };

    let (x, y, rr) = (a.sym("p.x"), a.sym("p.y"), a.sym("p.r"));
    let k = a.num(0.051);
    let third = a.num(1.0 / 3.0);
    let s = a.add(&[x, y]);
    let s3 = a.pow(s, 3);
    let r2 = a.pow(rr, -2);
    let t1 = a.mul(&[k, x, r2]);
    let xy = a.mul(&[x, y]);
    let inv_xy = a.pow(xy, -1);
    let e0 = a.add(&[t1, s3]);
    let e0 = a.sub(e0, inv_xy);
    let sin_s = a.sin(s);
    let cs = a.cos(s);
    let e1 = a.mul(&[third, sin_s, cs, s3]);
    let big = a.num(-1.25e21);
    let tiny = a.num(3.0e-300);
    let e2 = a.add(&[big, tiny]);
    let e2 = a.mul(&[e2, r2]);
    let e3 = a.neg(s3);
    let e3 = a.sub(e3, t1);
    // A sum of negative terms is emitted as a negated sum: its even power keeps its sign.
    let (nx, ny) = (a.neg(x), a.neg(y));
    let ns = a.add(&[nx, ny]);
    let e4 = a.pow(ns, 2);
    let e5 = a.pow(ns, -3);
    let mixed_spec = FnSpec {
        name: "mixed".into(),
        doc: "Constants, negative powers and shared subexpressions.".into(),
        args: quote!(p: &Point<T>),
        bindings: vec![(x, quote!(p.x)), (y, quote!(p.y)), (rr, quote!(p.r))],
        outputs: vec![Output {
            name: "v".into(),
            rows: 6,
            cols: 1,
            data: vec![e0, e1, e2, e3, e4, e5],
        }],
        // The angle is a sum, not an argument symbol: it stays out of the batch, paired in one call.
        sin_cos: Some(quote!(::model::trig::sin_cos)),
        sin_cos_batch: Some(quote!(::model::trig::sin_cos_n)),
        prelude: Vec::new(),
        prelude_ops: Default::default(),
        ret_struct: None,
    };

    let (z, o) = (a.num(0.0), a.num(1.0));
    let unit_spec = FnSpec {
        name: "zero_and_unit".into(),
        doc: "An all-zero output, a constant and a bare symbol.".into(),
        args: quote!(x: T),
        bindings: vec![(x, quote!(x))],
        outputs: vec![
            Output {
                name: "zero".into(),
                rows: 2,
                cols: 2,
                data: vec![z; 4],
            },
            Output {
                name: "unit".into(),
                rows: 1,
                cols: 3,
                data: vec![o, x, z],
            },
        ],
        sin_cos: None,
        sin_cos_batch: None,
        prelude: Vec::new(),
        prelude_ops: Default::default(),
        ret_struct: None,
    };
    (a, vec![rot_spec, mixed_spec, unit_spec])
}

/// Emits every set into one rendered file.
pub fn render(a: &Arena, specs: &[FnSpec]) -> String {
    let mut tokens = quote!();
    for s in specs {
        let (ts, _) = emit_fn(a, s).unwrap_or_else(|e| panic!("emitting {}: {e}", s.name));
        tokens.extend(ts);
    }
    render_file(tokens).unwrap_or_else(|e| panic!("rendering: {e}"))
}

#[allow(dead_code)]
fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    let (a, specs) = expression_sets();
    let out = std::path::PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    std::fs::write(out.join("emitted_exprs.rs"), render(&a, &specs))
        .expect("write emitted_exprs.rs");
}
