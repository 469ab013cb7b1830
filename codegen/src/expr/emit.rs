//! Rust emission: one straight-line, allocation-free, generic function per output set.
//!
//! The emitted function is `pub fn name<T: nalgebra::RealField + Copy>(args) -> Ret`.
//! Temporaries follow the [`cse`](super::cse) plan; single-use nodes are inlined.
//! Negative coefficients become subtractions or a sign carried to the user, integer
//! powers become repeated products (`x^-2` is `T::one() / (x * x)`), and literals
//! are `nalgebra::convert::<f64, T>(lit)` with `lit` Rust's shortest round-trip
//! form, so f64 instantiations see exactly the arena's constants.
//!
//! Statements follow the outputs, not the arena: each output entry is preceded by the temporaries
//! it needs that are not emitted yet and stored as soon as they are, and the entries come in the
//! order of `schedule.rs` (the entry that changes the number of live temporaries least comes next).
//! Emitting every temporary first and every store last kept hundreds of values alive across the
//! whole function, which the 16 SSE registers of a portable x86-64 build turned into stack spills
//! (two thirds of a 7-DoF arm's Coriolis matrix's instructions were moves).

use super::arena::{Arena, Id, Node};
use super::count::{OpCount, tree_ops};
use super::cse::{is_signed_symbol, is_unit_literal, plan};
use super::schedule::{Step, schedule};
use crate::Error;
use proc_macro2::{Literal, Span, TokenStream};
use quote::{format_ident, quote};

/// One named output matrix of a function.
#[derive(Clone, Debug)]
pub struct Output {
    /// Name, used in the generated documentation.
    pub name: String,
    /// Number of rows.
    pub rows: usize,
    /// Number of columns (1 gives an `SVector`).
    pub cols: usize,
    /// Entries, row-major.
    pub data: Vec<Id>,
}

/// Everything needed to emit one function.
#[derive(Clone, Debug)]
pub struct FnSpec {
    /// The function's name.
    pub name: String,
    /// Its documentation (one or more lines).
    pub doc: String,
    /// The argument list, e.g. `quote!(p: &Params<T>, q: &SVector<T, 5>)`.
    pub args: TokenStream,
    /// For each symbol used, the Rust expression of type `T` that supplies it.
    pub bindings: Vec<(Id, TokenStream)>,
    /// The outputs, returned in this order (a tuple when there are several).
    pub outputs: Vec<Output>,
    /// The path of a `fn(T) -> (T, T)` returning (sin x, cos x) in one call, used wherever both
    /// of one angle are needed (one argument reduction instead of two library calls); `None`
    /// emits `x.sin()` and `x.cos()`.
    pub sin_cos: Option<TokenStream>,
    /// The path of a `fn([T; N]) -> [(T, T); N]` giving (sin, cos) of every lane in one call. With
    /// it, every sine and cosine of an argument symbol (a joint angle) comes from one call at the
    /// start of the function (see `batched_trig`); `None` leaves them to `sin_cos` where each is
    /// first needed.
    pub sin_cos_batch: Option<TokenStream>,
    /// `let` statements (name, statement) emitted first, e.g. the monomials of a
    /// [`poly`](super::poly) rewrite, which `bindings` may read by name.
    pub prelude: Vec<(proc_macro2::Ident, TokenStream)>,
    /// The operations of `prelude`, added to the emitted count.
    pub prelude_ops: OpCount,
    /// A struct to return instead of a tuple, with one field per output (in order).
    pub ret_struct: Option<RetStruct>,
}

/// A named struct returned by an emitted function: its type and the field of each output.
#[derive(Clone, Debug)]
pub struct RetStruct {
    /// The struct's type, e.g. `quote!(crate::ForwardTerms<T, NQ, NV, NU>)`.
    pub ty: TokenStream,
    /// The field holding each output, in the order of `FnSpec::outputs`.
    pub fields: Vec<proc_macro2::Ident>,
}

/// What emission did: operations before (tree) and after (emitted) CSE.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EmitStats {
    /// Operations of the outputs written as trees.
    pub ops_before: OpCount,
    /// Operations of the emitted code (`pow` is always 0: powers are products).
    pub ops_after: OpCount,
    /// Number of `let` temporaries.
    pub temporaries: usize,
}

/// Binding strength of an emitted expression, weakest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Prec {
    Sum,
    Product,
    Unary,
    Atom,
}

/// An emitted expression whose value is `-ts` when `neg` is set, `ts` otherwise.
#[derive(Clone, Debug)]
struct Form {
    ts: TokenStream,
    prec: Prec,
    neg: bool,
}

fn paren_below(f: &Form, min: Prec) -> TokenStream {
    let ts = &f.ts;
    if f.prec < min {
        quote!((#ts))
    } else {
        ts.clone()
    }
}

/// The expression with its sign applied.
fn materialize(f: Form) -> Form {
    if !f.neg {
        return f;
    }
    let inner = paren_below(&f, Prec::Unary);
    Form {
        ts: quote!(-#inner),
        prec: Prec::Unary,
        neg: false,
    }
}

fn literal(v: f64, fn_name: &str) -> Result<Form, Error> {
    if !v.is_finite() {
        return Err(Error::Emit {
            reason: format!("function '{fn_name}': non-finite constant {v}"),
        });
    }
    Ok(Form {
        ts: magnitude_literal(v.abs()),
        prec: Prec::Atom,
        neg: v < 0.0,
    })
}

/// The tokens of a non-negative finite constant of type `T`: `T::one()`, `T::zero()`, or
/// `nalgebra::convert::<f64, T>(lit)` with `lit` from [`f64_lit`].
pub(crate) fn magnitude_literal(a: f64) -> TokenStream {
    if a == 1.0 {
        quote!(T::one())
    } else if a == 0.0 {
        quote!(T::zero())
    } else {
        let lit = f64_lit(a);
        quote!(nalgebra::convert::<f64, T>(#lit))
    }
}

/// The f64 literal of a finite `v` that round-trips exactly: Rust's shortest round-trip form
/// with an `_f64` suffix, a negative value as unary minus. The one float-literal printer of
/// the crate (function bodies, the normal-form rewrite and the generated constants use it).
pub(crate) fn f64_lit(v: f64) -> TokenStream {
    let mut s = format!("{:?}", v.abs());
    if !s.contains(['.', 'e', 'E']) {
        s.push_str(".0");
    }
    let lit = syn::LitFloat::new(&format!("{s}_f64"), Span::call_site());
    if v < 0.0 { quote!(-#lit) } else { quote!(#lit) }
}

/// Classifies a binding expression so that it is parenthesised where needed.
fn binding_form(ts: &TokenStream) -> Form {
    let atomic = matches!(
        syn::parse2::<syn::Expr>(ts.clone()),
        Ok(syn::Expr::Path(_)
            | syn::Expr::Field(_)
            | syn::Expr::Index(_)
            | syn::Expr::Call(_)
            | syn::Expr::MethodCall(_)
            | syn::Expr::Paren(_)
            | syn::Expr::Lit(_))
    );
    let ts = if atomic { ts.clone() } else { quote!((#ts)) };
    Form {
        ts,
        prec: Prec::Atom,
        neg: false,
    }
}

/// Joins factors with `*` (at least one factor).
fn product(items: &[Form], ops: &mut OpCount) -> TokenStream {
    let mut it = items.iter();
    let mut ts = paren_below(it.next().expect("one factor"), Prec::Product);
    for f in it {
        let x = paren_below(f, Prec::Unary);
        ts.extend(quote!(* #x));
        ops.mul += 1;
    }
    ts
}

/// The lanes of the batched trigonometry: each argument symbol whose sine or cosine the plan
/// holds, in plan order, with the positions of those Sin and Cos nodes.
fn batched_trig(arena: &Arena, plan: &super::cse::Plan) -> Vec<(Id, Vec<usize>)> {
    let mut lanes: Vec<(Id, Vec<usize>)> = Vec::new();
    for (i, &id) in plan.order.iter().enumerate() {
        if let Node::Sin(a) | Node::Cos(a) = arena.node(id)
            && matches!(arena.node(a), Node::Sym(_))
        {
            match lanes.iter_mut().find(|l| l.0 == a) {
                Some(l) => l.1.push(i),
                None => lanes.push((a, vec![i])),
            }
        }
    }
    lanes
}

/// Emits the function described by `spec`; see the module documentation.
pub fn emit_fn(arena: &Arena, spec: &FnSpec) -> Result<(TokenStream, EmitStats), Error> {
    let name = &spec.name;
    if syn::parse_str::<syn::Ident>(name).is_err() {
        return Err(Error::Emit {
            reason: format!("function name '{name}' is not a Rust identifier"),
        });
    }
    let roots: Vec<Id> = spec
        .outputs
        .iter()
        .flat_map(|o| o.data.iter().copied())
        .filter(|&e| arena.as_num(e) != Some(0.0))
        .collect();
    for o in &spec.outputs {
        if o.data.len() != o.rows * o.cols || o.rows == 0 || o.cols == 0 {
            return Err(Error::Emit {
                reason: format!(
                    "function '{name}': output '{}' has {} entries for {}x{}",
                    o.name,
                    o.data.len(),
                    o.rows,
                    o.cols
                ),
            });
        }
    }
    let all: Vec<Id> = spec
        .outputs
        .iter()
        .flat_map(|o| o.data.iter().copied())
        .collect();
    let ops_before = tree_ops(arena, &all);
    let plan = plan(arena, &roots);
    let mut bindings: Vec<(Id, Form)> = spec
        .bindings
        .iter()
        .map(|(id, ts)| (*id, binding_form(ts)))
        .collect();
    bindings.sort_by_key(|b| b.0);
    let mut ops = spec.prelude_ops;
    let mut forms: Vec<Option<Form>> = vec![None; plan.order.len()];
    let mut stmts: Vec<TokenStream> = spec.prelude.iter().map(|p| p.1.clone()).collect();
    let mut temporaries = 0usize;
    // The name each statement binds (None for a store), for `chunk_lets`.
    let mut temp_names: Vec<Option<proc_macro2::Ident>> =
        spec.prelude.iter().map(|p| Some(p.0.clone())).collect();
    // With a sin_cos path, sin(a) and cos(a) both in the plan come from one call: the first of
    // the two emits it and leaves the other's form in `paired`.
    let mut partner: Vec<Option<usize>> = vec![None; plan.order.len()];
    if spec.sin_cos.is_some() {
        let mut seen: std::collections::BTreeMap<(Id, bool), usize> = Default::default();
        for (i, &id) in plan.order.iter().enumerate() {
            if let Node::Sin(a) | Node::Cos(a) = arena.node(id) {
                let is_sin = matches!(arena.node(id), Node::Sin(_));
                seen.insert((a, is_sin), i);
                if let Some(&p) = seen.get(&(a, !is_sin)) {
                    partner[i] = Some(p);
                    partner[p] = Some(i);
                }
            }
        }
    }
    let mut paired: Vec<Option<Form>> = vec![None; plan.order.len()];
    // The batched trigonometry: its statement goes first, and its nodes' forms are set now.
    let mut batched = vec![false; plan.order.len()];
    if let Some(path) = &spec.sin_cos_batch {
        let lanes = batched_trig(arena, &plan);
        if !lanes.is_empty() {
            let t = format_ident!("t{}", temporaries);
            temporaries += 1;
            let mut args = Vec::new();
            for (lane, (arg, nodes)) in lanes.iter().enumerate() {
                // The argument is a symbol: its binding is its form (nothing emitted yet).
                let f = bindings
                    .binary_search_by_key(arg, |b| b.0)
                    .map(|k| bindings[k].1.clone())
                    .map_err(|_| Error::UnboundSymbol {
                        name: format!(
                            "{} (in function '{name}')",
                            arena.symbol_name(*arg).unwrap_or("?")
                        ),
                    })?;
                args.push(materialize(f).ts);
                ops.trig += 2;
                let lane = Literal::usize_unsuffixed(lane);
                for &i in nodes {
                    let ts = if matches!(arena.node(plan.order[i]), Node::Sin(_)) {
                        quote!(#t[#lane].0)
                    } else {
                        quote!(#t[#lane].1)
                    };
                    forms[i] = Some(Form {
                        ts,
                        prec: Prec::Atom,
                        neg: false,
                    });
                    batched[i] = true;
                    partner[i] = None;
                }
            }
            stmts.push(quote!(let #t = #path([#(#args),*]);));
            temp_names.push(Some(t));
        }
    }
    let (ret_types, out_decls, out_names) = outputs(arena, spec)?;
    for step in schedule(arena, &plan, &spec.outputs) {
        let i = match step {
            Step::Node(i) => i,
            Step::Store(o, k) => {
                let out = &spec.outputs[o];
                let f = take_form(arena, &plan, &mut forms, &mut ops, out.data[k]).ok_or_else(
                    || Error::Emit {
                        reason: format!(
                            "function '{name}': output '{}' entry {k} missing",
                            out.name
                        ),
                    },
                )?;
                let ts = materialize(f).ts;
                let var = &out_names[o];
                let (r, c) = (
                    Literal::usize_unsuffixed(k / out.cols),
                    Literal::usize_unsuffixed(k % out.cols),
                );
                stmts.push(if out.cols == 1 {
                    quote!(#var[#r] = #ts;)
                } else {
                    quote!(#var[(#r, #c)] = #ts;)
                });
                temp_names.push(None);
                continue;
            }
        };
        let id = plan.order[i];
        if batched[i] {
            continue;
        }
        if let Some(f) = paired[i].take() {
            forms[i] = Some(f);
            continue;
        }
        let mut child = |k: Id| -> Form {
            take_form(arena, &plan, &mut forms, &mut ops, k).expect("child emitted before parent")
        };
        let form = match arena.node(id) {
            Node::Num(b) => literal(f64::from_bits(b), name)?,
            Node::Sym(_) => match bindings.binary_search_by_key(&id, |b| b.0) {
                Ok(k) => bindings[k].1.clone(),
                Err(_) => {
                    let sym = arena.symbol_name(id).unwrap_or("?").to_owned();
                    return Err(Error::UnboundSymbol {
                        name: format!("{sym} (in function '{name}')"),
                    });
                }
            },
            Node::Add(_) => {
                let terms: Vec<Form> = arena.operands(id).iter().map(|&k| child(k)).collect();
                let all_neg = terms.iter().all(|t| t.neg);
                let first = terms.iter().position(|t| t.neg == all_neg).expect("a term");
                let mut ts = terms[first].ts.clone();
                for (j, t) in terms.iter().enumerate() {
                    if j == first {
                        continue;
                    }
                    ops.add += 1;
                    // Extending in place keeps long sums linear (re-quoting copies).
                    if t.neg == all_neg {
                        let x = &t.ts;
                        ts.extend(quote!(+ #x));
                    } else {
                        let x = paren_below(t, Prec::Product);
                        ts.extend(quote!(- #x));
                    }
                }
                Form {
                    ts,
                    prec: Prec::Sum,
                    neg: all_neg,
                }
            }
            Node::Mul(_) => {
                let factors: Vec<(Id, i32)> = arena
                    .operands(id)
                    .iter()
                    .map(|&k| match arena.node(k) {
                        // A power named by a temporary is read as one factor.
                        Node::Pow(b, e) if !plan.temp[plan.pos(k)] => (b, e),
                        _ => (k, 1),
                    })
                    .collect();
                let mut pows = Vec::new();
                let mut plain = Vec::new();
                for (k, e) in factors {
                    if arena.as_num(k).is_some_and(is_unit_literal) {
                        plain.push((true, literal(arena.as_num(k).unwrap_or(1.0), name)?, e));
                    } else if e == 1 {
                        let f = child(k);
                        plain.push((false, f, e));
                    } else {
                        // Powers are products of their (temporary) base; the Pow node
                        // itself is never read, so take nothing from it.
                        pows.push((k, e));
                    }
                }
                for (k, e) in pows {
                    let f = forms[plan.pos(k)].clone().expect("power base emitted");
                    plain.push((false, f, e));
                }
                product_form(plain, &mut ops)
            }
            Node::Pow(b, e) => {
                if !plan.temp[i] {
                    // Inlined powers are expanded where they are read (see `take_form`).
                    continue;
                }
                let f = forms[plan.pos(b)].clone().expect("power base emitted");
                product_form(vec![(false, f, e)], &mut ops)
            }
            Node::Sin(a) | Node::Cos(a) if partner[i].is_some() => {
                let f = materialize(child(a));
                let x = paren_below(&f, Prec::Atom);
                let path = spec.sin_cos.clone().unwrap_or_default();
                ops.trig += 2;
                let t = format_ident!("t{}", temporaries);
                temporaries += 1;
                stmts.push(quote!(let #t = #path(#x);));
                temp_names.push(Some(t.clone()));
                let atom = |ts: TokenStream| Form {
                    ts,
                    prec: Prec::Atom,
                    neg: false,
                };
                let (sin, cos) = (atom(quote!(#t.0)), atom(quote!(#t.1)));
                let (mine, theirs) = if matches!(arena.node(id), Node::Sin(_)) {
                    (sin, cos)
                } else {
                    (cos, sin)
                };
                if let Some(p) = partner[i] {
                    paired[p] = Some(theirs);
                }
                forms[i] = Some(mine);
                continue;
            }
            Node::Sin(a) | Node::Cos(a) => {
                let f = materialize(child(a));
                let x = paren_below(&f, Prec::Atom);
                ops.trig += 1;
                let ts = if matches!(arena.node(id), Node::Sin(_)) {
                    quote!(#x.sin())
                } else {
                    quote!(#x.cos())
                };
                Form {
                    ts,
                    prec: Prec::Atom,
                    neg: false,
                }
            }
        };
        forms[i] = Some(if plan.temp[i] {
            let t = format_ident!("t{}", temporaries);
            temporaries += 1;
            let ts = &form.ts;
            stmts.push(quote!(let #t = #ts;));
            temp_names.push(Some(t.clone()));
            Form {
                ts: quote!(#t),
                prec: Prec::Atom,
                neg: form.neg,
            }
        } else {
            form
        });
    }
    let stmts = chunk_lets(stmts, &temp_names);
    let out_stmts = out_decls;
    ops.total = ops.add + ops.mul + ops.trig;
    let fname = format_ident!("{}", spec.name);
    let args = &spec.args;
    let docs: Vec<TokenStream> = spec
        .doc
        .lines()
        .map(|l| {
            let l = format!(" {l}");
            quote!(#[doc = #l])
        })
        .collect();
    let ret = if ret_types.len() == 1 {
        ret_types[0].clone()
    } else {
        quote!((#(#ret_types),*))
    };
    let ret_val = if out_names.len() == 1 && spec.ret_struct.is_none() {
        out_names[0].clone()
    } else {
        quote!(out)
    };
    let tokens = quote! {
        #(#docs)*
        #[allow(
            unused_variables,
            clippy::too_many_lines,
            clippy::unreadable_literal,
            clippy::excessive_precision,
            clippy::approx_constant,
            clippy::many_single_char_names,
            clippy::similar_names,
            clippy::neg_multiply,
            clippy::let_and_return,
            clippy::double_parens,
            clippy::suboptimal_flops,
            clippy::precedence
        )]
        pub fn #fname<T: nalgebra::RealField + Copy>(#args) -> #ret {
            #(#out_stmts)*
            #(#stmts)*
            #ret_val
        }
    };
    Ok((
        tokens,
        EmitStats {
            ops_before,
            ops_after: ops,
            temporaries,
        },
    ))
}

/// Groups statements into blocks that return the temporaries they bind, about sqrt(n) per block.
///
/// Every `let` opens a debuginfo scope nested in the previous one; thousands of
/// them in one block (a 7-DoF Coriolis matrix has ~4500) overflow LLVM's stack
/// while it writes debug info. `let (t0, .., tk) = { let t0 = ..; ..; (t0, .., tk) };`
/// keeps the nesting depth near 2 sqrt(n) without changing the generated values; stores into
/// the outputs (`names` entry `None`) stay in their block, and a block binding nothing is a plain
/// block.
fn chunk_lets(stmts: Vec<TokenStream>, names: &[Option<proc_macro2::Ident>]) -> Vec<TokenStream> {
    let n = stmts.len();
    if n <= 64 {
        return stmts;
    }
    let size = (n as f64).sqrt().ceil() as usize;
    stmts
        .chunks(size)
        .zip(names.chunks(size))
        .map(|(body, ids)| {
            let ids: Vec<&proc_macro2::Ident> = ids.iter().flatten().collect();
            if ids.is_empty() {
                quote!({ #(#body)* })
            } else {
                quote!(let (#(#ids),*,) = { #(#body)* (#(#ids),*,) };)
            }
        })
        .collect()
}

/// A node's form: cloned when shared (temporary or leaf), moved out otherwise;
/// an inlined power is expanded here from its (shared) base.
fn take_form(
    arena: &Arena,
    plan: &super::cse::Plan,
    forms: &mut [Option<Form>],
    ops: &mut OpCount,
    k: Id,
) -> Option<Form> {
    let p = plan.pos(k);
    if let Node::Pow(b, e) = arena.node(k)
        && !plan.temp[p]
    {
        let f = forms[plan.pos(b)].clone()?;
        return Some(product_form(vec![(false, f, e)], ops));
    }
    let shared = plan.temp[p]
        || matches!(arena.node(k), Node::Num(_) | Node::Sym(_))
        || is_signed_symbol(arena, k);
    if shared {
        forms[p].clone()
    } else {
        forms[p].take()
    }
}

/// A product of `(is unit constant, form, exponent)` factors; unit constants contribute a sign only.
fn product_form(factors: Vec<(bool, Form, i32)>, ops: &mut OpCount) -> Form {
    let mut neg = false;
    let mut num: Vec<Form> = Vec::new();
    let mut den: Vec<Form> = Vec::new();
    for (unit, f, e) in factors {
        // A negative base changes the sign only under an odd power.
        neg ^= f.neg && e % 2 != 0;
        if unit {
            continue;
        }
        let mag = Form { neg: false, ..f };
        let target = if e > 0 { &mut num } else { &mut den };
        for _ in 0..e.unsigned_abs() {
            target.push(mag.clone());
        }
    }
    let numer = if num.is_empty() {
        quote!(T::one())
    } else {
        product(&num, ops)
    };
    if den.is_empty() {
        let prec = if num.len() > 1 {
            Prec::Product
        } else {
            num.first().map_or(Prec::Atom, |f| f.prec)
        };
        return Form {
            ts: numer,
            prec,
            neg,
        };
    }
    let d = product(&den, ops);
    let d = if den.len() > 1 || den[0].prec < Prec::Unary {
        quote!((#d))
    } else {
        d
    };
    ops.mul += 1;
    Form {
        ts: quote!(#numer / #d),
        prec: Prec::Product,
        neg,
    }
}

type OutputParts = (Vec<TokenStream>, Vec<TokenStream>, Vec<TokenStream>);

/// Return types, the declaration (zero-filled; stores follow as the body computes the entries) and
/// variable names of the outputs.
fn outputs(arena: &Arena, spec: &FnSpec) -> Result<OutputParts, Error> {
    let (mut types, mut ctors, mut names) = (Vec::new(), Vec::new(), Vec::new());
    // Several outputs live in one tuple (or the named struct) that is itself the returned value, so
    // every store lands in the caller's return slot; separate locals gathered into a tuple at the end
    // were built on the stack, zeroed there and copied out on every call.
    let several = spec.outputs.len() > 1 || spec.ret_struct.is_some();
    for (n, o) in spec.outputs.iter().enumerate() {
        let (c, r, cl) = (
            o.cols,
            Literal::usize_unsuffixed(o.rows),
            Literal::usize_unsuffixed(o.cols),
        );
        let (ty, ctor) = if c == 1 {
            (
                quote!(nalgebra::SVector<T, #r>),
                quote!(nalgebra::SVector::<T, #r>),
            )
        } else {
            (
                quote!(nalgebra::SMatrix<T, #r, #cl>),
                quote!(nalgebra::SMatrix::<T, #r, #cl>),
            )
        };
        types.push(ty);
        ctors.push(quote!(#ctor::zeros()));
        names.push(
            if let Some(f) = spec.ret_struct.as_ref().and_then(|r| r.fields.get(n)) {
                quote!(out.#f)
            } else if several {
                let i = Literal::usize_unsuffixed(n);
                quote!(out.#i)
            } else {
                let var = format_ident!("out{}", n);
                quote!(#var)
            },
        );
    }
    let written = spec
        .outputs
        .iter()
        .any(|o| o.data.iter().any(|&e| arena.as_num(e) != Some(0.0)));
    let m = if written { quote!(mut) } else { quote!() };
    if let Some(r) = &spec.ret_struct {
        let (ty, fields) = (&r.ty, &r.fields);
        // The type's generic arguments are written with `::<>` in expression position.
        let path: syn::Path = syn::parse2(ty.clone()).map_err(|e| Error::Emit {
            reason: format!("function '{}': return type does not parse: {e}", spec.name),
        })?;
        let ctor_path = turbofish(path);
        return Ok((
            vec![ty.clone()],
            vec![quote!(let #m out = #ctor_path { #(#fields: #ctors),* };)],
            names,
        ));
    }
    let binding = if several {
        quote!(let #m out = (#(#ctors),*);)
    } else {
        quote!(let #m out0 = #(#ctors)*;)
    };
    Ok((types, vec![binding], names))
}

/// `a::B<X, Y>` as `a::B::<X, Y>`, the form a path takes in expression position.
fn turbofish(mut path: syn::Path) -> TokenStream {
    if let Some(last) = path.segments.last_mut()
        && let syn::PathArguments::AngleBracketed(args) = &mut last.arguments
    {
        args.colon2_token = Some(Default::default());
    }
    quote!(#path)
}

/// Pretty-prints emitted items as a file (syn + prettyplease; byte-stable).
pub fn render_file(tokens: TokenStream) -> Result<String, Error> {
    let file: syn::File = syn::parse2(tokens).map_err(|e| Error::Emit {
        reason: format!("generated code does not parse: {e}"),
    })?;
    Ok(prettyplease::unparse(&file))
}
