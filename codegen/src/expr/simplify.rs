//! Simplification on construction: the canonicalising `add`, `mul`, `pow`, `sin`, `cos`.
//!
//! Rules: constants fold; 0 and 1 identities; nested sums and products flatten;
//! operands are sorted constant first, then by id; like terms (same non-constant
//! part) collect their coefficients (a sum that cancels to rounding level of its
//! parts is exactly 0, see `cancelled`); like factors (same base) collect their integer
//! exponents; a power of a product distributes over its factors. Sums are never
//! expanded, so construction cost stays linear (plus a sort) in the operand count.

use super::arena::{Arena, Id, Node, Span};

/// Placeholder span: `intern_node` replaces it with the real one.
const NO_SPAN: Span = Span { start: 0, len: 0 };

impl Arena {
    /// Splits a term into (coefficient, rest) where rest carries no constant factor.
    /// A bare constant returns `(c, None)`.
    pub fn split_coefficient(&mut self, t: Id) -> (f64, Option<Id>) {
        match self.node(t) {
            Node::Num(b) => (f64::from_bits(b), None),
            Node::Mul(s) => {
                let kids = self.span(s);
                // Canonical products hold their constant first, so one look suffices.
                if let Some(c) = self.as_num(kids[0]) {
                    let r = if kids.len() == 2 {
                        kids[1]
                    } else {
                        let rest: Vec<Id> = kids[1..].to_vec();
                        self.intern_node(Node::Mul(s), &rest)
                    };
                    (c, Some(r))
                } else {
                    (1.0, Some(t))
                }
            }
            _ => (1.0, Some(t)),
        }
    }

    /// Sorts operands into canonical order: the constant (if any) first, then by id.
    fn canonical_sort(&self, ops: &mut [Id]) {
        ops.sort_unstable_by_key(|&id| (!matches!(self.node(id), Node::Num(_)), id));
    }

    /// Canonical n-ary sum `t_1 + ... + t_n` (0 for no terms).
    pub fn add(&mut self, terms: &[Id]) -> Id {
        self.sum(terms, true)
    }

    /// The sum `t_1 + ... + t_n` with the operands that are sums kept whole instead of flattened
    /// into it: the value is that of [`Arena::add`], but a partial sum that several expressions
    /// share (a composite inertia, a propagated force) stays one node the emitter computes once.
    /// A later [`Arena::add`] over the result flattens it completely, so canonical forms built
    /// from it do not depend on the grouping.
    pub fn add_grouped(&mut self, terms: &[Id]) -> Id {
        self.sum(terms, false)
    }

    fn sum(&mut self, terms: &[Id], flatten: bool) -> Id {
        let (mut constant, mut constant_mag) = (0.0, 0.0);
        let mut parts: Vec<(Id, f64)> = Vec::with_capacity(terms.len());
        let mut stack: Vec<Id> = terms.iter().rev().copied().collect();
        while let Some(t) = stack.pop() {
            if let (true, Node::Add(s)) = (flatten, self.node(t)) {
                stack.extend(self.span(s).iter().rev());
                continue;
            }
            match self.split_coefficient(t) {
                (c, None) => {
                    constant += c;
                    constant_mag += c.abs();
                }
                (c, Some(r)) => parts.push((r, c)),
            }
        }
        // A stable sort keeps the summation order of like terms that of the input,
        // so the folded coefficient is a deterministic function of the call.
        parts.sort_by_key(|p| p.0);
        let mut out: Vec<Id> = Vec::with_capacity(parts.len() + 1);
        let mut i = 0;
        while i < parts.len() {
            let (r, mut c) = parts[i];
            let mut mag = c.abs();
            i += 1;
            while i < parts.len() && parts[i].0 == r {
                c += parts[i].1;
                mag += parts[i].1.abs();
                i += 1;
            }
            if !cancelled(c, mag) {
                out.push(self.mul_coef(c, r));
            }
        }
        if !cancelled(constant, constant_mag) {
            out.push(self.num(constant));
        }
        match out.len() {
            0 => self.num(0.0),
            1 => out[0],
            _ => {
                self.canonical_sort(&mut out);
                self.intern_node(Node::Add(NO_SPAN), &out)
            }
        }
    }

    /// `c * r` where `r` carries no constant factor.
    fn scale(&mut self, c: f64, r: Id) -> Id {
        if c == 0.0 {
            return self.num(0.0);
        }
        let cn = self.num(c);
        let mut kids: Vec<Id> = match self.node(r) {
            Node::Mul(s) => self.span(s).to_vec(),
            _ => vec![r],
        };
        kids.push(cn);
        self.canonical_sort(&mut kids);
        self.intern_node(Node::Mul(NO_SPAN), &kids)
    }

    /// Canonical n-ary product `f_1 * ... * f_n` (1 for no factors).
    pub fn mul(&mut self, factors: &[Id]) -> Id {
        let mut coef = 1.0;
        let mut powers: Vec<(Id, i64)> = Vec::with_capacity(factors.len());
        let mut stack: Vec<Id> = factors.iter().rev().copied().collect();
        while let Some(f) = stack.pop() {
            match self.node(f) {
                Node::Num(b) => coef *= f64::from_bits(b),
                Node::Mul(s) => stack.extend(self.span(s).iter().rev()),
                Node::Pow(b, e) => powers.push((b, i64::from(e))),
                _ => powers.push((f, 1)),
            }
        }
        if coef == 0.0 {
            return self.num(0.0);
        }
        powers.sort_by_key(|p| p.0);
        let mut out: Vec<Id> = Vec::with_capacity(powers.len() + 1);
        let mut i = 0;
        while i < powers.len() {
            let (b, mut e) = powers[i];
            i += 1;
            while i < powers.len() && powers[i].0 == b {
                e += powers[i].1;
                i += 1;
            }
            match e {
                0 => {}
                1 => out.push(b),
                _ => {
                    let e = i32::try_from(e).expect("exponent overflow");
                    out.push(self.intern_node(Node::Pow(b, e), &[]));
                }
            }
        }
        if coef != 1.0 || out.is_empty() {
            let c = self.num(coef);
            out.push(c);
        }
        if out.len() == 1 {
            return out[0];
        }
        self.canonical_sort(&mut out);
        self.intern_node(Node::Mul(NO_SPAN), &out)
    }

    /// Integer power `base^exp`; distributes over products and folds constants.
    pub fn pow(&mut self, base: Id, exp: i32) -> Id {
        match exp {
            0 => return self.num(1.0),
            1 => return base,
            _ => {}
        }
        match self.node(base) {
            Node::Num(b) => {
                let v = powi_exact(f64::from_bits(b), i64::from(exp));
                self.num(v)
            }
            Node::Pow(b, e) => {
                let e2 = i64::from(e) * i64::from(exp);
                self.pow(b, i32::try_from(e2).expect("exponent overflow"))
            }
            Node::Mul(s) => {
                let kids = self.span(s).to_vec();
                let powered: Vec<Id> = kids.into_iter().map(|k| self.pow(k, exp)).collect();
                self.mul(&powered)
            }
            _ => self.intern_node(Node::Pow(base, exp), &[]),
        }
    }

    /// `-a`.
    pub fn neg(&mut self, a: Id) -> Id {
        let m1 = self.num(-1.0);
        self.mul(&[m1, a])
    }

    /// `a - b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        let nb = self.neg(b);
        self.add(&[a, nb])
    }

    /// `a / b` as `a * b^-1`.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        let inv = self.pow(b, -1);
        self.mul(&[a, inv])
    }

    /// Sine; folds constants and uses sin(-x) = -sin(x) for a negative coefficient.
    pub fn sin(&mut self, a: Id) -> Id {
        if let Some(v) = self.as_num(a) {
            return self.num(v.sin());
        }
        let (c, r) = self.split_coefficient(a);
        if c < 0.0 {
            let pos = self.mul_coef(-c, r.expect("non-constant"));
            let s = self.intern_node(Node::Sin(pos), &[]);
            return self.neg(s);
        }
        self.intern_node(Node::Sin(a), &[])
    }

    /// Cosine; folds constants and uses cos(-x) = cos(x) for a negative coefficient.
    pub fn cos(&mut self, a: Id) -> Id {
        if let Some(v) = self.as_num(a) {
            return self.num(v.cos());
        }
        let (c, r) = self.split_coefficient(a);
        if c < 0.0 {
            let pos = self.mul_coef(-c, r.expect("non-constant"));
            return self.intern_node(Node::Cos(pos), &[]);
        }
        self.intern_node(Node::Cos(a), &[])
    }

    fn mul_coef(&mut self, c: f64, r: Id) -> Id {
        if c == 1.0 { r } else { self.scale(c, r) }
    }
}

/// True when a folded sum `c` of terms of total magnitude `mag` is zero up to the
/// rounding of the summation (a few ulps of `mag`).
///
/// Constants reach a sum by different folding orders (`(a b) c` against
/// `a (b c)`), so an exact cancellation can leave a residue of an ulp or so. That
/// residue is below the rounding error of evaluating the terms separately, so
/// snapping it to 0 loses nothing and keeps identities exact downstream.
fn cancelled(c: f64, mag: f64) -> bool {
    c == 0.0 || (mag.is_finite() && c.abs() <= 8.0 * f64::EPSILON * mag)
}

/// `x^k` by repeated squaring; exact whenever the true result is representable.
pub(crate) fn powi_exact(x: f64, k: i64) -> f64 {
    if k < 0 {
        return 1.0 / powi_exact(x, -k);
    }
    let (mut base, mut k, mut acc) = (x, k as u64, 1.0);
    while k > 0 {
        if k & 1 == 1 {
            acc *= base;
        }
        base *= base;
        k >>= 1;
    }
    acc
}
