//! Emits the Rust module of one derived robot: constants, `Params`, its functions, `Model`.
//!
//! Each function is one straight-line function from the expression
//! engine's `emit_fn`; everything around them (names, parameter struct, geometry
//! constants, the `Dynamics` impl from `items`, the module documentation from `doc`) is
//! assembled here with `quote` and rendered once by `render_file`, so the bytes are
//! deterministic.

use super::shared::{HEADER, gen_error, names};
use super::{bias, derivatives, doc, forward, items};
use crate::Error;
use crate::derive::Derived;
use crate::derive::VerifyReport;
use crate::expr::count::OpCount;
use crate::expr::emit::{EmitStats, FnSpec, Output, RetStruct, emit_fn, render_file};
use crate::expr::nf::NfLimits;
use crate::expr::poly::{self, Coefficients, Context as PolyContext};
use crate::expr::{Arena, Id, Matrix};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};
use std::collections::{BTreeMap, BTreeSet};

/// Normal forms of a function's entries larger than this (terms of one intermediate
/// polynomial) are not tried as a coefficient x monomial rewrite: on the robots where the
/// rewrite wins (paper, offset_base) the output is the same with a limit of 4000, and a 7-DoF arm's
/// M and C, where the DAG wins by far, exceed it early. At 4000 the failed attempts took most
/// of the arm's generation time (0.89 s in the bench, against 0.2 s before the rewrite).
const POLY_MAX_TERMS: usize = 1000;

/// The functions built by [`bias::contract`] and [`derivatives::partials`] (and the Newton-Euler
/// `bias`), left out of the module's operation totals.
const CONTRACTED: [&str; 4] = [
    "bias",
    "reduced_bias",
    "reduced_forward_terms",
    "reduced_dynamics_partials",
];

/// One way of emitting a function: its entries, bindings and prelude.
struct Candidate {
    entries: Vec<Id>,
    bindings: Vec<(Id, TokenStream)>,
    prelude: Vec<(Ident, TokenStream)>,
    prelude_ops: OpCount,
    /// Every symbol the emitted code reads (entries and prelude).
    reads: BTreeSet<Id>,
    /// Whether the entries read coefficients `k` (a normal-form rewrite) rather than parameters `p`.
    coefficients: bool,
}

impl Candidate {
    /// Emits the candidate as function `def`; `groups` are the symbol sets of the first three
    /// arguments (parameters or coefficients, q, the velocity), which get a leading underscore
    /// when the code reads none of theirs.
    fn emit(
        self,
        arena: &Arena,
        def: &FnDef,
        trig: &[TokenStream; 2],
        groups: [&BTreeSet<Id>; 3],
    ) -> Result<(TokenStream, EmitStats), Error> {
        let reads = &self.reads;
        let arg = |name: &str, set: &BTreeSet<Id>| {
            if reads.iter().any(|s| set.contains(s)) {
                format_ident!("{name}")
            } else {
                format_ident!("_{name}")
            }
        };
        let (p_arg, k_arg) = if self.coefficients {
            (format_ident!("_p"), arg("k", groups[0]))
        } else {
            (arg("p", groups[0]), format_ident!("_k"))
        };
        let q_arg = arg("q", groups[1]);
        let lead =
            quote!(#p_arg: &Params<T>, #k_arg: &Coefficients<T>, #q_arg: &nalgebra::SVector<T, NQ>);
        let args = match def.extra {
            Extra::None => lead,
            Extra::Qd => {
                let a = arg("qd", groups[2]);
                quote!(#lead, #a: &nalgebra::SVector<T, NQ>)
            }
            Extra::Nu => {
                let a = arg("nu", groups[2]);
                quote!(#lead, #a: &nalgebra::SVector<T, NV>)
            }
            Extra::Partials { acc, tau } => {
                let n = arg("nu", groups[2]);
                let a = arg("a", acc);
                let t = arg("tau", tau);
                quote!(#lead, #n: &nalgebra::SVector<T, NV>, #a: &nalgebra::SVector<T, NV>, #t: &nalgebra::SVector<T, NU>)
            }
        };
        let mut bindings = self.bindings;
        bindings.retain(|(s, _)| reads.contains(s));
        let mut at = 0;
        let outputs = def
            .outputs
            .iter()
            .map(|(name, m)| {
                let n = m.data.len();
                at += n;
                Output {
                    name: (*name).to_owned(),
                    rows: m.rows,
                    cols: m.cols,
                    data: self.entries[at - n..at].to_vec(),
                }
            })
            .collect();
        let spec = FnSpec {
            name: def.name.to_owned(),
            // A leading space makes prettyplease print `/// text` rather than `///text`.
            doc: def
                .doc
                .lines()
                .map(|l| format!(" {l}"))
                .collect::<Vec<_>>()
                .join("\n"),
            args,
            bindings,
            sin_cos: Some(trig[0].clone()),
            sin_cos_batch: Some(trig[1].clone()),
            outputs,
            prelude: self.prelude,
            prelude_ops: self.prelude_ops,
            // The plant's hot path returns the trait's struct itself, so the trait method moves
            // nothing (a tuple's matrices were copied into it on every call).
            ret_struct: (def.name == "reduced_forward_terms").then(|| RetStruct {
                ty: quote!(crate::ForwardTerms<T, NQ, NV, NU>),
                fields: def
                    .outputs
                    .iter()
                    .map(|(n, _)| format_ident!("{n}"))
                    .collect(),
            }),
        };
        emit_fn(arena, &spec)
    }
}

/// `coefficients(p)`: the parameter polynomials the rewritten functions read, computed once per
/// parameter set (`Model::new`).
fn emit_coefficients(
    arena: &Arena,
    table: &Coefficients,
    params: &[(Id, TokenStream)],
) -> Result<TokenStream, Error> {
    let doc = " The parameter polynomials K_i(p) that functions written as sums of K_i times a state\n monomial read (`Model::new` computes them once); empty for a model without parameters.";
    if table.is_empty() {
        let lines = doc.lines().map(|l| quote!(#[doc = #l]));
        return Ok(quote! {
            #(#lines)*
            pub fn coefficients<T: nalgebra::RealField + Copy>(_p: &Params<T>) -> Coefficients<T> {
                Coefficients::zeros()
            }
        });
    }
    let reads = used_symbols(arena, &table.defs);
    let bindings: Vec<(Id, TokenStream)> = params
        .iter()
        .filter(|(s, _)| reads.contains(s))
        .cloned()
        .collect();
    let spec = FnSpec {
        name: "coefficients".to_owned(),
        doc: doc.to_owned(),
        args: quote!(p: &Params<T>),
        bindings,
        sin_cos: None,
        sin_cos_batch: None,
        outputs: vec![Output {
            name: "coefficients".to_owned(),
            rows: table.len(),
            cols: 1,
            data: table.defs.clone(),
        }],
        prelude: Vec::new(),
        prelude_ops: OpCount::default(),
        ret_struct: None,
    };
    Ok(emit_fn(arena, &spec)?.0)
}

/// The emitted module and its operation counts.
#[derive(Debug, Clone)]
pub struct EmittedModule {
    /// Module source (prettyplease layout).
    pub source: String,
    /// Sum over the ten functions of the tree operation counts (before CSE).
    pub ops_before: OpCount,
    /// Sum over the ten functions of the emitted operation counts (after CSE).
    pub ops_after: OpCount,
    /// Emitted operations of `reduced_dynamics_partials` (after CSE).
    pub ops_derivatives: OpCount,
}

/// Which velocity-like arguments a function takes besides `p` and `q`.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum Extra<'a> {
    None,
    Qd,
    Nu,
    /// nu, then the acceleration a (NV) and the input tau (NU) of the residual's partials.
    Partials {
        acc: &'a BTreeSet<Id>,
        tau: &'a BTreeSet<Id>,
    },
}

/// One of the ten functions of the generated API.
struct FnDef<'a> {
    name: &'static str,
    doc: String,
    /// The outputs, returned as a tuple when there are several.
    outputs: Vec<(&'static str, &'a Matrix)>,
    extra: Extra<'a>,
}

/// Every symbol reachable from `outputs`.
fn used_symbols(arena: &Arena, outputs: &[Id]) -> BTreeSet<Id> {
    arena.reachable_symbols(outputs).into_iter().collect()
}

/// Emits the whole module of `d`, documented with the verifier's `report` on it. See the module
/// documentation.
///
/// # Errors
/// An emission error of the engine, or a function whose entries use a symbol
/// that is not one of its arguments (naming the function and the symbol).
pub fn emit_module(d: &Derived, report: &VerifyReport) -> Result<EmittedModule, Error> {
    let nq = d.q.len();
    let nv = d.nu.len();
    let (coords, vels, inputs) = names(d);
    // Rewrites add coefficient and monomial symbols, and the contracted terms their products; they
    // live in a copy of the arena.
    let mut arena = d.arena.clone();
    let contracted = bias::contract(&mut arena, d);
    let partials = derivatives::partials(&mut arena, d, &vels, &inputs);
    let acc_syms: BTreeSet<Id> = partials.acc.iter().copied().collect();
    let tau_syms: BTreeSet<Id> = partials.tau.iter().copied().collect();
    let defs = [
        FnDef {
            name: "mass_matrix",
            doc: format!(
                "M(q), the {nq} x {nq} mass matrix of q = (x, y, theta, q_r): M = T^T M_f T with T the wheel folding; symmetric positive definite."
            ),
            outputs: vec![("mass_matrix", &d.m)],
            extra: Extra::None,
        },
        FnDef {
            name: "coriolis_matrix",
            doc: format!(
                "C(q, qd), {nq} x {nq}: C = T^T C_f T + T^T M_f Tdot with C_f Christoffel-consistent, so Mdot - 2C is skew."
            ),
            outputs: vec![("coriolis_matrix", &d.c)],
            extra: Extra::Qd,
        },
        FnDef {
            name: "gravity_vector",
            doc: format!("G(q), {nq}: G = T^T G_f, the gradient of the potential energy."),
            outputs: vec![("gravity_vector", &d.g)],
            extra: Extra::None,
        },
        FnDef {
            name: "constraint_matrix",
            doc: format!(
                "A(q), {} x {nq}: the lateral no-slip constraint A(q) qd = 0.",
                d.a.rows
            ),
            outputs: vec![("constraint_matrix", &d.a)],
            extra: Extra::None,
        },
        FnDef {
            name: "null_space",
            doc: format!(
                "S(q), {nq} x {nv}: qd = S(q) nu with nu = (v, omega, qdot_r), and A S = 0."
            ),
            outputs: vec![("null_space", &d.s)],
            extra: Extra::None,
        },
        FnDef {
            name: "input_matrix",
            doc: format!(
                "B(q), {nq} x {}: B = T^T E maps tau = (tau_R, tau_L, tau_r) to generalised forces.",
                inputs.len()
            ),
            outputs: vec![("input_matrix", &d.b)],
            extra: Extra::None,
        },
        FnDef {
            name: "reduced_mass_matrix",
            doc: format!("Mbar(q) = S^T M S, {nv} x {nv}, symmetric positive definite."),
            outputs: vec![("reduced_mass_matrix", &d.mbar)],
            extra: Extra::None,
        },
        FnDef {
            name: "reduced_coriolis_matrix",
            doc: format!(
                "Cbar(q, nu) = S^T (M Sdot + C S), {nv} x {nv}, with d/dt(Mbar) - 2 Cbar skew."
            ),
            outputs: vec![("reduced_coriolis_matrix", &d.cbar)],
            extra: Extra::Nu,
        },
        FnDef {
            name: "reduced_gravity_vector",
            doc: format!("Gbar(q) = S^T G, {nv}."),
            outputs: vec![("reduced_gravity_vector", &d.gbar)],
            extra: Extra::None,
        },
        FnDef {
            name: "reduced_input_matrix",
            doc: format!(
                "Bbar(q) = S^T B, {nv} x {}; reduced dynamics Mbar nudot + Cbar nu + Gbar = Bbar tau.",
                inputs.len()
            ),
            outputs: vec![("reduced_input_matrix", &d.bbar)],
            extra: Extra::None,
        },
        FnDef {
            name: "reduced_dynamics",
            doc: "(Mbar, Cbar, Gbar, Bbar, S) at (q, nu) in one call: the five reduced terms share their\ntrigonometry and common subexpressions, which is what a simulator needs at every step.".to_owned(),
            outputs: vec![
                ("mbar", &d.mbar),
                ("cbar", &d.cbar),
                ("gbar", &d.gbar),
                ("bbar", &d.bbar),
                ("s", &d.s),
            ],
            extra: Extra::Nu,
        },
        FnDef {
            name: "bias",
            doc: format!(
                "b(q, qd) = C(q, qd) qd + G(q), {nq}: the bias of M qdd + b = B tau + A^T lambda (what\nrecursive Newton-Euler with qdd = 0 computes), generated from a symbolic recursive Newton-Euler\npass, never forming C."
            ),
            outputs: vec![("bias", &contracted.full_bias)],
            extra: Extra::Qd,
        },
        FnDef {
            name: "reduced_bias",
            doc: format!(
                "h(q, nu) = Cbar(q, nu) nu + Gbar(q), {nv}: the reduced bias, contracted with nu before\ncommon subexpression elimination instead of forming Cbar."
            ),
            outputs: vec![("reduced_bias", &contracted.bias)],
            extra: Extra::Nu,
        },
        FnDef {
            name: "reduced_forward_terms",
            doc: "(Mbar, h = Cbar nu + Gbar, Bbar, qd = S nu) at (q, nu) in one call: what a forward-dynamics\nstep Mbar nudot = Bbar tau - h, qd = S nu reads, sharing trigonometry and subexpressions.".to_owned(),
            outputs: vec![
                ("mbar", &d.mbar),
                ("bias", &contracted.bias),
                ("bbar", &d.bbar),
                ("qd", &contracted.qd),
            ],
            extra: Extra::Nu,
        },
        FnDef {
            name: "reduced_dynamics_partials",
            doc: format!(
                "(dr/dq, dr/dnu, d(S nu)/dq) at (q, nu, a, tau), {nv} x {nq}, {nv} x {nv} and {nq} x {nq}, with the\nresidual r = Mbar(q) a + Cbar(q, nu) nu + Gbar(q) - Bbar(q) tau contracted with a and tau before\ndifferentiation; at a = nudot of the forward dynamics, dnudot/dq = -Mbar^-1 dr/dq and\ndnudot/dnu = -Mbar^-1 dr/dnu. Columns of coordinates the terms do not read are zero."
            ),
            outputs: vec![
                ("dr_dq", &partials.dr_dq),
                ("dr_dnu", &partials.dr_dnu),
                ("dqd_dq", &partials.dqd_dq),
            ],
            extra: Extra::Partials {
                acc: &acc_syms,
                tau: &tau_syms,
            },
        },
    ];

    let param_syms: BTreeSet<Id> = d.params.iter().map(|p| p.symbol).collect();
    let q_syms: BTreeSet<Id> = d.q.iter().copied().collect();
    // `p.<field>` for every parameter symbol: read by the DAG form and by `coefficients`.
    let param_bindings: Vec<(Id, TokenStream)> = d
        .params
        .iter()
        .map(|p| {
            let f = Ident::new(&p.field, Span::call_site());
            (p.symbol, quote!(p.#f))
        })
        .collect();
    let trig = super::shared::trig_paths();
    let mut table = Coefficients::default();
    let mut fns = Vec::new();
    let (mut before, mut after) = (OpCount::default(), OpCount::default());
    let mut ops_derivatives = OpCount::default();
    // The entry sets whose rewrite failed (normal form too large or not a polynomial): a later
    // function holding all the entries of one (the fused `reduced_dynamics`) fails too, since the
    // normal form is computed over all its entries at once, so it is not tried.
    let mut failed: Vec<BTreeSet<Id>> = Vec::new();
    for def in &defs {
        let entries: Vec<Id> = def
            .outputs
            .iter()
            .flat_map(|(_, m)| m.data.iter().copied())
            .collect();
        let used = used_symbols(&arena, &entries);
        let mut state: BTreeMap<Id, TokenStream> = BTreeMap::new();
        for (i, &s) in d.q.iter().enumerate() {
            let i = Literal::usize_unsuffixed(i);
            state.insert(s, quote!(q[#i]));
        }
        // The velocity argument, if any: its symbols and the name it is read by.
        let (extra_syms, extra_ident) = match def.extra {
            Extra::Qd => (d.qd.as_slice(), format_ident!("qd")),
            Extra::Nu | Extra::Partials { .. } => (d.nu.as_slice(), format_ident!("nu")),
            Extra::None => (&[][..], format_ident!("nu")),
        };
        let mut args: Vec<(&[Id], Ident)> = vec![(extra_syms, extra_ident)];
        if let Extra::Partials { .. } = def.extra {
            args.push((&partials.acc, format_ident!("a")));
            args.push((&partials.tau, format_ident!("tau")));
        }
        for (syms, ident) in &args {
            for (i, &s) in syms.iter().enumerate() {
                let i = Literal::usize_unsuffixed(i);
                state.insert(s, quote!(#ident[#i]));
            }
        }
        let mut bindings: Vec<(Id, TokenStream)> =
            state.iter().map(|(s, ts)| (*s, ts.clone())).collect();
        bindings.extend(param_bindings.iter().cloned());
        let bound: BTreeSet<Id> = bindings.iter().map(|(s, _)| *s).collect();
        if let Some(&stray) = used.difference(&bound).next() {
            let name = arena.symbol_name(stray).unwrap_or("?").to_owned();
            return Err(gen_error(
                d,
                &format!("fn {}", def.name),
                format!("entries use symbol '{name}', which is not an argument"),
            ));
        }
        let extra: BTreeSet<Id> = extra_syms.iter().copied().collect();
        let dag = Candidate {
            entries: entries.clone(),
            bindings: bindings.clone(),
            prelude: Vec::new(),
            prelude_ops: OpCount::default(),
            reads: used,
            coefficients: false,
        };
        let (mut tokens, mut stats) =
            dag.emit(&arena, def, &trig, [&param_syms, &q_syms, &extra])?;
        // The normal-form rewrite, kept when it emits fewer operations.
        let mark = table.len();
        let cx = PolyContext {
            params: &param_syms,
            state: &state,
            sin_cos_batch: &trig[1],
            // A normal form with more terms in one polynomial than the DAG has operations in
            // all its entries cannot be cheaper, so the attempt stops there.
            limits: NfLimits {
                max_terms: POLY_MAX_TERMS.min(stats.ops_after.total as usize),
            },
        };
        let nonzero: BTreeSet<Id> = entries
            .iter()
            .copied()
            .filter(|&e| arena.as_num(e).is_none())
            .collect();
        let rewritten = if failed.iter().any(|f| f.is_subset(&nonzero)) {
            None
        } else {
            poly::rewrite(&mut arena, &entries, &cx, &mut table)
        };
        if rewritten.is_none() && !nonzero.is_empty() {
            failed.push(nonzero);
        }
        if let Some(r) = rewritten {
            let coef_syms: BTreeSet<Id> = table.syms.iter().copied().collect();
            let mut reads = used_symbols(&arena, &r.entries);
            reads.extend(r.reads.iter().copied());
            let mut b = bindings;
            b.extend(r.bindings);
            let cand = Candidate {
                entries: r.entries,
                bindings: b,
                prelude: r.prelude,
                prelude_ops: r.prelude_ops,
                reads,
                coefficients: true,
            };
            let (t, st) = cand.emit(&arena, def, &trig, [&coef_syms, &q_syms, &extra])?;
            if st.ops_after.total < stats.ops_after.total {
                (tokens, stats) = (t, st);
            } else {
                table.truncate(mark);
            }
        }
        // The totals keep describing the matrices of the API; the contracted terms are extra
        // fast paths over the same expressions.
        if def.name == "reduced_dynamics_partials" {
            ops_derivatives = stats.ops_after;
        }
        if !CONTRACTED.contains(&def.name) {
            before = add_counts(before, stats.ops_before);
            after = add_counts(after, stats.ops_after);
        }
        if def.name == "reduced_forward_terms" {
            tokens = super::trig_input::emit_trig_items(tokens, &def.doc, &trig[1]);
        }
        fns.push(tokens);
    }
    fns.push(forward::functions(d));
    fns.push(emit_coefficients(&arena, &table, &param_bindings)?);
    if !d.params.is_empty() {
        fns.push(super::regressor::items(d)?.tokens);
    }

    let docs = doc::module_doc(d, report, &coords, &vels, &inputs);
    let doc_attrs = docs.iter().map(|line| {
        let line = if line.is_empty() {
            String::new()
        } else {
            format!(" {line}")
        };
        quote!(#![doc = #line])
    });
    let header = HEADER.trim_start_matches("//!").to_owned();
    let items = items::items(d, &coords, &vels, &inputs, table.len())?;
    let file = quote! {
        #![doc = #header]
        #![doc = ""]
        #(#doc_attrs)*
        // Exact f64 literals of the description can look like rounded constants to clippy;
        // the engine's CSE can leave redundant parentheses and `a - (a)` terms of entries
        // that are identically zero but not recognised as such by construction-time
        // simplification. Both are harmless in straight-line code. The fused
        // `reduced_dynamics` returns a five-matrix tuple, which clippy calls complex.
        #![allow(clippy::approx_constant, clippy::excessive_precision, clippy::eq_op, clippy::type_complexity, unused_parens)]

        use crate::Dynamics;
        use nalgebra::{RealField, SMatrix, SVector};

        #items

        #(#fns)*
    };
    let source = render_file(file)?;
    Ok(EmittedModule {
        source,
        ops_before: before,
        ops_after: after,
        ops_derivatives,
    })
}

/// Adds two operation counts field by field.
fn add_counts(a: OpCount, b: OpCount) -> OpCount {
    OpCount {
        add: a.add.saturating_add(b.add),
        mul: a.mul.saturating_add(b.mul),
        pow: a.pow.saturating_add(b.pow),
        trig: a.trig.saturating_add(b.trig),
        total: a.total.saturating_add(b.total),
    }
}
