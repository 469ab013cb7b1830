//! `reduced_forward_terms` with its sines and cosines as an argument: the variant an integrator
//! calls when it already has them (an RK4 stage rotates the step's first (sin, cos) by the stage's
//! small angle increment instead of reducing and evaluating each angle again).
//!
//! The emitted fused function computes the (sin, cos) of every joint angle it reads in one batched
//! call at its start, `crate::trig::sin_cos_n([q[a], q[b], ...])` (the DAG emission and the
//! normal-form rewrite both write that call, with the batch path of `shared::trig_paths`, which is
//! passed in here too). [`with_trig_argument`] rewrites the emitted tokens:
//! every such call whose lanes are all coordinates `q[i]` becomes `[sc[a], sc[b], ...]`, read from a
//! new first argument `sc: &[(T, T); NQ]` indexed by coordinate, and the function is renamed. The
//! rest of the body is untouched, so the variant given the same sines and cosines computes the same
//! bits. [`emit_trig_items`] then emits the variant, `forward_trig` (the same batched call over the
//! coordinates found, scattered by coordinate), the wrapper that keeps the original name and
//! signature, and the mask of those coordinates.

use proc_macro2::{Delimiter, Group, Ident, Literal, Span, TokenStream, TokenTree};
use quote::quote;

/// The emitted function `f` renamed to `name`, with `sc: &[(T, T); NQ]` as its first argument and
/// its batched trigonometry (calls of `batch`, the path of a `fn([T; N]) -> [(T, T); N]`) read from
/// it; also the coordinates read that way (sorted, each once). Documentation attributes of `f` are
/// dropped (the caller writes the variant's own).
pub fn with_trig_argument(
    f: TokenStream,
    name: &Ident,
    batch: &TokenStream,
) -> (TokenStream, Vec<usize>) {
    let path: Vec<String> = batch.clone().into_iter().map(|t| t.to_string()).collect();
    let mut coords = Vec::new();
    let mut out = Vec::new();
    let mut toks = f.into_iter().peekable();
    let mut renamed = false;
    let mut args_done = false;
    while let Some(t) = toks.next() {
        match &t {
            // `#[doc = ...]`: dropped with its bracket group.
            TokenTree::Punct(p) if p.as_char() == '#' => {
                if let Some(TokenTree::Group(g)) = toks.peek()
                    && g.delimiter() == Delimiter::Bracket
                    && is_doc(g)
                {
                    toks.next();
                    continue;
                }
                out.push(t);
            }
            TokenTree::Ident(i) if i == "fn" && !renamed => {
                out.push(t);
                // The function's own name follows `fn`.
                toks.next();
                out.push(TokenTree::Ident(name.clone()));
                renamed = true;
            }
            TokenTree::Group(g)
                if renamed && !args_done && g.delimiter() == Delimiter::Parenthesis =>
            {
                let inner = g.stream();
                let mut ng = Group::new(Delimiter::Parenthesis, quote!(sc: &[(T, T); NQ], #inner));
                ng.set_span(g.span());
                out.push(TokenTree::Group(ng));
                args_done = true;
            }
            TokenTree::Group(g) if args_done => {
                out.push(TokenTree::Group(rewrite_group(g, &path, &mut coords)));
            }
            _ => out.push(t),
        }
    }
    coords.sort_unstable();
    coords.dedup();
    (out.into_iter().collect(), coords)
}

/// Whether an attribute's bracket group is `doc = ...`.
fn is_doc(g: &Group) -> bool {
    matches!(g.stream().into_iter().next(), Some(TokenTree::Ident(i)) if i == "doc")
}

/// `g` with every batched trigonometry call inside it (at any depth) replaced by reads of `sc`;
/// `path` is the batch function's path, token by token.
fn rewrite_group(g: &Group, path: &[String], coords: &mut Vec<usize>) -> Group {
    let mut ng = Group::new(g.delimiter(), rewrite_stream(g.stream(), path, coords));
    ng.set_span(g.span());
    ng
}

/// The tokens of `ts` with each `path([q[a], ...])` whose lanes are all `q[i]` replaced by
/// `[sc[a], ...]`.
fn rewrite_stream(ts: TokenStream, path: &[String], coords: &mut Vec<usize>) -> TokenStream {
    let toks: Vec<TokenTree> = ts.into_iter().collect();
    let mut out = Vec::with_capacity(toks.len());
    let mut i = 0;
    while i < toks.len() {
        if let Some((lanes, used)) = batch_call_at(&toks[i..], path) {
            let reads = lanes.iter().map(|&c| {
                let c = Literal::usize_unsuffixed(c);
                quote!(sc[#c])
            });
            out.extend(quote!([#(#reads),*]));
            coords.extend(lanes);
            i += used;
            continue;
        }
        match &toks[i] {
            TokenTree::Group(g) => out.push(TokenTree::Group(rewrite_group(g, path, coords))),
            t => out.push(t.clone()),
        }
        i += 1;
    }
    out.into_iter().collect()
}

/// If `t` starts with `path ( [ q [ a ] , q [ b ] ... ] )`, the lanes' coordinates and the number of
/// tokens the call spans (the path's tokens and the argument group).
fn batch_call_at(t: &[TokenTree], path: &[String]) -> Option<(Vec<usize>, usize)> {
    if t.len() < path.len() + 1 {
        return None;
    }
    let is_path = t.iter().zip(path).all(|(tok, want)| {
        matches!(tok, TokenTree::Ident(_) | TokenTree::Punct(_)) && tok.to_string() == *want
    });
    if !is_path {
        return None;
    }
    let TokenTree::Group(args) = &t[path.len()] else {
        return None;
    };
    if args.delimiter() != Delimiter::Parenthesis {
        return None;
    }
    let inner: Vec<TokenTree> = args.stream().into_iter().collect();
    let [TokenTree::Group(list)] = inner.as_slice() else {
        return None;
    };
    if list.delimiter() != Delimiter::Bracket {
        return None;
    }
    let mut lanes = Vec::new();
    let items: Vec<TokenTree> = list.stream().into_iter().collect();
    for lane in items.split(|x| matches!(x, TokenTree::Punct(p) if p.as_char() == ',')) {
        match lane {
            [] => continue,
            [TokenTree::Ident(q), TokenTree::Group(ix)]
                if q == "q" && ix.delimiter() == Delimiter::Bracket =>
            {
                let n: usize = ix.stream().to_string().trim().parse().ok()?;
                lanes.push(n);
            }
            _ => return None,
        }
    }
    if lanes.is_empty() {
        return None;
    }
    Some((lanes, path.len() + 1))
}

/// The items that replace the emitted `reduced_forward_terms` `f` (whose documentation `doc` is
/// kept for the wrapper): `FORWARD_TRIG`, `forward_trig`, the variant `reduced_forward_terms_trig`
/// and the wrapper `reduced_forward_terms`, which evaluates `forward_trig` and calls the variant.
/// `batch` is the batched trigonometry's path that `f` was emitted with; `forward_trig` calls it.
pub fn emit_trig_items(f: TokenStream, doc: &str, batch: &TokenStream) -> TokenStream {
    let variant = Ident::new("reduced_forward_terms_trig", Span::call_site());
    let (body, coords) = with_trig_argument(f, &variant, batch);
    let lanes: Vec<TokenStream> = coords
        .iter()
        .map(|&c| {
            let c = Literal::usize_unsuffixed(c);
            quote!(q[#c])
        })
        .collect();
    let stores = coords.iter().enumerate().map(|(j, &c)| {
        let (j, c) = (Literal::usize_unsuffixed(j), Literal::usize_unsuffixed(c));
        quote!(sc[#c] = t[#j];)
    });
    let marks = coords.iter().map(|&c| {
        let c = Literal::usize_unsuffixed(c);
        quote!(m[#c] = true;)
    });
    let trig_fn = if coords.is_empty() {
        quote! {
            /// (sin q_i, cos q_i) of the coordinates `reduced_forward_terms_trig` reads: none
            /// here, so every entry is (0, 1).
            pub fn forward_trig<T: nalgebra::RealField + Copy>(_q: &nalgebra::SVector<T, NQ>) -> [(T, T); NQ] {
                [(T::zero(), T::one()); NQ]
            }
        }
    } else {
        quote! {
            /// (sin q_i, cos q_i) of every coordinate `reduced_forward_terms_trig` reads through
            /// its sine and cosine (those of [`FORWARD_TRIG`]), from the same batched call the fused
            /// function makes, so the wrapper's bits are the fused function's; (0, 1) elsewhere.
            pub fn forward_trig<T: nalgebra::RealField + Copy>(q: &nalgebra::SVector<T, NQ>) -> [(T, T); NQ] {
                let t = #batch([#(#lanes),*]);
                let mut sc = [(T::zero(), T::one()); NQ];
                #(#stores)*
                sc
            }
        }
    };
    let doc_lines = doc.lines().map(|l| {
        let l = format!(" {l}");
        quote!(#[doc = #l])
    });
    quote! {
        /// The coordinates whose sine and cosine `reduced_forward_terms_trig` reads from its `sc`
        /// argument (the joint angles of the fused terms).
        pub const FORWARD_TRIG: [bool; NQ] = {
            let mut m = [false; NQ];
            #(#marks)*
            m
        };
        #trig_fn
        #(#doc_lines)*
        #[inline]
        pub fn reduced_forward_terms<T: nalgebra::RealField + Copy>(
            p: &Params<T>,
            k: &Coefficients<T>,
            q: &nalgebra::SVector<T, NQ>,
            nu: &nalgebra::SVector<T, NV>,
        ) -> crate::ForwardTerms<T, NQ, NV, NU> {
            reduced_forward_terms_trig(&forward_trig(q), p, k, q, nu)
        }
        /// [`reduced_forward_terms`] with the sines and cosines of the coordinates marked in
        /// [`FORWARD_TRIG`] given: `sc[i]` = (sin q_i, cos q_i) (other entries are not read). With
        /// `sc = forward_trig(q)` it is `reduced_forward_terms` to the bit; an integrator that
        /// has (sin, cos) of a nearby angle can rotate them instead (`crate::trig::rotate`).
        #body
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::format_ident;

    #[test]
    fn batched_calls_become_reads_of_the_argument() {
        let f = quote! {
            #[doc = " old"]
            #[allow(unused_variables)]
            pub fn reduced_forward_terms<T: nalgebra::RealField + Copy>(_p: &Params<T>, q: &nalgebra::SVector<T, NQ>) -> T {
                let (sc, w1) = {
                    let sc = crate::trig::sin_cos_n([q[3], q[4], q[2]]);
                    let w1 = sc[0].1 * q[0];
                    (sc, w1)
                };
                let other = crate::trig::sin_cos_n([p.a]);
                let elsewhere = other::sin_cos_n([q[1]]);
                w1 + sc[1].0
            }
        };
        let name = format_ident!("renamed");
        let (out, coords) = with_trig_argument(f, &name, &quote!(crate::trig::sin_cos_n));
        let s = out.to_string();
        assert_eq!(coords, vec![2, 3, 4]);
        assert!(s.contains("fn renamed"), "{s}");
        assert!(s.contains("(sc : & [(T , T) ; NQ] , _p"), "{s}");
        assert!(s.contains("let sc = [sc [3] , sc [4] , sc [2]]"), "{s}");
        // A lane that is not a coordinate keeps its call; the documentation goes.
        assert!(s.contains("crate :: trig :: sin_cos_n ([p . a])"), "{s}");
        assert!(!s.contains("old") && s.contains("allow"), "{s}");
        // Only calls of the given path are batches.
        assert!(s.contains("other :: sin_cos_n ([q [1]])"), "{s}");
    }
}
