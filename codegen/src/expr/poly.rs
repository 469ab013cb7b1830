//! Rewrites an expression set as sums of coefficient x state monomial, from the trig normal form.
//!
//! The derivation's DAG keeps the structure of the algorithm that built it (rotations, composite
//! bodies), so identities such as `sin^2 + cos^2 = 1` and cancellations between bodies stay in
//! the emitted code. The [normal form](super::nf) of a small robot's entry is often far shorter:
//! expanded into monomials of the state variables (cos and sin of the angles, velocities) and
//! the parameters, reduced modulo `sin^2 + cos^2 = 1`. Grouped by state monomial each entry is
//!
//! `e(q, qd) = sum_g K_g(p) m_g(q, qd)`,
//!
//! with K_g a polynomial in the parameters alone and m_g a product of state variables. The K_g
//! are computed once per parameter set (the generated `coefficients`), each distinct m_g once per
//! call as one product of a smaller monomial and one variable, and each entry costs one multiply
//! and one add per term. Callers compare the operation count with the DAG's emission and keep
//! the cheaper form; the normal form's size limit bounds the work on large robots.

use super::arena::{Arena, Id};
use super::count::OpCount;
use super::emit::magnitude_literal;
use super::nf::{self, NfLimits, NfTerm, NfVar};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};
use std::collections::{BTreeMap, BTreeSet};

/// A parameter polynomial: (parameter monomial, coefficient bits), sorted.
type Key = Vec<(Vec<(Id, i32)>, u64)>;

/// The parameter polynomials K of one module, shared by all its functions.
#[derive(Clone, Debug, Default)]
pub struct Coefficients {
    keys: Vec<Key>,
    index: BTreeMap<Key, usize>,
    /// The expression of each coefficient in the parameter symbols (the `coefficients` outputs).
    pub defs: Vec<Id>,
    /// The symbol standing for each coefficient in rewritten entries.
    pub syms: Vec<Id>,
}

impl Coefficients {
    /// The number of coefficients.
    pub fn len(&self) -> usize {
        self.keys.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }

    /// Forgets every coefficient added after the table had `len` of them (a rejected rewrite).
    pub fn truncate(&mut self, len: usize) {
        for k in self.keys.drain(len..) {
            self.index.remove(&k);
        }
        self.defs.truncate(len);
        self.syms.truncate(len);
    }

    /// The symbol of the coefficient `key`, created (with its definition) when new.
    fn intern(&mut self, arena: &mut Arena, key: Key) -> Id {
        if let Some(&i) = self.index.get(&key) {
            return self.syms[i];
        }
        let i = self.keys.len();
        let terms: Vec<Id> = key
            .iter()
            .map(|(mono, bits)| {
                let mut f = vec![arena.num(f64::from_bits(*bits))];
                f.extend(mono.iter().map(|&(s, e)| arena.pow(s, e)));
                arena.mul(&f)
            })
            .collect();
        let def = arena.add(&terms);
        let sym = arena.sym(&format!("k.{i}"));
        self.index.insert(key.clone(), i);
        self.keys.push(key);
        self.defs.push(def);
        self.syms.push(sym);
        sym
    }
}

/// What the rewrite needs to know about the function's arguments.
#[derive(Debug)]
pub struct Context<'a> {
    /// The parameter symbols (moved into coefficients).
    pub params: &'a BTreeSet<Id>,
    /// Every state symbol (angles, velocities) and the Rust expression that reads it.
    pub state: &'a BTreeMap<Id, TokenStream>,
    /// The path of a `fn([T; N]) -> [(T, T); N]` giving (sin, cos) of every lane.
    pub sin_cos_batch: &'a TokenStream,
    /// Size bound of the normal form.
    pub limits: NfLimits,
}

/// A rewritten expression set.
#[derive(Clone, Debug)]
pub struct Rewritten {
    /// The entries, one per root, as sums of `k * monomial` in `arena`.
    pub entries: Vec<Id>,
    /// `let` statements (name, statement) that compute the trig pairs and monomials, in order.
    pub prelude: Vec<(proc_macro2::Ident, TokenStream)>,
    /// Bindings of the new symbols: coefficients `k[i]` and monomials.
    pub bindings: Vec<(Id, TokenStream)>,
    /// Operations of the prelude (sin/cos and monomial products).
    pub prelude_ops: OpCount,
    /// The symbols the prelude reads (angles, velocities and the shared products' coefficients).
    pub reads: BTreeSet<Id>,
    /// What each new monomial and product symbol stands for, as an expression in the state
    /// symbols and coefficient symbols (for checks; emission uses `prelude`).
    pub definitions: BTreeMap<Id, Id>,
}

/// Splits a normal-form term into (parameter monomial, state monomial); `None` when a variable
/// is neither a parameter nor a state variable, a state symbol has a negative power, or a
/// trigonometric variable is not of a state angle.
#[allow(clippy::type_complexity)]
fn split(t: &NfTerm, cx: &Context) -> Option<(Vec<(Id, i32)>, Vec<(NfVar, i32)>)> {
    let (mut pm, mut sm) = (Vec::new(), Vec::new());
    for &(v, e) in &t.vars {
        match v {
            NfVar::Sym(s) if cx.params.contains(&s) => pm.push((s, e)),
            NfVar::Sym(s) if cx.state.contains_key(&s) && e > 0 => sm.push((v, e)),
            NfVar::Cos(a) | NfVar::Sin(a) if cx.state.contains_key(&a) => sm.push((v, e)),
            _ => return None,
        }
    }
    Some((pm, sm))
}

/// Rewrites `roots`; `None` when their normal form is too large or not a polynomial in the
/// parameters and state variables of `cx`. New coefficients go to `table`.
pub fn rewrite(
    arena: &mut Arena,
    roots: &[Id],
    cx: &Context,
    table: &mut Coefficients,
) -> Option<Rewritten> {
    let polys = nf::polynomials(arena, roots, &cx.limits).ok()?;
    // Group every entry's terms by state monomial.
    type Groups = BTreeMap<Vec<(NfVar, i32)>, Vec<(Vec<(Id, i32)>, f64)>>;
    let mut grouped: Vec<Groups> = Vec::with_capacity(polys.len());
    for p in &polys {
        let mut g = Groups::new();
        for t in p {
            let (pm, sm) = split(t, cx)?;
            g.entry(sm).or_default().push((pm, t.coef));
        }
        grouped.push(g);
    }
    // Trig pairs and monomials, shortest first so that each is one product of a known one.
    let monos: BTreeSet<(i32, Vec<(NfVar, i32)>)> = grouped
        .iter()
        .flat_map(|g| g.keys())
        .filter(|m| !m.is_empty())
        .map(|m| (m.iter().map(|v| v.1).sum(), m.clone()))
        .collect();
    let mut prelude = Vec::new();
    let mut bindings = Vec::new();
    let mut ops = OpCount::default();
    // Every angle's (sin, cos) from one batched call, lane j for the j-th angle met.
    let mut lane_of: BTreeMap<Id, usize> = BTreeMap::new();
    let mut angles: Vec<TokenStream> = Vec::new();
    for (_, m) in &monos {
        for &(v, _) in m {
            if let NfVar::Cos(a) | NfVar::Sin(a) = v
                && !lane_of.contains_key(&a)
            {
                lane_of.insert(a, angles.len());
                angles.push(cx.state[&a].clone());
                ops.trig += 2;
            }
        }
    }
    let sc = format_ident!("sc");
    if !angles.is_empty() {
        let path = cx.sin_cos_batch;
        prelude.push((sc.clone(), quote!(let #sc = #path([#(#angles),*]);)));
    }
    let var_ts = |v: NfVar| -> TokenStream {
        match v {
            NfVar::Sym(s) => cx.state[&s].clone(),
            NfVar::Cos(a) => {
                let j = proc_macro2::Literal::usize_unsuffixed(lane_of[&a]);
                quote!(#sc[#j].1)
            }
            NfVar::Sin(a) => {
                let j = proc_macro2::Literal::usize_unsuffixed(lane_of[&a]);
                quote!(#sc[#j].0)
            }
        }
    };
    let mut mono_ts: BTreeMap<Vec<(NfVar, i32)>, TokenStream> = BTreeMap::new();
    let mut mono_sym: BTreeMap<Vec<(NfVar, i32)>, Id> = BTreeMap::new();
    for (_, m) in &monos {
        define(m, &mut mono_ts, &mut prelude, &mut ops, &var_ts);
    }
    let mut definitions = BTreeMap::new();
    for (i, (m, ts)) in mono_ts.iter().enumerate() {
        let s = arena.sym(&format!("mono.{i}"));
        bindings.push((s, ts.clone()));
        mono_sym.insert(m.clone(), s);
        let factors: Vec<Id> = m
            .iter()
            .map(|&(v, e)| {
                let x = match v {
                    NfVar::Sym(s) => s,
                    NfVar::Cos(a) => arena.cos(a),
                    NfVar::Sin(a) => arena.sin(a),
                };
                arena.pow(x, e)
            })
            .collect();
        let def = arena.mul(&factors);
        definitions.insert(s, def);
    }
    // Entries: sum over groups of K times the monomial. Each term is (sign, K, monomial) with K
    // a coefficient symbol or a positive constant.
    let mut signed: Vec<Vec<(f64, Id, Option<Id>)>> = Vec::with_capacity(roots.len());
    for g in grouped {
        let mut terms = Vec::with_capacity(g.len());
        for (sm, mut pk) in g {
            pk.sort_by(|a, b| a.0.cmp(&b.0));
            let (sign, k) = if pk.iter().all(|(pm, _)| pm.is_empty()) {
                let c: f64 = pk.iter().map(|t| t.1).sum();
                (c.signum(), arena.num(c.abs()))
            } else {
                // One coefficient for K and -K: the sign of the first term is carried outside.
                let sign = if pk[0].1 < 0.0 { -1.0 } else { 1.0 };
                let key: Key = pk
                    .into_iter()
                    .map(|(pm, c)| (pm, (sign * c).to_bits()))
                    .collect();
                (sign, table.intern(arena, key))
            };
            terms.push((sign, k, (!sm.is_empty()).then(|| mono_sym[&sm])));
        }
        signed.push(terms);
    }
    // A product K m read by several entries (with either sign) is computed once: as an arena
    // node, -K m and K m would be two different products.
    let mut pair_uses: BTreeMap<(Id, Id), u32> = BTreeMap::new();
    for &(_, k, m) in signed.iter().flatten() {
        if let Some(m) = m
            && arena.as_num(k) != Some(1.0)
        {
            *pair_uses.entry((k, m)).or_default() += 1;
        }
    }
    // Every coefficient is interned by now: `k[i]` for each, read by the products below and bound
    // for the entries.
    let k_of: BTreeMap<Id, TokenStream> = table
        .syms
        .iter()
        .enumerate()
        .map(|(i, &s)| {
            let i = proc_macro2::Literal::usize_unsuffixed(i);
            (s, quote!(k[#i]))
        })
        .collect();
    let mono_of: BTreeMap<Id, TokenStream> = bindings.iter().cloned().collect();
    let mut pair_sym: BTreeMap<(Id, Id), Id> = BTreeMap::new();
    for (&(k, m), &n) in &pair_uses {
        if n < 2 {
            continue;
        }
        let kt = match arena.as_num(k) {
            Some(c) => magnitude_literal(c),
            None => k_of[&k].clone(),
        };
        let mt = &mono_of[&m];
        let name = format_ident!("w{}", prelude.len());
        prelude.push((name.clone(), quote!(let #name = #kt * #mt;)));
        ops.mul += 1;
        let s = arena.sym(&format!("pair.{}", pair_sym.len()));
        bindings.push((s, quote!(#name)));
        pair_sym.insert((k, m), s);
        let def = arena.mul(&[k, definitions[&m]]);
        definitions.insert(s, def);
    }
    let mut entries = Vec::with_capacity(roots.len());
    for terms in signed {
        let ids: Vec<Id> = terms
            .into_iter()
            .map(|(sign, k, m)| {
                let sign = arena.num(sign);
                match m {
                    None => arena.mul(&[sign, k]),
                    Some(m) => match pair_sym.get(&(k, m)) {
                        Some(&s) => arena.mul(&[sign, s]),
                        None => arena.mul(&[sign, k, m]),
                    },
                }
            })
            .collect();
        entries.push(arena.add(&ids));
    }
    bindings.extend(k_of);
    ops.total = ops.add + ops.mul + ops.trig;
    let mut reads: BTreeSet<Id> = monos
        .iter()
        .flat_map(|(_, m)| m.iter())
        .map(|&(v, _)| match v {
            NfVar::Sym(s) | NfVar::Cos(s) | NfVar::Sin(s) => s,
        })
        .collect();
    // The shared products read their coefficients in the prelude, possibly the only reads of `k`.
    reads.extend(
        pair_sym
            .keys()
            .map(|&(k, _)| k)
            .filter(|&k| arena.as_num(k).is_none()),
    );
    Some(Rewritten {
        entries,
        prelude,
        bindings,
        prelude_ops: ops,
        reads,
        definitions,
    })
}

/// The expression of monomial `m`: a variable itself, or a named product of a shorter monomial
/// (defined first when missing) and one variable.
fn define(
    m: &[(NfVar, i32)],
    known: &mut BTreeMap<Vec<(NfVar, i32)>, TokenStream>,
    prelude: &mut Vec<(proc_macro2::Ident, TokenStream)>,
    ops: &mut OpCount,
    var_ts: &dyn Fn(NfVar) -> TokenStream,
) -> TokenStream {
    if let Some(ts) = known.get(m) {
        return ts.clone();
    }
    if let [(v, 1)] = m {
        let ts = var_ts(*v);
        known.insert(m.to_vec(), ts.clone());
        return ts;
    }
    // m / v for each of its variables; prefer a quotient that is already known.
    let quotient = |i: usize| -> Vec<(NfVar, i32)> {
        let mut q = m.to_vec();
        q[i].1 -= 1;
        if q[i].1 == 0 {
            q.remove(i);
        }
        q
    };
    let i = (0..m.len())
        .find(|&i| known.contains_key(&quotient(i)))
        .unwrap_or(m.len() - 1);
    let q = quotient(i);
    let a = define(&q, known, prelude, ops, var_ts);
    let b = var_ts(m[i].0);
    let name = format_ident!("w{}", prelude.len());
    prelude.push((name.clone(), quote!(let #name = #a * #b;)));
    ops.mul += 1;
    let ts = quote!(#name);
    known.insert(m.to_vec(), ts.clone());
    ts
}
