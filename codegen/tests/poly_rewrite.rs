//! The coefficient x monomial rewrite keeps every entry's value, hoists the parameters, and
//! declines what it cannot express.
//!
//! Each rewritten entry, with its monomial, product and coefficient symbols replaced by their
//! definitions, must equal the original entry in the trig normal form (an exact test), and
//! numerically at random states.

use codegen::expr::Arena;
use codegen::expr::Id;
use codegen::expr::eval::Evaluator;
use codegen::expr::nf::{self, NfLimits};
use codegen::expr::poly::{Coefficients, Context, Rewritten, rewrite};
use proc_macro2::TokenStream;
use quote::quote;
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;

/// The rewritten entries with every new symbol replaced by what it stands for.
fn expand(arena: &mut Arena, r: &Rewritten, table: &Coefficients) -> Vec<Id> {
    let once = arena.substitute(&r.entries, &r.definitions);
    let k: BTreeMap<Id, Id> = table
        .syms
        .iter()
        .copied()
        .zip(table.defs.iter().copied())
        .collect();
    arena.substitute(&once, &k)
}

fn state_of(syms: &[Id], name: &str) -> BTreeMap<Id, TokenStream> {
    syms.iter()
        .enumerate()
        .map(|(i, &s)| {
            let i = proc_macro2::Literal::usize_unsuffixed(i);
            let n = proc_macro2::Ident::new(name, proc_macro2::Span::call_site());
            (s, quote!(#n[#i]))
        })
        .collect()
}

#[test]
fn identities_cancel_and_parameters_move_into_coefficients() {
    let mut a = Arena::default();
    let (pa, pb) = (a.sym("p.a"), a.sym("p.b"));
    let (x, v) = (a.sym("q.x"), a.sym("nu.v"));
    let (s, c) = (a.sin(x), a.cos(x));
    let s2 = a.pow(s, 2);
    let c2 = a.pow(c, 2);
    let t1 = a.mul(&[pa, s2]);
    let t2 = a.mul(&[pa, c2]);
    let t3 = a.mul(&[pb, c, v]);
    // e1 = a sin^2 x + a cos^2 x + b cos x v = a + b cos x v
    let e1 = a.add(&[t1, t2, t3]);
    // e2 = 3 - b cos x v: the same product with the other sign
    let three = a.num(3.0);
    let neg = a.neg(t3);
    let e2 = a.add(&[three, neg]);
    let params: BTreeSet<Id> = [pa, pb].into();
    let state = state_of(&[x, v], "q");
    let sc = quote!(sin_cos_n);
    let cx = Context {
        params: &params,
        state: &state,
        sin_cos_batch: &sc,
        limits: NfLimits::default(),
    };
    let mut table = Coefficients::default();
    let r = rewrite(&mut a, &[e1, e2], &cx, &mut table).expect("a trig polynomial");
    assert_eq!(table.len(), 2, "one coefficient each for a and b");
    assert_eq!(r.prelude_ops.trig, 2, "one (sin, cos) lane for x");
    // b cos(x) v is read by both entries, so it is one product of the prelude.
    let pairs = r
        .definitions
        .keys()
        .filter(|&&s| a.symbol_name(s).is_some_and(|n| n.starts_with("pair.")))
        .count();
    assert_eq!(pairs, 1);
    // That product reads b's coefficient in the prelude: the function must not name `k` unused
    // even when no entry reads a coefficient directly.
    assert!(
        table.syms.iter().any(|k| r.reads.contains(k)),
        "the shared product's coefficient is missing from the reads"
    );
    let expanded = expand(&mut a, &r, &table);
    let lim = NfLimits::default();
    assert!(nf::equal(&a, expanded[0], e1, &lim).unwrap());
    assert!(nf::equal(&a, expanded[1], e2, &lim).unwrap());
    // Not equal to something else: the check can fail.
    assert!(!nf::equal(&a, expanded[0], e2, &lim).unwrap());
}

#[test]
fn declines_angles_that_are_not_state_variables() {
    let mut a = Arena::default();
    let (pa, x) = (a.sym("p.a"), a.sym("q.x"));
    let s = a.sin(pa);
    let e = a.mul(&[s, x]);
    let params: BTreeSet<Id> = [pa].into();
    let state = state_of(&[x], "q");
    let sc = quote!(sin_cos_n);
    let cx = Context {
        params: &params,
        state: &state,
        sin_cos_batch: &sc,
        limits: NfLimits::default(),
    };
    let mut table = Coefficients::default();
    assert!(rewrite(&mut a, &[e], &cx, &mut table).is_none());
    // A negative power of a state variable is not a monomial either.
    let inv = a.pow(x, -1);
    assert!(rewrite(&mut a, &[inv], &cx, &mut table).is_none());
    assert!(table.is_empty());
}

#[test]
fn paper_reduced_terms_keep_their_values() {
    let yaml = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../model/robots/paper/robot.yaml");
    let d = codegen::generate::derive_only(&yaml).expect("the paper robot derives");
    let mut a = d.arena.clone();
    let params: BTreeSet<Id> = d.params.iter().map(|p| p.symbol).collect();
    let mut state = state_of(&d.q, "q");
    state.extend(state_of(&d.nu, "nu"));
    let sc = quote!(sin_cos_n);
    let cx = Context {
        params: &params,
        state: &state,
        sin_cos_batch: &sc,
        limits: NfLimits::default(),
    };
    let mut roots: Vec<Id> = d.mbar.data.clone();
    roots.extend(d.cbar.data.iter().copied());
    roots.extend(d.gbar.data.iter().copied());
    let mut table = Coefficients::default();
    let r = rewrite(&mut a, &roots, &cx, &mut table).expect("small enough");
    let expanded = expand(&mut a, &r, &table);
    let lim = NfLimits::default();
    for (i, (&x, &y)) in expanded.iter().zip(roots.iter()).enumerate() {
        assert!(nf::equal(&a, x, y, &lim).unwrap(), "entry {i} changed");
    }
    // And numerically, at the defaults and a few states.
    let mut outs = expanded.clone();
    outs.extend_from_slice(&roots);
    let ev = Evaluator::new(&a, &outs);
    let defaults: BTreeMap<Id, f64> = d.params.iter().map(|p| (p.symbol, p.default)).collect();
    for k in 0..5 {
        let vals: Vec<f64> = ev
            .inputs()
            .iter()
            .enumerate()
            .map(|(j, s)| {
                defaults
                    .get(s)
                    .copied()
                    .unwrap_or(0.3 + 0.7 * (k as f64) - 0.45 * (j as f64))
            })
            .collect();
        let out = ev.eval(&vals);
        let n = roots.len();
        let scale = out[n..].iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for i in 0..n {
            assert!(
                (out[i] - out[n + i]).abs() <= 1e-13 * scale,
                "entry {i}: {} vs {}",
                out[i],
                out[n + i]
            );
        }
    }
}
