//! Property tests of the expression engine against an independent tree evaluator.
//!
//! Random expression trees are generated as a plain Rust enum, evaluated by a
//! recursive evaluator written here (the oracle, independent of the arena), and
//! built into the arena through its canonicalising constructors. The arena's
//! interpreter must agree with the oracle, and `diff` with central finite
//! differences of the oracle.

use codegen::expr::{Arena, Evaluator, Id};
use proptest::prelude::*;
use std::collections::BTreeMap;

const NVARS: usize = 3;

/// A random expression tree.
#[derive(Clone, Debug)]
enum Tree {
    Num(f64),
    Var(usize),
    Add(Vec<Tree>),
    Sub(Box<Tree>, Box<Tree>),
    Mul(Vec<Tree>),
    /// A power of a variable (negative exponents are safe: variables stay away from 0).
    PowVar(usize, i32),
    Pow(Box<Tree>, i32),
    Sin(Box<Tree>),
    Cos(Box<Tree>),
}

/// (value, magnitude): the magnitude bounds the size of the intermediate terms,
/// so the rounding of two evaluation orders differs by about eps * magnitude.
fn eval(t: &Tree, x: &[f64]) -> (f64, f64) {
    match t {
        Tree::Num(c) => (*c, c.abs()),
        Tree::Var(i) => (x[*i], x[*i].abs()),
        Tree::Add(ts) => ts
            .iter()
            .map(|t| eval(t, x))
            .fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1)),
        Tree::Sub(a, b) => {
            let (a, b) = (eval(a, x), eval(b, x));
            (a.0 - b.0, a.1 + b.1)
        }
        Tree::Mul(ts) => ts
            .iter()
            .map(|t| eval(t, x))
            .fold((1.0, 1.0), |a, b| (a.0 * b.0, a.1 * b.1)),
        Tree::PowVar(i, k) => (x[*i].powi(*k), x[*i].abs().powi(*k)),
        Tree::Pow(b, k) => {
            let (v, m) = eval(b, x);
            (v.powi(*k), m.powi(*k))
        }
        Tree::Sin(a) => {
            let (v, m) = eval(a, x);
            (v.sin(), 1.0 + m)
        }
        Tree::Cos(a) => {
            let (v, m) = eval(a, x);
            (v.cos(), 1.0 + m)
        }
    }
}

fn build(a: &mut Arena, t: &Tree, vars: &[Id]) -> Id {
    match t {
        Tree::Num(c) => a.num(*c),
        Tree::Var(i) => vars[*i],
        Tree::Add(ts) => {
            let ids: Vec<Id> = ts.iter().map(|t| build(a, t, vars)).collect();
            a.add(&ids)
        }
        Tree::Sub(x, y) => {
            let (x, y) = (build(a, x, vars), build(a, y, vars));
            a.sub(x, y)
        }
        Tree::Mul(ts) => {
            let ids: Vec<Id> = ts.iter().map(|t| build(a, t, vars)).collect();
            a.mul(&ids)
        }
        Tree::PowVar(i, k) => a.pow(vars[*i], *k),
        Tree::Pow(b, k) => {
            let b = build(a, b, vars);
            a.pow(b, *k)
        }
        Tree::Sin(x) => {
            let x = build(a, x, vars);
            a.sin(x)
        }
        Tree::Cos(x) => {
            let x = build(a, x, vars);
            a.cos(x)
        }
    }
}

fn tree() -> impl Strategy<Value = Tree> {
    // Small integers and halves make like-term collection and exact cancellation likely.
    let leaf = prop_oneof![
        (-4i32..=4).prop_map(|k| Tree::Num(f64::from(k) * 0.5)),
        (-2.0f64..2.0).prop_map(Tree::Num),
        (0..NVARS).prop_map(Tree::Var),
        (0..NVARS, -2i32..=3).prop_map(|(i, k)| Tree::PowVar(i, k)),
    ];
    leaf.prop_recursive(4, 40, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 1..4).prop_map(Tree::Add),
            prop::collection::vec(inner.clone(), 1..4).prop_map(Tree::Mul),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Sub(Box::new(a), Box::new(b))),
            (inner.clone(), 2i32..=3).prop_map(|(b, k)| Tree::Pow(Box::new(b), k)),
            inner.clone().prop_map(|a| Tree::Sin(Box::new(a))),
            inner.prop_map(|a| Tree::Cos(Box::new(a))),
        ]
    })
}

fn point() -> impl Strategy<Value = Vec<f64>> {
    // Variables stay in [0.5, 1.5] so negative powers are well conditioned.
    prop::collection::vec(0.5f64..1.5, NVARS)
}

fn setup(t: &Tree) -> (Arena, Vec<Id>, Id) {
    let mut a = Arena::default();
    let vars: Vec<Id> = (0..NVARS).map(|i| a.sym(&format!("x{i}"))).collect();
    let e = build(&mut a, t, &vars);
    (a, vars, e)
}

fn env(vars: &[Id], x: &[f64]) -> BTreeMap<Id, f64> {
    vars.iter().copied().zip(x.iter().copied()).collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn simplified_matches_tree(t in tree(), x in point()) {
        let (a, vars, e) = setup(&t);
        let got = Evaluator::new(&a, &[e]).eval_map(&env(&vars, &x)).unwrap()[0];
        let (want, mag) = eval(&t, &x);
        prop_assert!((got - want).abs() <= 1e-12 * mag.max(1.0), "got {got}, want {want} (magnitude {mag})");
    }

    #[test]
    fn diff_matches_finite_differences(t in tree(), x in point(), k in 0..NVARS) {
        let (mut a, vars, e) = setup(&t);
        let d = a.diff(e, vars[k]);
        let got = Evaluator::new(&a, &[d]).eval_map(&env(&vars, &x)).unwrap()[0];
        let h = 1e-5;
        let (mut xp, mut xm) = (x.clone(), x.clone());
        xp[k] += h;
        xm[k] -= h;
        let ((fp, mp), (fm, _)) = (eval(&t, &xp), eval(&t, &xm));
        let fd = (fp - fm) / (2.0 * h);
        // Central differences: truncation O(h^2 f''') plus rounding O(eps * magnitude / h).
        let tol = 1e-5 * (1.0 + fd.abs()) + 1e-10 * mp.max(1.0) / h;
        prop_assert!((got - fd).abs() <= tol, "d/dx{k}: got {got}, finite differences {fd}");
    }

    #[test]
    fn time_derivative_is_chain_rule(t in tree(), x in point(), r in prop::collection::vec(-2.0f64..2.0, NVARS)) {
        let (mut a, vars, e) = setup(&t);
        let rates: BTreeMap<Id, Id> = vars.iter().enumerate().map(|(i, &v)| (v, a.sym(&format!("r{i}")))).collect();
        let dt = a.time_derivative(&[e], &rates)[0];
        let mut envm = env(&vars, &x);
        for (i, &v) in vars.iter().enumerate() {
            envm.insert(rates[&v], r[i]);
        }
        let got = Evaluator::new(&a, &[dt]).eval_map(&envm).unwrap()[0];
        // Oracle: the directional finite difference of the tree along the rates.
        let h = 1e-5;
        let xp: Vec<f64> = x.iter().zip(&r).map(|(x, r)| x + h * r).collect();
        let xm: Vec<f64> = x.iter().zip(&r).map(|(x, r)| x - h * r).collect();
        let ((fp, mp), (fm, _)) = (eval(&t, &xp), eval(&t, &xm));
        let fd = (fp - fm) / (2.0 * h);
        let tol = 1e-5 * (1.0 + fd.abs()) + 1e-10 * mp.max(1.0) / h;
        prop_assert!((got - fd).abs() <= tol, "got {got}, finite differences {fd}");
    }

    #[test]
    fn substitute_matches_tree(t in tree(), x in point(), c in 0.5f64..1.5) {
        // Substituting x0 -> c * x1 must equal evaluating the tree at (c x1, x1, x2).
        let (mut a, vars, e) = setup(&t);
        let cn = a.num(c);
        let repl = a.mul(&[cn, vars[1]]);
        let map: BTreeMap<Id, Id> = [(vars[0], repl)].into_iter().collect();
        let s = a.substitute(&[e], &map)[0];
        let got = Evaluator::new(&a, &[s]).eval_map(&env(&vars, &x)).unwrap()[0];
        let mut y = x.clone();
        y[0] = c * x[1];
        let (want, mag) = eval(&t, &y);
        prop_assert!((got - want).abs() <= 1e-12 * mag.max(1.0), "got {got}, want {want}");
    }

    #[test]
    fn interning_is_structural(t in tree()) {
        // Building the same tree twice yields the same id: hash-consing is canonical.
        let (mut a, vars, e) = setup(&t);
        let n = a.len();
        prop_assert_eq!(build(&mut a, &t, &vars), e);
        prop_assert_eq!(a.len(), n);
    }
}
