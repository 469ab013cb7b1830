//! Emits the Rust module of one derived robot: constants, `Params`, ten functions, `Model`.
//!
//! Each of the ten functions is one straight-line function from the expression
//! engine's `emit_fn`; everything around them (names, parameter struct, geometry
//! constants, the `Dynamics` impl, the module documentation) is built here with
//! `quote` and rendered once by `render_file`, so the bytes are deterministic.

use super::{HEADER, add_counts};
use crate::Error;
use crate::derive::Derived;
use crate::expr::count::OpCount;
use crate::expr::emit::{FnSpec, Output, emit_fn, render_file};
use crate::expr::{Arena, Id, Matrix, Node};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};
use std::collections::BTreeSet;

/// The emitted module and its operation counts.
#[derive(Debug, Clone)]
pub struct EmittedModule {
    /// Module source (prettyplease layout).
    pub source: String,
    /// Sum over the ten functions of the tree operation counts (before CSE).
    pub ops_before: OpCount,
    /// Sum over the ten functions of the emitted operation counts (after CSE).
    pub ops_after: OpCount,
}

/// Which velocity-like argument a function takes besides `p` and `q`.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum Extra {
    None,
    Qd,
    Nu,
}

/// One of the ten functions of the generated API.
struct FnDef<'a> {
    name: &'static str,
    doc: String,
    /// The outputs, returned as a tuple when there are several.
    outputs: Vec<(&'static str, &'a Matrix)>,
    extra: Extra,
}

/// A float literal of type f64 that round-trips exactly (negative values as unary minus).
/// Printed like the engine's literals: Rust's shortest round-trip form with an `_f64` suffix.
pub(crate) fn f64_lit(v: f64) -> TokenStream {
    let mut s = format!("{:?}", v.abs());
    if !s.contains(['.', 'e', 'E']) {
        s.push_str(".0");
    }
    let l = syn::LitFloat::new(&format!("{s}_f64"), Span::call_site());
    if v < 0.0 { quote!(-#l) } else { quote!(#l) }
}

/// Every symbol reachable from `outputs`, found by a marking pass from the highest
/// id downward (children have smaller ids, so one descending sweep suffices).
pub(crate) fn used_symbols(arena: &Arena, outputs: &[Id]) -> BTreeSet<Id> {
    let mut marked = BTreeSet::new();
    let mut pending: BTreeSet<Id> = outputs.iter().copied().collect();
    let mut syms = BTreeSet::new();
    while let Some(id) = pending.pop_last() {
        if !marked.insert(id) {
            continue;
        }
        if let Node::Sym(_) = arena.node(id) {
            syms.insert(id);
        }
        pending.extend(arena.operands(id).iter().copied());
    }
    syms
}

/// The name after the `prefix.` of a contract symbol such as `q.theta`.
fn short_name(arena: &Arena, id: Id, prefix: &str) -> String {
    let full = arena.symbol_name(id).unwrap_or("?");
    full.strip_prefix(prefix)
        .and_then(|s| s.strip_prefix('.'))
        .unwrap_or(full)
        .to_owned()
}

pub(crate) fn gen_error(d: &Derived, element: &str, problem: String) -> Error {
    Error::Generate {
        path: d.robot.source.clone(),
        element: element.to_owned(),
        problem,
    }
}

/// Names of q, nu and tau as the generated constants list them.
pub(crate) fn names(d: &Derived) -> (Vec<String>, Vec<String>, Vec<String>) {
    let coords =
        d.q.iter()
            .map(|&id| short_name(&d.arena, id, "q"))
            .collect();
    let vels =
        d.nu.iter()
            .map(|&id| short_name(&d.arena, id, "nu"))
            .collect();
    let r = &d.robot;
    let mut inputs = vec![
        r.joints[r.right_wheel].name.clone(),
        r.joints[r.left_wheel].name.clone(),
    ];
    inputs.extend(r.arm_joints.iter().map(|&j| r.joints[j].name.clone()));
    (coords, vels, inputs)
}

/// Emits the whole module of `d`. See the module documentation.
///
/// # Errors
/// An emission error of the engine, or a function whose entries use a symbol
/// that is not one of its arguments (naming the function and the symbol).
pub fn emit_module(d: &Derived) -> Result<EmittedModule, Error> {
    let nq = d.q.len();
    let nv = d.nu.len();
    let (coords, vels, inputs) = names(d);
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
    ];

    let param_syms: BTreeSet<Id> = d.params.iter().map(|p| p.symbol).collect();
    let q_syms: BTreeSet<Id> = d.q.iter().copied().collect();
    let mut fns = Vec::new();
    let (mut before, mut after) = (OpCount::default(), OpCount::default());
    for def in &defs {
        let entries: Vec<Id> = def
            .outputs
            .iter()
            .flat_map(|(_, m)| m.data.iter().copied())
            .collect();
        let used = used_symbols(&d.arena, &entries);
        let mut bindings: Vec<(Id, TokenStream)> = Vec::new();
        for (i, &s) in d.q.iter().enumerate() {
            let i = Literal::usize_unsuffixed(i);
            bindings.push((s, quote!(q[#i])));
        }
        match def.extra {
            Extra::Qd => bindings.extend(d.qd.iter().enumerate().map(|(i, &s)| {
                let i = Literal::usize_unsuffixed(i);
                (s, quote!(qd[#i]))
            })),
            Extra::Nu => bindings.extend(d.nu.iter().enumerate().map(|(i, &s)| {
                let i = Literal::usize_unsuffixed(i);
                (s, quote!(nu[#i]))
            })),
            Extra::None => {}
        }
        for p in &d.params {
            let f = Ident::new(&p.field, Span::call_site());
            bindings.push((p.symbol, quote!(p.#f)));
        }
        let bound: BTreeSet<Id> = bindings.iter().map(|(s, _)| *s).collect();
        if let Some(&stray) = used.difference(&bound).next() {
            let name = d.arena.symbol_name(stray).unwrap_or("?").to_owned();
            return Err(gen_error(
                d,
                &format!("fn {}", def.name),
                format!("entries use symbol '{name}', which is not an argument"),
            ));
        }
        bindings.retain(|(s, _)| used.contains(s));
        // An argument no entry reads gets a leading underscore, so the generated code stays warning-free.
        let uses = |set: &BTreeSet<Id>| used.iter().any(|s| set.contains(s));
        let p_arg = if uses(&param_syms) {
            format_ident!("p")
        } else {
            format_ident!("_p")
        };
        let q_arg = if uses(&q_syms) {
            format_ident!("q")
        } else {
            format_ident!("_q")
        };
        let args = match def.extra {
            Extra::None => quote!(#p_arg: &Params<T>, #q_arg: &nalgebra::SVector<T, NQ>),
            Extra::Qd => {
                let s: BTreeSet<Id> = d.qd.iter().copied().collect();
                let a = if uses(&s) {
                    format_ident!("qd")
                } else {
                    format_ident!("_qd")
                };
                quote!(#p_arg: &Params<T>, #q_arg: &nalgebra::SVector<T, NQ>, #a: &nalgebra::SVector<T, NQ>)
            }
            Extra::Nu => {
                let s: BTreeSet<Id> = d.nu.iter().copied().collect();
                let a = if uses(&s) {
                    format_ident!("nu")
                } else {
                    format_ident!("_nu")
                };
                quote!(#p_arg: &Params<T>, #q_arg: &nalgebra::SVector<T, NQ>, #a: &nalgebra::SVector<T, NV>)
            }
        };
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
            // The model crate's (and an out-of-tree crate's re-export of) `model::trig`.
            sin_cos: Some(quote!(crate::trig::sin_cos)),
            outputs: def
                .outputs
                .iter()
                .map(|(name, m)| Output {
                    name: (*name).to_owned(),
                    rows: m.rows,
                    cols: m.cols,
                    data: m.data.clone(),
                })
                .collect(),
        };
        let (tokens, stats) = emit_fn(&d.arena, &spec)?;
        before = add_counts(before, stats.ops_before);
        after = add_counts(after, stats.ops_after);
        fns.push(tokens);
    }

    let docs = super::summary::module_doc(d, &coords, &vels, &inputs);
    let doc_attrs = docs.iter().map(|line| {
        let line = if line.is_empty() {
            String::new()
        } else {
            format!(" {line}")
        };
        quote!(#![doc = #line])
    });
    let header = HEADER.trim_start_matches("//!").to_owned();
    let items = super::items::items(d, &coords, &vels, &inputs)?;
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
    })
}
