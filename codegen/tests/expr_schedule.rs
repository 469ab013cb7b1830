//! The emission order: an entry that shares temporaries with an entry already emitted comes next,
//! so that a value read by two entries of a matrix is not kept alive across the entries between
//! them in storage order.
//!
//! The matrix is E_ij = s_ij + x_i (i != j), E_ii = x_i, with s_ij = s_ji = x_i x_j (x_i + x_j)
//! shared by the two transposed entries. In column-major order (1, 0) and (0, 1) are n - 1 stores
//! apart; the schedule stores each transposed pair back to back (the emitted values are checked against the
//! interpreter in tests/tests/emitted_code.rs).

use codegen::expr::emit::{FnSpec, Output, emit_fn, render_file};
use codegen::expr::{Arena, Id};
use quote::quote;

const N: usize = 5;

/// The arena, the symbols x_0..x_{N-1} and the N x N entries (row-major).
fn matrix() -> (Arena, Vec<Id>, Vec<Id>) {
    let mut a = Arena::default();
    let x: Vec<Id> = (0..N).map(|i| a.sym(&format!("x{i}"))).collect();
    let mut data = vec![x[0]; N * N];
    for i in 0..N {
        for j in 0..N {
            data[i * N + j] = if i == j {
                x[i]
            } else {
                let (lo, hi) = (i.min(j), i.max(j));
                let sum = a.add(&[x[lo], x[hi]]);
                let s = a.mul(&[x[lo], x[hi], sum]);
                a.add(&[s, x[i]])
            };
        }
    }
    (a, x, data)
}

/// The (row, column) of every store of `out0`, in the order the emitted source makes them.
fn stores(src: &str) -> Vec<(usize, usize)> {
    src.lines()
        .filter_map(|l| {
            let rest = l.trim().strip_prefix("out0[(")?;
            let (rc, _) = rest.split_once(")]")?;
            let (r, c) = rc.split_once(',')?;
            Some((r.trim().parse().ok()?, c.trim().parse().ok()?))
        })
        .collect()
}

#[test]
fn transposed_entries_sharing_a_temporary_are_stored_back_to_back() {
    let (a, x, data) = matrix();
    let spec = FnSpec {
        name: "pairs".into(),
        doc: "Transposed pairs.".into(),
        args: quote!(x: &[T; 5]),
        bindings: x
            .iter()
            .enumerate()
            .map(|(i, &s)| {
                let i = proc_macro2::Literal::usize_unsuffixed(i);
                (s, quote!(x[#i]))
            })
            .collect(),
        outputs: vec![Output {
            name: "e".into(),
            rows: N,
            cols: N,
            data: data.clone(),
        }],
        sin_cos: None,
        sin_cos_batch: None,
        prelude: Vec::new(),
        prelude_ops: Default::default(),
        ret_struct: None,
    };
    let (ts, _) = emit_fn(&a, &spec).unwrap();
    let src = render_file(ts).unwrap();
    let order = stores(&src);
    assert_eq!(order.len(), N * N, "every entry stored once:\n{src}");
    let mut seen = order.clone();
    seen.sort_unstable();
    seen.dedup();
    assert_eq!(seen.len(), N * N, "no entry stored twice:\n{src}");
    for (k, &(r, c)) in order.iter().enumerate() {
        if r == c {
            continue;
        }
        let partner = order.iter().position(|&p| p == (c, r)).unwrap();
        assert_eq!(
            k.abs_diff(partner),
            1,
            "({r}, {c}) is stored {} stores away from ({c}, {r}):\n{src}",
            k.abs_diff(partner)
        );
    }
}
