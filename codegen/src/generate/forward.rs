//! Forward and inverse dynamics: a sparse L^T D L factorisation of Mbar emitted as straight-line code.
//!
//! Mbar of a tree-structured robot has structural zeros: entry (i, j) vanishes when neither of the two
//! coordinates is an ancestor of the other (an arm and a head on the same torso). Featherstone's
//! factorisation Mbar = L^T D L (L unit lower triangular, D diagonal), which eliminates from the last
//! coordinate to the first, keeps those zeros: when the coordinates are numbered parents first, the
//! nonzeros of row k of L are the ancestors of k, which are already coupled with each other, so there is
//! no fill-in. The pattern is read from the symbolic Mbar (entries that are identically the number 0), and
//! the elimination is carried out on it at generation time: every operation the emitted code performs is
//! on an entry that can be nonzero, and a fill-in, should a description number a child before its
//! parent, is computed rather than assumed away. No pivoting: Mbar is positive definite; a pivot that is
//! not positive and finite makes the factorisation return `None`.
//!
//! The functions emitted here (`factor_reduced_mass`, `solve_reduced_mass`, `reduced_input_map` and its
//! transpose, `reduced_forward_dynamics`, `inverse_dynamics`) read the matrices the fused
//! `reduced_forward_terms` returns, so they add no symbolic expression of their own.

use crate::derive::Derived;
use crate::expr::{Arena, Matrix};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

/// The structural nonzeros of a square symmetric matrix: `pattern[i][j]` for j <= i.
fn lower_pattern(arena: &Arena, m: &Matrix) -> Vec<Vec<bool>> {
    let zero = |i: usize, j: usize| arena.as_num(m.get(i, j)) == Some(0.0);
    (0..m.rows)
        .map(|i| (0..=i).map(|j| !(zero(i, j) && zero(j, i))).collect())
        .collect()
}

/// The structural nonzeros of L (j < i) after the elimination from the last coordinate to the first:
/// Mbar's own lower pattern plus any fill-in.
pub(crate) fn factor_pattern(arena: &Arena, mbar: &Matrix) -> Vec<Vec<bool>> {
    let mut p = lower_pattern(arena, mbar);
    for k in (0..p.len()).rev() {
        let anc: Vec<usize> = (0..k).filter(|&j| p[k][j]).collect();
        for (a, &i) in anc.iter().enumerate() {
            for &j in &anc[..=a] {
                p[i][j] = true;
            }
        }
    }
    p
}

/// `m[(i, j)]` for a matrix argument `m`.
fn at(m: &Ident, i: usize, j: usize) -> TokenStream {
    let (i, j) = (Literal::usize_unsuffixed(i), Literal::usize_unsuffixed(j));
    quote!(#m[(#i, #j)])
}

/// The emitted factorisation, solve, input maps, forward and inverse dynamics of `d`.
pub(super) fn functions(d: &Derived) -> TokenStream {
    let nv = d.nu.len();
    let nu = d.bbar.cols;
    let lower = lower_pattern(&d.arena, &d.mbar);
    let pattern = factor_pattern(&d.arena, &d.mbar);
    let factor = factor_fn(&lower, nv);
    let solve = solve_fn(&pattern, nv);
    let maps = input_maps(&d.arena, &d.bbar);
    let inverse = inverse_fn(&d.arena, &d.bbar, &lower);
    let count: usize = pattern
        .iter()
        .enumerate()
        .map(|(i, r)| r[..i].iter().filter(|x| **x).count())
        .sum();
    let count = Literal::usize_unsuffixed(count);
    let (nv_l, nu_l) = (Literal::usize_unsuffixed(nv), Literal::usize_unsuffixed(nu));
    quote! {
        /// Structural nonzeros of L below the diagonal in Mbar = L^T D L ([`factor_reduced_mass`]),
        /// out of NV (NV - 1) / 2.
        pub const MASS_FACTOR_NONZEROS: usize = #count;

        #factor
        #solve
        #maps
        #inverse

        /// Forward dynamics: nudot (NV) solving Mbar(q) nudot = Bbar(q) tau - (Cbar(q, nu) nu + Gbar(q))
        /// with the sparse factorisation Mbar = L^T D L; `None` when Mbar is not positive definite or
        /// the result is not finite.
        pub fn reduced_forward_dynamics<T: nalgebra::RealField + Copy>(
            p: &Params<T>,
            k: &Coefficients<T>,
            q: &nalgebra::SVector<T, NQ>,
            nu: &nalgebra::SVector<T, #nv_l>,
            tau: &nalgebra::SVector<T, #nu_l>,
        ) -> Option<nalgebra::SVector<T, #nv_l>> {
            let crate::ForwardTerms { mbar, bias, bbar, .. } = reduced_forward_terms(p, k, q, nu);
            let f = factor_reduced_mass(&mbar)?;
            let x = solve_reduced_mass(&f, &(reduced_input_map(&bbar, tau) - bias));
            x.iter().all(|v| v.is_finite()).then_some(x)
        }
    }
}

/// `factor_reduced_mass(m)`: Featherstone's L^T D L on the structural pattern `lower` of Mbar.
fn factor_fn(lower: &[Vec<bool>], n: usize) -> TokenStream {
    let m = format_ident!("m");
    // The current value of every lower entry that can be nonzero: an expression (a read of `m` or a
    // local).
    let mut cur: Vec<Vec<Option<TokenStream>>> = (0..n)
        .map(|i| (0..=i).map(|j| lower[i][j].then(|| at(&m, i, j))).collect())
        .collect();
    let mut body = Vec::new();
    let mut version = 0usize;
    let mut l_sets = Vec::new();
    let mut d_idents = Vec::new();
    for k in (0..n).rev() {
        let dk = format_ident!("d{}", k);
        let rk = format_ident!("r{}", k);
        let hkk = cur[k][k].clone().unwrap_or_else(|| quote!(T::zero()));
        body.push(quote!(let #dk = #hkk;));
        d_idents.push(dk.clone());
        let anc: Vec<usize> = (0..k).rev().filter(|&j| cur[k][j].is_some()).collect();
        if anc.is_empty() {
            continue;
        }
        body.push(quote!(let #rk = T::one() / #dk;));
        // Row k of Mbar before scaling: the Schur updates below read the unscaled H_kj.
        let row: Vec<(usize, TokenStream)> = anc
            .iter()
            .map(|&j| (j, cur[k][j].clone().unwrap_or_default()))
            .collect();
        for &(i, ref hki) in &row {
            let a = format_ident!("l{}_{}", k, i);
            body.push(quote!(let #a = #hki * #rk;));
            for &(j, ref hkj) in row.iter().filter(|(j, _)| *j <= i) {
                version += 1;
                let h = format_ident!("h{}_{}_{}", i, j, version);
                let new = match &cur[i][j] {
                    Some(old) => quote!(#old - #a * #hkj),
                    None => quote!(-(#a * #hkj)),
                };
                body.push(quote!(let #h = #new;));
                cur[i][j] = Some(quote!(#h));
            }
            let (kl, il) = (Literal::usize_unsuffixed(k), Literal::usize_unsuffixed(i));
            l_sets.push(quote!(l[(#kl, #il)] = #a;));
        }
    }
    d_idents.reverse();
    let nl = Literal::usize_unsuffixed(n);
    quote! {
        /// Mbar = L^T D L (NV x NV, L unit lower triangular, D diagonal) of `m`, a matrix with the
        /// structural zeros of this model's Mbar(q) ([`reduced_mass_matrix`]): Featherstone's sparse
        /// factorisation, eliminating from the last coordinate to the first, straight-line code over
        /// the entries that can be nonzero (the rest of L stays exactly zero). No pivoting; `None`
        /// when a pivot D_k is not positive and finite (`m` not positive definite).
        #[allow(clippy::too_many_lines, clippy::similar_names, clippy::many_single_char_names)]
        pub fn factor_reduced_mass<T: nalgebra::RealField + Copy>(
            m: &nalgebra::SMatrix<T, #nl, #nl>,
        ) -> Option<crate::MassFactor<T, #nl>> {
            #(#body)*
            // Each pivot positive and finite, tested without branches as d > 0 and d * 0 == 0 (an
            // infinity or a NaN times zero is NaN): the verdict of `is_finite`, which through the
            // generic `RealField` compiled to some 26 integer instructions per pivot.
            if !(#((#d_idents > T::zero()) & (#d_idents * T::zero() == T::zero()))&*) {
                return None;
            }
            let d = nalgebra::SVector::<T, #nl>::from([#(#d_idents),*]);
            let mut l = nalgebra::SMatrix::<T, #nl, #nl>::identity();
            #(#l_sets)*
            Some(crate::MassFactor { l, d })
        }
    }
}

/// `solve_reduced_mass(f, b)`: x = Mbar^-1 b from the factor, over the pattern of L.
fn solve_fn(pattern: &[Vec<bool>], n: usize) -> TokenStream {
    let mut cur: Vec<TokenStream> = (0..n)
        .map(|i| {
            let i = Literal::usize_unsuffixed(i);
            quote!(b[#i])
        })
        .collect();
    let mut body = Vec::new();
    let mut version = 0usize;
    let mut fresh = |body: &mut Vec<TokenStream>, e: TokenStream| {
        version += 1;
        let x = format_ident!("x{}", version);
        body.push(quote!(let #x = #e;));
        quote!(#x)
    };
    // L^T z = b: from the last row up, each z_k spreads to its ancestors.
    for k in (0..n).rev() {
        for i in (0..k).filter(|&i| pattern[k][i]) {
            let (kl, il) = (Literal::usize_unsuffixed(k), Literal::usize_unsuffixed(i));
            let (xi, xk) = (&cur[i], &cur[k]);
            let e = quote!(#xi - f.l[(#kl, #il)] * #xk);
            cur[i] = fresh(&mut body, e);
        }
    }
    // D y = z.
    for (k, c) in cur.iter_mut().enumerate() {
        let kl = Literal::usize_unsuffixed(k);
        let e = quote!(#c / f.d[#kl]);
        *c = fresh(&mut body, e);
    }
    // L x = y: from the first row down, each x_k gathers from its ancestors.
    for k in 0..n {
        for i in (0..k).filter(|&i| pattern[k][i]) {
            let (kl, il) = (Literal::usize_unsuffixed(k), Literal::usize_unsuffixed(i));
            let (xi, xk) = (&cur[i], &cur[k]);
            let e = quote!(#xk - f.l[(#kl, #il)] * #xi);
            cur[k] = fresh(&mut body, e);
        }
    }
    let nl = Literal::usize_unsuffixed(n);
    quote! {
        /// x (NV) with Mbar x = b, from the factor Mbar = L^T D L of [`factor_reduced_mass`]:
        /// L^T z = b, D y = z, L x = y, reading only the structural nonzeros of L.
        #[allow(clippy::too_many_lines, clippy::similar_names, clippy::many_single_char_names)]
        pub fn solve_reduced_mass<T: nalgebra::RealField + Copy>(
            f: &crate::MassFactor<T, #nl>,
            b: &nalgebra::SVector<T, #nl>,
        ) -> nalgebra::SVector<T, #nl> {
            #(#body)*
            nalgebra::SVector::<T, #nl>::from([#(#cur),*])
        }
    }
}

/// The structural nonzeros (i, j) of Bbar, row by row.
fn nonzeros(arena: &Arena, m: &Matrix) -> Vec<(usize, usize)> {
    (0..m.rows)
        .flat_map(|i| (0..m.cols).map(move |j| (i, j)))
        .filter(|&(i, j)| arena.as_num(m.get(i, j)) != Some(0.0))
        .collect()
}

/// A sum of products over `terms`, or zero.
fn sum(terms: Vec<TokenStream>) -> TokenStream {
    if terms.is_empty() {
        quote!(T::zero())
    } else {
        quote!(#(#terms)+*)
    }
}

/// `reduced_input_map(bbar, tau) = Bbar tau` and `reduced_input_map_transpose(bbar, nu) = Bbar^T nu`
/// over the structural nonzeros of Bbar.
fn input_maps(arena: &Arena, bbar: &Matrix) -> TokenStream {
    let (nv, nu) = (bbar.rows, bbar.cols);
    let nz = nonzeros(arena, bbar);
    let b = format_ident!("bbar");
    let rows: Vec<TokenStream> = (0..nv)
        .map(|i| {
            sum(nz
                .iter()
                .filter(|(r, _)| *r == i)
                .map(|&(r, c)| {
                    let e = at(&b, r, c);
                    let c = Literal::usize_unsuffixed(c);
                    quote!(#e * x[#c])
                })
                .collect())
        })
        .collect();
    let cols: Vec<TokenStream> = (0..nu)
        .map(|j| {
            sum(nz
                .iter()
                .filter(|(_, c)| *c == j)
                .map(|&(r, c)| {
                    let e = at(&b, r, c);
                    let r = Literal::usize_unsuffixed(r);
                    quote!(#e * x[#r])
                })
                .collect())
        })
        .collect();
    let (nvl, nul) = (Literal::usize_unsuffixed(nv), Literal::usize_unsuffixed(nu));
    quote! {
        /// Bbar x (NV) for a matrix `bbar` with the structural zeros of this model's Bbar(q)
        /// ([`reduced_input_matrix`]): only the entries that can be nonzero are read.
        pub fn reduced_input_map<T: nalgebra::RealField + Copy>(
            bbar: &nalgebra::SMatrix<T, #nvl, #nul>,
            x: &nalgebra::SVector<T, #nul>,
        ) -> nalgebra::SVector<T, #nvl> {
            nalgebra::SVector::<T, #nvl>::from([#(#rows),*])
        }

        /// Bbar^T x (NU), as [`reduced_input_map`]: with x = nu, the input-joint rates.
        pub fn reduced_input_map_transpose<T: nalgebra::RealField + Copy>(
            bbar: &nalgebra::SMatrix<T, #nvl, #nul>,
            x: &nalgebra::SVector<T, #nvl>,
        ) -> nalgebra::SVector<T, #nul> {
            nalgebra::SVector::<T, #nul>::from([#(#cols),*])
        }
    }
}

/// Whether Bbar is structurally blockdiag(Bbar_v, D_r): a 2 x 2 wheel block and a diagonal arm block,
/// the form the controller's torque mapping assumes (its arm block is the identity).
fn block_diagonal(arena: &Arena, bbar: &Matrix) -> bool {
    bbar.rows == bbar.cols
        && bbar.rows >= 2
        && nonzeros(arena, bbar)
            .iter()
            .all(|&(i, j)| (i < 2 && j < 2) || i == j)
}

/// `inverse_dynamics(p, k, q, nu, nudot)`: tau = Bbar^+ (Mbar nudot + Cbar nu + Gbar).
fn inverse_fn(arena: &Arena, bbar: &Matrix, lower: &[Vec<bool>]) -> TokenStream {
    let (nv, nu) = (bbar.rows, bbar.cols);
    let m = format_ident!("mbar");
    // taubar = Mbar nudot + h over the structural nonzeros of Mbar (symmetric: the lower pattern).
    let taubar: Vec<TokenStream> = (0..nv)
        .map(|i| {
            let terms: Vec<TokenStream> = (0..nv)
                .filter(|&j| if j <= i { lower[i][j] } else { lower[j][i] })
                .map(|j| {
                    let e = at(&m, i, j);
                    let j = Literal::usize_unsuffixed(j);
                    quote!(#e * nudot[#j])
                })
                .collect();
            let il = Literal::usize_unsuffixed(i);
            let s = sum(terms);
            quote!(#s + bias[#il])
        })
        .collect();
    let (nvl, nul) = (Literal::usize_unsuffixed(nv), Literal::usize_unsuffixed(nu));
    let (how, solve) = if block_diagonal(arena, bbar) {
        let b = format_ident!("bbar");
        let (b00, b01, b10, b11) = (at(&b, 0, 0), at(&b, 0, 1), at(&b, 1, 0), at(&b, 1, 1));
        let arm = (2..nu).map(|i| {
            let e = at(&b, i, i);
            let i = Literal::usize_unsuffixed(i);
            quote!(t[#i] / #e)
        });
        (
            "Bbar is structurally blockdiag(Bbar_v, D) here (a 2 x 2 wheel block, a diagonal arm block),\n so Bbar^+ = Bbar^-1: the wheel block is solved by Cramer's rule, the arm entries divided by D.",
            quote! {
                let det = #b00 * #b11 - #b01 * #b10;
                let tau = nalgebra::SVector::<T, #nul>::from([
                    (#b11 * t[0] - #b01 * t[1]) / det,
                    (#b00 * t[1] - #b10 * t[0]) / det,
                    #(#arm),*
                ]);
            },
        )
    } else {
        (
            "Bbar is not block diagonal here: tau solves the normal equations Bbar^T Bbar tau = Bbar^T taubar\n (Cholesky), the least-squares solution when Bbar has full column rank.",
            quote! {
                let tau = (bbar.transpose() * bbar).cholesky()?.solve(&(bbar.transpose() * t));
            },
        )
    };
    let doc = format!(
        " Inverse dynamics: the joint torques tau (NU) of reduced torque taubar = Mbar(q) nudot +\n Cbar(q, nu) nu + Gbar(q), tau = Bbar^+ taubar (the least-squares solution of Bbar tau = taubar,\n exact when Bbar has full column rank), the convention of the controller's computed-torque path.\n {how}\n `None` when Bbar is singular or the result is not finite."
    );
    let doc_lines = doc.lines().map(|l| quote!(#[doc = #l]));
    quote! {
        #(#doc_lines)*
        pub fn inverse_dynamics<T: nalgebra::RealField + Copy>(
            p: &Params<T>,
            k: &Coefficients<T>,
            q: &nalgebra::SVector<T, NQ>,
            nu: &nalgebra::SVector<T, #nvl>,
            nudot: &nalgebra::SVector<T, #nvl>,
        ) -> Option<nalgebra::SVector<T, #nul>> {
            let crate::ForwardTerms { mbar, bias, bbar, .. } = reduced_forward_terms(p, k, q, nu);
            let t = nalgebra::SVector::<T, #nvl>::from([#(#taubar),*]);
            #solve
            tau.iter().all(|v| v.is_finite()).then_some(tau)
        }
    }
}

/// The `Dynamics` methods that forward to the functions above.
pub(super) fn impl_methods() -> TokenStream {
    quote! {
        fn factor_reduced_mass(&self, mbar: &SMatrix<T, NV, NV>) -> Option<crate::MassFactor<T, NV>> {
            factor_reduced_mass(mbar)
        }
        fn solve_reduced_mass(&self, f: &crate::MassFactor<T, NV>, b: &SVector<T, NV>) -> SVector<T, NV> {
            solve_reduced_mass(f, b)
        }
        fn reduced_input_map(&self, bbar: &SMatrix<T, NV, NU>, tau: &SVector<T, NU>) -> SVector<T, NV> {
            reduced_input_map(bbar, tau)
        }
        fn reduced_input_map_transpose(&self, bbar: &SMatrix<T, NV, NU>, nu: &SVector<T, NV>) -> SVector<T, NU> {
            reduced_input_map_transpose(bbar, nu)
        }
        fn reduced_forward_dynamics(
            &self,
            q: &SVector<T, NQ>,
            nu: &SVector<T, NV>,
            tau: &SVector<T, NU>,
        ) -> Option<SVector<T, NV>> {
            reduced_forward_dynamics(&self.params, &self.k, q, nu, tau)
        }
        fn inverse_dynamics(
            &self,
            q: &SVector<T, NQ>,
            nu: &SVector<T, NV>,
            nudot: &SVector<T, NV>,
        ) -> Option<SVector<T, NU>> {
            inverse_dynamics(&self.params, &self.k, q, nu, nudot)
        }
    }
}
