//! Rust emission: one straight-line, allocation-free, generic function per output set.
//!
//! The emitted function is `pub fn name<T: nalgebra::RealField + Copy>(args) -> Ret`.
//! Temporaries follow the [`cse`](super::cse) plan; single-use nodes are inlined.
//! Negative coefficients become subtractions or a sign carried to the user, integer
//! powers become repeated products (`x^-2` is `T::one() / (x * x)`), and literals
//! are `nalgebra::convert::<f64, T>(lit)` with `lit` Rust's shortest round-trip
//! form, so f64 instantiations see exactly the arena's constants.

use super::arena::{Arena, Id, Node};
use super::count::{OpCount, tree_ops};
use super::cse::{is_signed_symbol, is_unit_literal, plan};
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
    /// `let` statements (name, statement) emitted first, e.g. the monomials of a
    /// [`poly`](super::poly) rewrite, which `bindings` may read by name.
    pub prelude: Vec<(proc_macro2::Ident, TokenStream)>,
    /// The operations of `prelude`, added to the emitted count.
    pub prelude_ops: OpCount,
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
    let mut temp_names: Vec<proc_macro2::Ident> =
        spec.prelude.iter().map(|p| p.0.clone()).collect();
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
    for (i, &id) in plan.order.iter().enumerate() {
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
                temp_names.push(t.clone());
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
            temp_names.push(t.clone());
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
    let (ret_types, out_stmts, out_names) = outputs(arena, spec, &plan, &mut forms, &mut ops)?;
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
    let ret_val = if out_names.len() == 1 {
        out_names[0].clone()
    } else {
        quote!((#(#out_names),*))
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
            #(#stmts)*
            #(#out_stmts)*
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

/// Groups `let` statements into blocks returning tuples, about sqrt(n) per block.
///
/// Every `let` opens a debuginfo scope nested in the previous one; thousands of
/// them in one block (a 7-DoF Coriolis matrix has ~4500) overflow LLVM's stack
/// while it writes debug info. `let (t0, .., tk) = { let t0 = ..; ..; (t0, .., tk) };`
/// keeps the nesting depth near 2 sqrt(n) without changing the generated values.
fn chunk_lets(stmts: Vec<TokenStream>, names: &[proc_macro2::Ident]) -> Vec<TokenStream> {
    let n = stmts.len();
    if n <= 64 {
        return stmts;
    }
    let size = (n as f64).sqrt().ceil() as usize;
    stmts
        .chunks(size)
        .zip(names.chunks(size))
        .map(|(body, ids)| quote!(let (#(#ids),*,) = { #(#body)* (#(#ids),*,) };))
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

/// Return types, assignment statements and variable names of the outputs.
fn outputs(
    arena: &Arena,
    spec: &FnSpec,
    plan: &super::cse::Plan,
    forms: &mut [Option<Form>],
    ops: &mut OpCount,
) -> Result<OutputParts, Error> {
    let (mut types, mut stmts, mut names) = (Vec::new(), Vec::new(), Vec::new());
    for (n, o) in spec.outputs.iter().enumerate() {
        let var = format_ident!("out{}", n);
        let (c, r, cl) = (
            o.cols,
            Literal::usize_unsuffixed(o.rows),
            Literal::usize_unsuffixed(o.cols),
        );
        let ty = if c == 1 {
            quote!(nalgebra::SVector<T, #r>)
        } else {
            quote!(nalgebra::SMatrix<T, #r, #cl>)
        };
        let ctor = if c == 1 {
            quote!(nalgebra::SVector::<T, #r>)
        } else {
            quote!(nalgebra::SMatrix::<T, #r, #cl>)
        };
        let mut assigns = Vec::new();
        for (k, &e) in o.data.iter().enumerate() {
            if arena.as_num(e) == Some(0.0) {
                continue;
            }
            let f = take_form(arena, plan, forms, ops, e).ok_or_else(|| Error::Emit {
                reason: format!(
                    "function '{}': output '{}' entry {k} missing",
                    spec.name, o.name
                ),
            })?;
            let ts = materialize(f).ts;
            let (i, j) = (
                Literal::usize_unsuffixed(k / c),
                Literal::usize_unsuffixed(k % c),
            );
            assigns.push(if c == 1 {
                quote!(#var[#i] = #ts;)
            } else {
                quote!(#var[(#i, #j)] = #ts;)
            });
        }
        if assigns.is_empty() {
            stmts.push(quote!(let #var = #ctor::zeros();));
        } else {
            stmts.push(quote!(let mut #var = #ctor::zeros();));
            stmts.extend(assigns);
        }
        types.push(ty);
        names.push(quote!(#var));
    }
    Ok((types, stmts, names))
}

/// Pretty-prints emitted items as a file (syn + prettyplease; byte-stable).
pub fn render_file(tokens: TokenStream) -> Result<String, Error> {
    let file: syn::File = syn::parse2(tokens).map_err(|e| Error::Emit {
        reason: format!("generated code does not parse: {e}"),
    })?;
    Ok(prettyplease::unparse(&file))
}
