//! Simplification on construction: the canonicalising `add`, `mul`, `pow`, `sin`, `cos`.
//!
//! Rules: constants fold; 0 and 1 identities; nested sums and products flatten;
//! operands are sorted by id; like terms (same non-constant part) collect their
//! coefficients; like factors (same base) collect their integer exponents;
//! a power of a product distributes over its factors. Sums are never expanded,
//! so construction cost stays linear in the operand count.

use super::arena::{Arena, Id, Node};
use std::collections::BTreeMap;

impl Arena {
    /// Splits a term into (coefficient, rest) where rest carries no constant factor.
    /// A bare constant returns `(c, None)`.
    pub fn split_coefficient(&mut self, t: Id) -> (f64, Option<Id>) {
        match self.node(t) {
            Node::Num(b) => (f64::from_bits(b), None),
            Node::Mul(s) => {
                let kids = self.span(s);
                if let Some(c) = self.as_num(kids[0]) {
                    let rest: Vec<Id> = kids[1..].to_vec();
                    let r = if rest.len() == 1 { rest[0] } else { self.intern_node(Node::Mul(s), &rest) };
                    (c, Some(r))
                } else {
                    (1.0, Some(t))
                }
            }
            _ => (1.0, Some(t)),
        }
    }

    /// Canonical n-ary sum.
    pub fn add(&mut self, terms: &[Id]) -> Id {
        let mut constant = 0.0;
        // BTreeMap keyed by id keeps the result independent of hash order.
        let mut coeffs: BTreeMap<Id, f64> = BTreeMap::new();
        let mut stack: Vec<Id> = terms.to_vec();
        while let Some(t) = stack.pop() {
            if let Node::Add(s) = self.node(t) {
                stack.extend_from_slice(self.span(s));
                continue;
            }
            match self.split_coefficient(t) {
                (c, None) => constant += c,
                (c, Some(r)) => *coeffs.entry(r).or_insert(0.0) += c,
            }
        }
        let mut out: Vec<Id> = Vec::with_capacity(coeffs.len() + 1);
        for (r, c) in coeffs {
            if c == 0.0 {
                continue;
            }
            out.push(if c == 1.0 { r } else { self.scale(c, r) });
        }
        if constant != 0.0 {
            out.push(self.num(constant));
        }
        match out.len() {
            0 => self.num(0.0),
            1 => out[0],
            _ => {
                out.sort_unstable();
                self.intern_node(Node::Add(super::arena::Span { start: 0, len: 0 }), &out)
            }
        }
    }

    /// `c * r` where `r` carries no constant factor.
    fn scale(&mut self, c: f64, r: Id) -> Id {
        let cn = self.num(c);
        let mut kids: Vec<Id> = match self.node(r) {
            Node::Mul(s) => self.span(s).to_vec(),
            _ => vec![r],
        };
        kids.push(cn);
        kids.sort_unstable();
        self.intern_node(Node::Mul(super::arena::Span { start: 0, len: 0 }), &kids)
    }

    /// Canonical n-ary product.
    pub fn mul(&mut self, factors: &[Id]) -> Id {
        let mut coef = 1.0;
        let mut powers: BTreeMap<Id, i64> = BTreeMap::new();
        let mut stack: Vec<(Id, i64)> = factors.iter().map(|&f| (f, 1)).collect();
        while let Some((f, k)) = stack.pop() {
            match self.node(f) {
                Node::Num(b) => coef *= powi_exact(f64::from_bits(b), k),
                Node::Mul(s) => stack.extend(self.span(s).iter().map(|&g| (g, k))),
                Node::Pow(b, e) => *powers.entry(b).or_insert(0) += k * e as i64,
                _ => *powers.entry(f).or_insert(0) += k,
            }
        }
        if coef == 0.0 {
            return self.num(0.0);
        }
        let mut out: Vec<Id> = Vec::with_capacity(powers.len() + 1);
        for (b, e) in powers {
            if e == 0 {
                continue;
            }
            let e = i32::try_from(e).expect("exponent overflow");
            out.push(if e == 1 { b } else { self.intern_node(Node::Pow(b, e), &[]) });
        }
        if coef != 1.0 || out.is_empty() {
            let c = self.num(coef);
            out.push(c);
        }
        if out.len() == 1 {
            return out[0];
        }
        out.sort_unstable();
        self.intern_node(Node::Mul(super::arena::Span { start: 0, len: 0 }), &out)
    }

    /// Integer power; distributes over products and folds constants.
    pub fn pow(&mut self, base: Id, exp: i32) -> Id {
        match exp {
            0 => return self.num(1.0),
            1 => return base,
            _ => {}
        }
        match self.node(base) {
            Node::Num(b) => {
                let v = powi_exact(f64::from_bits(b), exp as i64);
                self.num(v)
            }
            Node::Pow(b, e) => {
                let e2 = (e as i64) * (exp as i64);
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
