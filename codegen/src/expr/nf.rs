//! Trig-polynomial normal form: exact zero tests for dynamics expressions.
//!
//! An expression is expanded into a sparse polynomial whose variables are
//! symbols (integer exponents, negative allowed: Laurent monomials such as `1/r`)
//! and, for every angle `a`, the pair `cos a`, `sin a`. Every monomial carries
//! `sin a` to the power 0 or 1: `sin^2 a` is rewritten `1 - cos^2 a` whenever a
//! product creates it. That is the canonical form of the quotient ring by
//! `sin^2 + cos^2 = 1`, so two expressions are equal as functions exactly when
//! their normal forms are equal.
//!
//! Angles: the argument of sin/cos must be an integer-linear combination of
//! symbols plus a constant, which expands by the addition and multiple-angle
//! formulas. A constant that is an exact f64 multiple `k pi/2` uses its exact
//! sin/cos (0 or ±1); another constant `c`, or a non-integer multiple `c x`, is
//! treated as an angle of its own whose sin and cos are variables tied only by
//! `sin^2 + cos^2 = 1`, which is sound (never claims a false zero) but can miss
//! identities between such angles.
//!
//! Coefficients and their guarantee: every f64 is an exact dyadic rational, and
//! the normal form only adds and multiplies constants, so coefficients are kept
//! as exact dyadics (`BigInt * 2^e`) and no rounding happens inside the normal
//! form. The arena's constants themselves may carry rounding from constant
//! folding (e.g. `0.1 * 0.2` folded in two different orders differ by an ulp),
//! so each coefficient also tracks its *scale*, the sum of the magnitudes of all
//! the products that were added into it. [`is_zero`] accepts a coefficient when
//! it is exactly zero or when `|c| <= CANCEL_REL_TOL * scale`: a cancellation
//! down to rounding level of its own terms. An identity whose constants are
//! exact (symbolic parameters, integer or dyadic constants) therefore cancels to
//! an exact 0; a genuinely small term (`1e-20 x`) is not cancellation and is
//! reported nonzero. [`is_zero_exact`] omits the tolerance.
//!
//! Bounds: the number of terms of every intermediate polynomial is checked while
//! it is expanded; past [`NfLimits::max_terms`] the result is
//! [`NfError::TooLarge`] and callers fall back to numeric checks.

use super::arena::{Arena, Id, Node};
use super::dyadic::Dyadic;
use rustc_hash::FxHashMap;

/// Relative size below which a coefficient counts as cancelled rounding (see the module docs).
pub const CANCEL_REL_TOL: f64 = 1e-12;

/// Bounds of a normal-form computation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NfLimits {
    /// Largest number of terms any intermediate polynomial may have.
    pub max_terms: usize,
}

impl Default for NfLimits {
    fn default() -> Self {
        NfLimits { max_terms: 20_000 }
    }
}

/// Why a normal form could not be computed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum NfError {
    /// An intermediate polynomial exceeded the term limit.
    #[error("normal form exceeds {limit} terms")]
    TooLarge {
        /// The limit that was exceeded.
        limit: usize,
    },
    /// The expression is not a trig polynomial.
    #[error("not a trig polynomial: {what}")]
    Unsupported {
        /// The offending construct.
        what: String,
    },
}

/// A coefficient: the exact value and the scale of the terms summed into it.
#[derive(Clone, Debug)]
struct Coef {
    exact: Dyadic,
    scale: f64,
}

impl Coef {
    fn of(v: f64) -> Coef {
        Coef {
            exact: Dyadic::from_f64(v),
            scale: v.abs(),
        }
    }
    fn mul(&self, o: &Coef, negate: bool) -> Coef {
        let mut exact = self.exact.mul(&o.exact);
        if negate {
            exact = exact.neg();
        }
        Coef {
            exact,
            scale: self.scale * o.scale,
        }
    }
    fn add_assign(&mut self, o: &Coef) {
        self.exact = self.exact.add(&o.exact);
        self.scale += o.scale;
    }
}

/// A monomial: (variable, exponent) sorted by variable; `sin` exponents are 1.
type Mono = Box<[(u32, i32)]>;
/// A sparse polynomial.
type Poly = FxHashMap<Mono, Coef>;

#[derive(Clone, Copy, Debug)]
enum Var {
    Sym,
    Cos,
    Sin { cos: u32 },
}

/// The normal-form builder: variable table and limits.
struct Nf<'a> {
    arena: &'a Arena,
    limits: NfLimits,
    vars: Vec<Var>,
    /// What each variable index stands for.
    ids: Vec<NfVar>,
    var_of: FxHashMap<(u8, Id), u32>,
    angle_memo: FxHashMap<(Id, i64), (Poly, Poly)>,
}

fn constant(v: f64) -> Poly {
    let mut p = Poly::default();
    if v != 0.0 {
        p.insert(Box::new([]), Coef::of(v));
    }
    p
}

fn neg(p: &Poly) -> Poly {
    p.iter()
        .map(|(m, c)| {
            (
                m.clone(),
                Coef {
                    exact: c.exact.clone().neg(),
                    scale: c.scale,
                },
            )
        })
        .collect()
}

fn add_into(acc: &mut Poly, p: &Poly) {
    for (m, c) in p {
        match acc.get_mut(m) {
            Some(a) => a.add_assign(c),
            None => {
                acc.insert(m.clone(), c.clone());
            }
        }
    }
}

fn unsupported(what: impl Into<String>) -> NfError {
    NfError::Unsupported { what: what.into() }
}

impl Nf<'_> {
    fn var(&mut self, kind: u8, id: Id) -> u32 {
        if let Some(&v) = self.var_of.get(&(kind, id)) {
            return v;
        }
        // An angle gets its cos and sin variables together so sin knows its partner.
        let v = if kind == 0 {
            self.vars.push(Var::Sym);
            self.ids.push(NfVar::Sym(id));
            self.vars.len() as u32 - 1
        } else {
            let c = self.vars.len() as u32;
            self.vars.push(Var::Cos);
            self.vars.push(Var::Sin { cos: c });
            self.ids.push(NfVar::Cos(id));
            self.ids.push(NfVar::Sin(id));
            self.var_of.insert((1, id), c);
            self.var_of.insert((2, id), c + 1);
            if kind == 1 { c } else { c + 1 }
        };
        self.var_of.insert((kind, id), v);
        v
    }

    fn mono(&mut self, var: u32, exp: i32) -> Poly {
        let mut p = Poly::default();
        p.insert(Box::new([(var, exp)]), Coef::of(1.0));
        p
    }

    fn check(&self, len: usize) -> Result<(), NfError> {
        if len > self.limits.max_terms {
            Err(NfError::TooLarge {
                limit: self.limits.max_terms,
            })
        } else {
            Ok(())
        }
    }

    /// Product of two monomials, reduced by sin^2 = 1 - cos^2: a list of (monomial, negated).
    fn mono_mul(&self, a: &[(u32, i32)], b: &[(u32, i32)], out: &mut Vec<(Vec<(u32, i32)>, bool)>) {
        let mut merged: Vec<(u32, i32)> = Vec::with_capacity(a.len() + b.len());
        let mut squares: Vec<u32> = Vec::new();
        let (mut i, mut j) = (0, 0);
        while i < a.len() || j < b.len() {
            let (v, e) = if j >= b.len() || (i < a.len() && a[i].0 < b[j].0) {
                i += 1;
                a[i - 1]
            } else if i >= a.len() || b[j].0 < a[i].0 {
                j += 1;
                b[j - 1]
            } else {
                i += 1;
                j += 1;
                (a[i - 1].0, a[i - 1].1 + b[j - 1].1)
            };
            match self.vars[v as usize] {
                Var::Sin { cos } if e == 2 => squares.push(cos),
                _ if e == 0 => {}
                _ => merged.push((v, e)),
            }
        }
        out.clear();
        out.push((merged, false));
        // Each sin^2 a splits every monomial m into m - m cos^2 a.
        for cos in squares {
            let n = out.len();
            for k in 0..n {
                let mut m = out[k].0.clone();
                match m.binary_search_by_key(&cos, |p| p.0) {
                    Ok(p) => m[p].1 += 2,
                    Err(p) => m.insert(p, (cos, 2)),
                }
                let negated = !out[k].1;
                out.push((m, negated));
            }
        }
    }

    fn mul(&self, a: &Poly, b: &Poly) -> Result<Poly, NfError> {
        let work = a.len().saturating_mul(b.len());
        if work > self.limits.max_terms.saturating_mul(64) {
            return Err(NfError::TooLarge {
                limit: self.limits.max_terms,
            });
        }
        let mut acc = Poly::default();
        let mut prods = Vec::new();
        for (ma, ca) in a {
            for (mb, cb) in b {
                self.mono_mul(ma, mb, &mut prods);
                for (m, negated) in prods.drain(..) {
                    let c = ca.mul(cb, negated);
                    match acc.get_mut(m.as_slice()) {
                        Some(x) => x.add_assign(&c),
                        None => {
                            acc.insert(m.into_boxed_slice(), c);
                        }
                    }
                }
            }
            self.check(acc.len())?;
        }
        acc.retain(|_, c| !c.exact.is_zero());
        Ok(acc)
    }

    fn sum(&self, a: &Poly, b: &Poly) -> Poly {
        let mut s = a.clone();
        add_into(&mut s, b);
        s
    }

    /// (cos, sin) of `k * base` by the multiple-angle recursion.
    fn multiple_angle(&mut self, base: Id, k: i64) -> Result<(Poly, Poly), NfError> {
        if let Some(cs) = self.angle_memo.get(&(base, k)) {
            return Ok(cs.clone());
        }
        let c = self.var(1, base);
        let s = self.var(2, base);
        let (c1, s1) = (self.mono(c, 1), self.mono(s, 1));
        let (mut cp, mut sp) = (constant(1.0), Poly::default());
        for _ in 0..k.unsigned_abs() {
            let cc = self.mul(&cp, &c1)?;
            let ss = self.mul(&sp, &s1)?;
            let cs = self.mul(&cp, &s1)?;
            let sc = self.mul(&sp, &c1)?;
            cp = self.sum(&cc, &neg(&ss));
            sp = self.sum(&cs, &sc);
            self.check(cp.len() + sp.len())?;
        }
        if k < 0 {
            sp = neg(&sp);
        }
        self.angle_memo.insert((base, k), (cp.clone(), sp.clone()));
        Ok((cp, sp))
    }

    /// One linear term `k * base` of an angle, from a node of the argument.
    fn linear_term(&self, t: Id) -> Result<(Id, i64), NfError> {
        match self.arena.node(t) {
            Node::Sym(_) => Ok((t, 1)),
            Node::Mul(_) => {
                let ops = self.arena.operands(t);
                match (ops.len(), self.arena.as_num(ops[0])) {
                    (2, Some(c)) if matches!(self.arena.node(ops[1]), Node::Sym(_)) => {
                        if c.fract() == 0.0 && c.abs() <= 64.0 {
                            Ok((ops[1], c as i64))
                        } else {
                            // A non-integer multiple is an angle of its own (sound, see module docs).
                            Ok((t, 1))
                        }
                    }
                    _ => Err(unsupported("sin/cos of a non-linear argument")),
                }
            }
            _ => Err(unsupported("sin/cos of a non-linear argument")),
        }
    }

    /// (cos, sin) of an angle node.
    fn angle(&mut self, arg: Id) -> Result<(Poly, Poly), NfError> {
        let mut terms: Vec<(Id, i64)> = Vec::new();
        let ops: Vec<Id> = match self.arena.node(arg) {
            Node::Add(_) => self.arena.operands(arg).to_vec(),
            _ => vec![arg],
        };
        let (mut cp, mut sp) = (constant(1.0), Poly::default());
        for t in ops {
            if let Some(c) = self.arena.as_num(t) {
                let exact = (-8i32..=8).find(|&k| {
                    (f64::from(k) * std::f64::consts::FRAC_PI_2).to_bits() == c.to_bits()
                });
                match exact {
                    Some(k) => {
                        // Rotate (cos, sin) by k quarter turns exactly.
                        for _ in 0..k.rem_euclid(4) {
                            let nc = neg(&sp);
                            sp = cp;
                            cp = nc;
                        }
                    }
                    None => terms.push((t, 1)),
                }
            } else {
                terms.push(self.linear_term(t)?);
            }
        }
        for (base, k) in terms {
            let (c2, s2) = self.multiple_angle(base, k)?;
            let cc = self.mul(&cp, &c2)?;
            let ss = self.mul(&sp, &s2)?;
            let sc = self.mul(&sp, &c2)?;
            let cs = self.mul(&cp, &s2)?;
            cp = self.sum(&cc, &neg(&ss));
            sp = self.sum(&sc, &cs);
            self.check(cp.len() + sp.len())?;
        }
        Ok((cp, sp))
    }

    /// The normal form of one node from its children's.
    fn node(&mut self, id: Id, child: &dyn Fn(Id) -> Poly) -> Result<Poly, NfError> {
        let a = self.arena;
        Ok(match a.node(id) {
            Node::Num(b) => {
                let v = f64::from_bits(b);
                if !v.is_finite() {
                    return Err(unsupported(format!("non-finite constant {v}")));
                }
                constant(v)
            }
            Node::Sym(_) => {
                let v = self.var(0, id);
                self.mono(v, 1)
            }
            Node::Add(_) => {
                let mut acc = Poly::default();
                for &k in a.operands(id) {
                    add_into(&mut acc, &child(k));
                    self.check(acc.len())?;
                }
                acc.retain(|_, c| !c.exact.is_zero());
                acc
            }
            Node::Mul(_) => {
                let mut acc = constant(1.0);
                for &k in a.operands(id) {
                    acc = self.mul(&acc, &child(k))?;
                }
                acc
            }
            Node::Pow(b, k) => {
                if matches!(a.node(b), Node::Sym(_)) {
                    let v = self.var(0, b);
                    self.mono(v, k)
                } else if k < 0 {
                    return Err(unsupported("negative power of a non-symbol"));
                } else {
                    let base = child(b);
                    let mut acc = constant(1.0);
                    for _ in 0..k {
                        acc = self.mul(&acc, &base)?;
                    }
                    acc
                }
            }
            Node::Sin(x) => self.angle(x)?.1,
            Node::Cos(x) => self.angle(x)?.0,
        })
    }
}

/// The normal forms of `roots`, computed bottom-up over their shared DAG.
fn normal_forms(arena: &Arena, roots: &[Id], limits: &NfLimits) -> Result<Vec<Poly>, NfError> {
    Ok(normal_forms_with_vars(arena, roots, limits)?.0)
}

/// [`normal_forms`] and what each variable index stands for.
fn normal_forms_with_vars(
    arena: &Arena,
    roots: &[Id],
    limits: &NfLimits,
) -> Result<(Vec<Poly>, Vec<NfVar>), NfError> {
    let order = arena.reachable(roots);
    let pos = |id: Id| order.binary_search(&id).expect("reachable");
    // Remaining reads of each node, so its polynomial is freed after its last parent.
    let mut remaining = vec![0u32; order.len()];
    for &id in &order {
        for &k in arena.operands(id) {
            remaining[pos(k)] += 1;
        }
    }
    for &r in roots {
        remaining[pos(r)] += 1;
    }
    let mut nf = Nf {
        arena,
        limits: *limits,
        vars: Vec::new(),
        ids: Vec::new(),
        var_of: FxHashMap::default(),
        angle_memo: FxHashMap::default(),
    };
    let mut polys: Vec<Option<Poly>> = vec![None; order.len()];
    for (i, &id) in order.iter().enumerate() {
        let p = {
            let polys_ref = &polys;
            let child = |k: Id| polys_ref[pos(k)].clone().expect("child before parent");
            nf.node(id, &child)?
        };
        for &k in arena.operands(id) {
            let j = pos(k);
            remaining[j] -= 1;
            if remaining[j] == 0 {
                polys[j] = None;
            }
        }
        polys[i] = Some(p);
    }
    let out = roots
        .iter()
        .map(|&r| polys[pos(r)].clone().expect("root computed"))
        .collect();
    Ok((out, nf.ids))
}

fn cancelled(p: &Poly, tol: f64) -> bool {
    p.values()
        .all(|c| c.exact.is_zero() || c.exact.approx().abs() <= tol * c.scale)
}

/// True when `e` is identically zero (up to cancellation at rounding level of its
/// own constants, `CANCEL_REL_TOL`; see the module docs).
pub fn is_zero(arena: &Arena, e: Id, limits: &NfLimits) -> Result<bool, NfError> {
    Ok(cancelled(
        &normal_forms(arena, &[e], limits)?[0],
        CANCEL_REL_TOL,
    ))
}

/// How an identically zero normal form cancelled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Zero {
    /// Every coefficient is exactly 0.
    Exact,
    /// Some coefficients cancel only to rounding level of their own terms (`CANCEL_REL_TOL`).
    ToRounding,
}

/// Whether `e` is identically zero in the sense of [`is_zero`], and how: `None` when it is not.
///
/// # Errors
/// As the normal form: too large, or not a trig polynomial.
pub fn zero_kind(arena: &Arena, e: Id, limits: &NfLimits) -> Result<Option<Zero>, NfError> {
    let p = &normal_forms(arena, &[e], limits)?[0];
    Ok(if cancelled(p, 0.0) {
        Some(Zero::Exact)
    } else if cancelled(p, CANCEL_REL_TOL) {
        Some(Zero::ToRounding)
    } else {
        None
    })
}

/// True when the normal form of `e` has only exactly-zero coefficients.
pub fn is_zero_exact(arena: &Arena, e: Id, limits: &NfLimits) -> Result<bool, NfError> {
    Ok(cancelled(&normal_forms(arena, &[e], limits)?[0], 0.0))
}

/// True when `a - b` is identically zero in the sense of [`is_zero`].
pub fn equal(arena: &Arena, a: Id, b: Id, limits: &NfLimits) -> Result<bool, NfError> {
    let ps = normal_forms(arena, &[a, b], limits)?;
    let diff = nf_sub(&ps[0], &ps[1]);
    Ok(cancelled(&diff, CANCEL_REL_TOL))
}

/// Number of terms of the normal form of `e` (a size diagnostic).
pub fn term_count(arena: &Arena, e: Id, limits: &NfLimits) -> Result<usize, NfError> {
    Ok(normal_forms(arena, &[e], limits)?[0].len())
}

fn nf_sub(a: &Poly, b: &Poly) -> Poly {
    let mut s = a.clone();
    add_into(&mut s, &neg(b));
    s
}

/// A variable of an exported normal form.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum NfVar {
    /// A symbol (its arena id).
    Sym(Id),
    /// `cos` of an angle: the symbol of a linear angle term, or the node of an angle of its own.
    Cos(Id),
    /// `sin` of the same.
    Sin(Id),
}

/// One term of an exported normal form: a coefficient times a product of variable powers
/// (sorted by variable, `Sin` powers 1).
#[derive(Clone, Debug, PartialEq)]
pub struct NfTerm {
    /// The monomial.
    pub vars: Vec<(NfVar, i32)>,
    /// Its coefficient, the exact value rounded once to the nearest f64.
    pub coef: f64,
}

/// The normal forms of `roots` as term lists, sorted by monomial, with the coefficients that
/// cancel to rounding level of their own terms (as in [`is_zero`]) dropped.
///
/// # Errors
/// As the normal form: too large, or not a trig polynomial.
pub fn polynomials(
    arena: &Arena,
    roots: &[Id],
    limits: &NfLimits,
) -> Result<Vec<Vec<NfTerm>>, NfError> {
    let (polys, table) = normal_forms_with_vars(arena, roots, limits)?;
    Ok(polys
        .iter()
        .map(|p| {
            let mut terms: Vec<NfTerm> = p
                .iter()
                .filter(|(_, c)| {
                    !c.exact.is_zero() && c.exact.approx().abs() > CANCEL_REL_TOL * c.scale
                })
                .map(|(m, c)| {
                    let mut vars: Vec<(NfVar, i32)> =
                        m.iter().map(|&(v, e)| (table[v as usize], e)).collect();
                    vars.sort_unstable();
                    NfTerm {
                        vars,
                        coef: c.exact.to_f64(),
                    }
                })
                .collect();
            terms.sort_by(|a, b| a.vars.cmp(&b.vars));
            terms
        })
        .collect())
}
