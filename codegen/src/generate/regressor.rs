//! Emits the identification items of a model with symbolic parameters: the standard parameters
//! and their conversions, `regressor`, the base parameters, `base_regressor` and the
//! `Identification` impl.
//!
//! The regressor is derived by [`crate::derive::regressor`] and its base parameters found by
//! [`crate::derive::regressor_base`]; `regressor` is straight-line code from the engine's
//! `emit_fn` (common subexpressions shared across the columns) and `base_regressor` selects its
//! base columns (a second straight-line function of the base columns alone would add about two
//! thirds of the regressor's lines to a 7-DoF arm's module for a third of its operations).

use super::shared::{gen_error, trig_paths};
use crate::Error;
use crate::derive::Derived;
use crate::derive::regressor::{PREFIXES, Regressor, regressor};
use crate::derive::regressor_base::{BaseParameters, Coefficient, base_parameters};
use crate::expr::emit::{FnSpec, Output, emit_fn, f64_lit};
use crate::expr::{Arena, Id};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

/// The identification items and the structure they were built from.
#[derive(Debug)]
pub struct Emitted {
    /// The module items.
    pub tokens: TokenStream,
    /// The base-parameter structure.
    pub base: BaseParameters,
    /// The standard parameters' names.
    pub names: Vec<String>,
}

/// A coefficient as printed in an expression: shortest round-trip form, exponent when small.
fn coefficient_text(v: f64) -> String {
    let a = v.abs();
    if (1e-4..1e6).contains(&a) {
        format!("{a}")
    } else {
        format!("{a:e}")
    }
}

/// The name of base parameter `b` (leading standard parameter `names[b]`): `<prefix>r_<link>`
/// when other parameters are grouped into it, else the standard name.
fn base_name(names: &[String], b: usize, grouped: bool) -> String {
    if !grouped {
        return names[b].clone();
    }
    let pre = PREFIXES[b % 10];
    let link = &names[b][pre.len() + 1..];
    format!("{pre}r_{link}")
}

/// A power of r as a factor written before a name ("r ", "r^2 ") and a divisor after it (" / r").
fn radius_power(k: i32) -> (String, String) {
    match k {
        0 => (String::new(), String::new()),
        1 => ("r ".to_owned(), String::new()),
        -1 => (String::new(), " / r".to_owned()),
        k if k < 0 => (String::new(), format!(" / r^{}", -k)),
        k => (format!("r^{k} "), String::new()),
    }
}

/// The text of `c name` with its sign: "+ name", "- 2 name / r", "+ (0.5 + 2 / r) name".
fn term_text(c: &Coefficient, name: &str) -> String {
    if let [(k, v)] = c.terms[..] {
        let sign = if v < 0.0 { "- " } else { "+ " };
        let number = if v.abs() == 1.0 {
            String::new()
        } else {
            format!("{} ", coefficient_text(v))
        };
        let (before, after) = radius_power(k);
        return format!("{sign}{number}{before}{name}{after}");
    }
    let inner: String = c
        .terms
        .iter()
        .enumerate()
        .map(|(i, &(k, v))| {
            let sign = match (i, v < 0.0) {
                (0, true) => "-",
                (0, false) => "",
                (_, true) => " - ",
                (_, false) => " + ",
            };
            let (before, after) = radius_power(k);
            format!(
                "{sign}{}{}{after}",
                coefficient_text(v),
                before.trim_end().replace('r', " r")
            )
        })
        .collect();
    format!("+ ({inner}) {name}")
}

/// `names[b] + c1 names[j1] + ...` with unit coefficients left out.
fn expression(names: &[String], b: usize, group: &[(usize, Coefficient)]) -> String {
    let mut s = names[b].clone();
    for (j, c) in group {
        s.push(' ');
        s.push_str(&term_text(c, &names[*j]));
    }
    s
}

/// The tokens of coefficient `c` of type T, reading the wheel radius `p.r`.
fn coefficient_tokens(c: &Coefficient) -> TokenStream {
    let terms = c.terms.iter().map(|&(k, v)| {
        let lit = f64_lit(v);
        let number = quote!(nalgebra::convert::<f64, T>(#lit));
        match k {
            0 => number,
            -1 => quote!(#number / r),
            -2 => quote!(#number / (r * r)),
            1 => quote!(#number * r),
            2 => quote!(#number * r * r),
            k => {
                let k = Literal::i32_unsuffixed(k);
                quote!(#number * r.powi(#k))
            }
        }
    });
    quote!((#(#terms)+*))
}

/// The arguments' bindings: `q[i]`, `nu[i]`, `nudot[i]` and `p.<field>`.
fn bindings(d: &Derived, r: &Regressor) -> Vec<(Id, TokenStream)> {
    let mut b = Vec::new();
    for (name, syms) in [("q", &d.q), ("nu", &d.nu), ("nudot", &r.nudot)] {
        let ident = Ident::new(name, Span::call_site());
        for (i, &s) in syms.iter().enumerate() {
            let i = Literal::usize_unsuffixed(i);
            b.push((s, quote!(#ident[#i])));
        }
    }
    for p in &d.params {
        let f = Ident::new(&p.field, Span::call_site());
        b.push((p.symbol, quote!(p.#f)));
    }
    b
}

/// One of the two regressor functions: columns `cols` of Y.
fn emit_regressor(
    arena: &Arena,
    d: &Derived,
    r: &Regressor,
    name: &str,
    cols: &[usize],
    doc: &str,
) -> Result<TokenStream, Error> {
    let nv = r.y.rows;
    let mut data = Vec::with_capacity(nv * cols.len());
    for i in 0..nv {
        for &j in cols {
            data.push(r.y.get(i, j));
        }
    }
    let [sin_cos, sin_cos_batch] = trig_paths();
    let spec = FnSpec {
        name: name.to_owned(),
        doc: doc
            .lines()
            .map(|l| format!(" {l}"))
            .collect::<Vec<_>>()
            .join("\n"),
        args: quote!(p: &Params<T>, q: &nalgebra::SVector<T, NQ>, nu: &nalgebra::SVector<T, NV>, nudot: &nalgebra::SVector<T, NV>),
        bindings: bindings(d, r),
        outputs: vec![Output {
            name: name.to_owned(),
            rows: nv,
            cols: cols.len(),
            data,
        }],
        sin_cos: Some(sin_cos),
        sin_cos_batch: Some(sin_cos_batch),
        prelude: Vec::new(),
        prelude_ops: Default::default(),
        ret_struct: None,
    };
    let (tokens, _) = emit_fn(arena, &spec)?;
    Ok(tokens)
}

/// The identification items of `d` (symbolic parameters only; see the module documentation).
///
/// # Errors
/// The regressor's derivation or base-parameter errors, or an emission error.
pub fn items(d: &Derived) -> Result<Emitted, Error> {
    let mut arena = d.arena.clone();
    let r = regressor(&mut arena, d)?;
    let base = base_parameters(&arena, d, &r)?;
    let names = &r.names;
    let nth = names.len();
    let nb = base.base.len();
    let nth_lit = Literal::usize_unsuffixed(nth);
    let nb_lit = Literal::usize_unsuffixed(nb);
    // Standard parameters from Params, and back, link by link.
    let mut from_params = Vec::new();
    let mut to_params = Vec::new();
    for (l, link) in d.robot.links.iter().enumerate() {
        let s = crate::derive::params::sanitize(&link.name);
        let field_of = |name: String| {
            if d.params.iter().any(|p| p.field == name) {
                Ok(Ident::new(&name, Span::call_site()))
            } else {
                Err(gen_error(
                    d,
                    "standard parameters",
                    format!("no parameter '{name}'"),
                ))
            }
        };
        let (m, cx, cy, cz) = (
            field_of(format!("m_{s}"))?,
            field_of(format!("cx_{s}"))?,
            field_of(format!("cy_{s}"))?,
            field_of(format!("cz_{s}"))?,
        );
        let ic: Vec<Ident> = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]
            .iter()
            .map(|pre| field_of(format!("{pre}_{s}")))
            .collect::<Result<_, _>>()?;
        from_params.push(quote! {
            crate::standard_of_body(p.#m, [p.#cx, p.#cy, p.#cz], [#(p.#ic),*])
        });
        let at = Literal::usize_unsuffixed(10 * l);
        to_params.push(quote! {
            let (m, c, ic) = crate::body_of_standard(theta, #at);
            p.#m = m;
            [p.#cx, p.#cy, p.#cz] = c;
            [#(p.#ic),*] = ic;
        });
    }
    // base_parameters: beta_k = theta_b + sum of grouped coefficients.
    let mut beta = Vec::new();
    let mut base_names = Vec::new();
    let mut expressions = Vec::new();
    for (k, (&b, group)) in base.base.iter().zip(&base.groups).enumerate() {
        base_names.push(base_name(names, b, !group.is_empty()));
        expressions.push(expression(names, b, group));
        let bl = Literal::usize_unsuffixed(b);
        let kl = Literal::usize_unsuffixed(k);
        let terms = group.iter().map(|(j, c)| {
            let jl = Literal::usize_unsuffixed(*j);
            match c.terms[..] {
                [(0, 1.0)] => quote!(+ theta[#jl]),
                [(0, -1.0)] => quote!(- theta[#jl]),
                _ => {
                    let ct = coefficient_tokens(c);
                    quote!(+ #ct * theta[#jl])
                }
            }
        });
        beta.push(quote!(beta[#kl] = theta[#bl] #(#terms)*;));
    }
    let base_cols: Vec<Literal> = base
        .base
        .iter()
        .map(|&b| Literal::usize_unsuffixed(b))
        .collect();
    let zero_names: Vec<&String> = base.zero.iter().map(|&j| &names[j]).collect();
    let dep_names: Vec<&String> = base.dependent.iter().map(|&j| &names[j]).collect();
    let (nz, nd) = (
        Literal::usize_unsuffixed(zero_names.len()),
        Literal::usize_unsuffixed(dep_names.len()),
    );
    let all: Vec<usize> = (0..nth).collect();
    let y_fn = emit_regressor(
        &arena,
        d,
        &r,
        "regressor",
        &all,
        "Y(q, nu, nudot), NV x NTH: Mbar(q) nudot + Cbar(q, nu) nu + Gbar(q) = Y theta with theta =\nstandard_parameters(p); reads only the kinematic parameters of `p` (the wheel radius).\nEvaluated at zero yaw like the other reduced functions (it ignores q[0..3]).",
    )?;
    let tokens = quote! {
        /// Number of standard inertial parameters: ten per lumped link.
        pub const NTH: usize = #nth_lit;
        /// The standard parameters, per link in the order m, mx, my, mz, xx, xy, xz, yy, yz, zz: mass
        /// (kg), first moments m c (kg m, link axes) and the inertia about the link frame's origin
        /// I_o = I_c + m (c^T c 1 - c c^T) (kg m^2, link axes).
        pub const STANDARD_PARAMETERS: [&str; NTH] = [#(#names),*];
        /// Number of base parameters (the rank of the regressor).
        pub const NB: usize = #nb_lit;
        /// The base parameters: `<name>r_<link>` when other standard parameters are grouped into it.
        pub const BASE_PARAMETERS: [&str; NB] = [#(#base_names),*];
        /// Each base parameter as a linear combination of standard parameters; the coefficients are
        /// products of kinematic constants and powers of the wheel radius r (`p.r`).
        pub const BASE_PARAMETER_EXPRESSIONS: [&str; NB] = [#(#expressions),*];
        /// The standard parameter leading each base parameter (the columns of Y that Y_b keeps).
        pub const BASE_COLUMNS: [usize; NB] = [#(#base_cols),*];
        /// Standard parameters with a zero column in Y: they do not act on the reduced dynamics.
        pub const UNIDENTIFIABLE: [&str; #nz] = [#(#zero_names),*];
        /// Standard parameters whose columns of Y are combinations of earlier ones: they act only
        /// through the base parameters they are grouped into.
        pub const REGROUPED: [&str; #nd] = [#(#dep_names),*];

        /// theta (NTH) of `p`: per link (m, m c, I_o) with I_o = I_c + m (c^T c 1 - c c^T).
        pub fn standard_parameters<T: RealField + Copy>(p: &Params<T>) -> SVector<T, NTH> {
            let links = [#(#from_params),*];
            let mut theta = SVector::<T, NTH>::zeros();
            for (k, x) in theta.iter_mut().enumerate() {
                *x = links[k / 10][k % 10];
            }
            theta
        }

        /// Writes theta (NTH) into the inertial fields of `p` (c = (m c) / m, I_c = I_o - m (c^T c 1 - c c^T));
        /// the kinematic parameters are left alone.
        pub fn params_from_standard<T: RealField + Copy>(theta: &SVector<T, NTH>, p: &mut Params<T>) {
            #({ #to_params })*
        }

        /// beta (NB) = P(r) theta: each base parameter as in BASE_PARAMETER_EXPRESSIONS, with the
        /// wheel radius r = p.r (the only field of `p` it reads).
        #[allow(clippy::excessive_precision, clippy::unreadable_literal, unused_variables)]
        pub fn base_parameters<T: RealField + Copy>(p: &Params<T>, theta: &SVector<T, NTH>) -> SVector<T, NB> {
            let r = p.r;
            let mut beta = SVector::<T, NB>::zeros();
            #(#beta)*
            beta
        }

        #y_fn

        /// Y_b(q, nu, nudot), NV x NB: the columns BASE_COLUMNS of Y, with Y_b base_parameters(theta) = Y theta.
        pub fn base_regressor<T: RealField + Copy>(
            p: &Params<T>,
            q: &SVector<T, NQ>,
            nu: &SVector<T, NV>,
            nudot: &SVector<T, NV>,
        ) -> SMatrix<T, NV, NB> {
            let y = regressor(p, q, nu, nudot);
            SMatrix::<T, NV, NB>::from_fn(|i, k| y[(i, BASE_COLUMNS[k])])
        }

        impl<T: RealField + Copy> crate::Identification<T, NQ, NV, NTH, NB> for Model<T> {
            const STANDARD_PARAMETERS: &'static [&'static str] = &STANDARD_PARAMETERS;
            const BASE_PARAMETERS: &'static [&'static str] = &BASE_PARAMETERS;
            const BASE_PARAMETER_EXPRESSIONS: &'static [&'static str] = &BASE_PARAMETER_EXPRESSIONS;
            const BASE_COLUMNS: &'static [usize] = &BASE_COLUMNS;
            const UNIDENTIFIABLE: &'static [&'static str] = &UNIDENTIFIABLE;
            const REGROUPED: &'static [&'static str] = &REGROUPED;
            fn standard_parameters(&self) -> SVector<T, NTH> {
                standard_parameters(&self.params)
            }
            fn with_standard_parameters(&self, theta: &SVector<T, NTH>) -> Self {
                let mut p = self.params;
                params_from_standard(theta, &mut p);
                Model::new(p)
            }
            fn regressor(&self, q: &SVector<T, NQ>, nu: &SVector<T, NV>, nudot: &SVector<T, NV>) -> SMatrix<T, NV, NTH> {
                regressor(&self.params, q, nu, nudot)
            }
            fn base_regressor(&self, q: &SVector<T, NQ>, nu: &SVector<T, NV>, nudot: &SVector<T, NV>) -> SMatrix<T, NV, NB> {
                base_regressor(&self.params, q, nu, nudot)
            }
            fn base_parameters(&self, theta: &SVector<T, NTH>) -> SVector<T, NB> {
                base_parameters(&self.params, theta)
            }
        }
    };
    Ok(Emitted {
        tokens,
        base,
        names: names.clone(),
    })
}
