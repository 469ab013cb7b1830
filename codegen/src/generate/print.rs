//! A readable infix printer for expressions, used by the model summary.
//!
//! The printer works bottom-up over the DAG in id order (children before
//! parents), so it never recurses and cannot overflow the stack. Shared
//! subexpressions are expanded in the text; a length cap keeps a large model
//! from producing megabytes of text, and the caller then prints a count instead.

use crate::expr::{Arena, Id, Node};
use std::collections::BTreeMap;

/// Binding strength of a printed expression, to decide where parentheses go.
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Prec {
    /// A sum or a leading minus sign: needs parentheses inside products and powers.
    Sum,
    /// A product or quotient: needs parentheses inside powers.
    Product,
    /// A symbol, number, function call or power: never needs parentheses.
    Atom,
}

/// Prints expressions of one arena, memoising the text of every node it visits.
#[derive(Debug)]
pub struct Printer<'a> {
    arena: &'a Arena,
    max_len: usize,
    memo: BTreeMap<Id, (String, Prec)>,
}

/// Formats a constant the way a reader expects: integers without a fraction,
/// other values in Rust's shortest round-trip form.
pub fn format_number(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v:?}")
    }
}

impl<'a> Printer<'a> {
    /// A printer that gives up on any expression whose text exceeds `max_len` bytes.
    pub fn new(arena: &'a Arena, max_len: usize) -> Self {
        Printer {
            arena,
            max_len,
            memo: BTreeMap::new(),
        }
    }

    /// The infix text of `e`, or `None` when it would exceed the length cap.
    pub fn print(&mut self, e: Id) -> Option<String> {
        // The not-yet-printed nodes below `e`, printed in id order (children first). A printed
        // node's operands were all printed before it, so this is exactly what is left to do.
        let mut todo = self.arena.reachable(&[e]);
        todo.retain(|id| !self.memo.contains_key(id));
        for id in todo {
            let text = self.render(id)?;
            if text.0.len() > self.max_len {
                return None;
            }
            self.memo.insert(id, text);
        }
        self.memo.get(&e).map(|(s, _)| s.clone())
    }

    /// Text of a node whose operands are all memoised already.
    fn render(&self, id: Id) -> Option<(String, Prec)> {
        let a = self.arena;
        Some(match a.node(id) {
            Node::Num(bits) => {
                let v = f64::from_bits(bits);
                let prec = if v < 0.0 { Prec::Sum } else { Prec::Atom };
                (format_number(v), prec)
            }
            Node::Sym(_) => (a.symbol_name(id)?.to_owned(), Prec::Atom),
            Node::Sin(x) => (format!("sin({})", self.text(x)), Prec::Atom),
            Node::Cos(x) => (format!("cos({})", self.text(x)), Prec::Atom),
            Node::Pow(b, e) if e > 0 => {
                (format!("{}^{e}", self.wrapped(b, Prec::Atom)), Prec::Atom)
            }
            Node::Pow(b, e) => {
                let den = self.power_text(b, -e);
                (format!("1/{den}"), Prec::Product)
            }
            Node::Mul(_) => {
                let (coef, factors) = self.coefficient(id);
                let body = self.product(coef.abs(), &factors);
                if coef < 0.0 {
                    (format!("-{body}"), Prec::Sum)
                } else {
                    (body, Prec::Product)
                }
            }
            Node::Add(_) => {
                let mut out = String::new();
                for (k, &t) in a.operands(id).iter().enumerate() {
                    let (coef, factors) = self.coefficient(t);
                    let body = self.product(coef.abs(), &factors);
                    match (k, coef < 0.0) {
                        (0, false) => out.push_str(&body),
                        (0, true) => {
                            out.push('-');
                            out.push_str(&body);
                        }
                        (_, false) => {
                            out.push_str(" + ");
                            out.push_str(&body);
                        }
                        (_, true) => {
                            out.push_str(" - ");
                            out.push_str(&body);
                        }
                    }
                }
                (out, Prec::Sum)
            }
        })
    }

    /// Splits a term into its numeric coefficient and its other factors.
    fn coefficient(&self, t: Id) -> (f64, Vec<Id>) {
        let a = self.arena;
        match a.node(t) {
            Node::Num(bits) => (f64::from_bits(bits), Vec::new()),
            Node::Mul(_) => {
                let kids = a.operands(t);
                match a.as_num(kids[0]) {
                    Some(c) => (c, kids[1..].to_vec()),
                    None => (1.0, kids.to_vec()),
                }
            }
            _ => (1.0, vec![t]),
        }
    }

    /// `c * f1 * f2 / (g1 * g2)` with positive `c`; factors with negative powers go below the line.
    fn product(&self, c: f64, factors: &[Id]) -> String {
        let mut num: Vec<String> = Vec::new();
        let mut den: Vec<String> = Vec::new();
        for &f in factors {
            match self.arena.node(f) {
                Node::Pow(b, e) if e < 0 => den.push(self.power_text(b, -e)),
                _ => num.push(self.wrapped(f, Prec::Product)),
            }
        }
        if c != 1.0 || num.is_empty() {
            num.insert(0, format_number(c));
        }
        let mut s = num.join("*");
        match den.len() {
            0 => {}
            1 => {
                s.push('/');
                s.push_str(&den[0]);
            }
            _ => {
                s.push_str("/(");
                s.push_str(&den.join("*"));
                s.push(')');
            }
        }
        s
    }

    /// `b^e` for a positive exponent (just `b` when `e` is 1).
    fn power_text(&self, b: Id, e: i32) -> String {
        let base = self.wrapped(b, Prec::Atom);
        if e == 1 { base } else { format!("{base}^{e}") }
    }

    /// Memoised text of an operand.
    fn text(&self, id: Id) -> &str {
        &self.memo[&id].0
    }

    /// Memoised text, parenthesised when it binds less tightly than `need`.
    fn wrapped(&self, id: Id, need: Prec) -> String {
        let (s, p) = &self.memo[&id];
        if *p < need {
            format!("({s})")
        } else {
            s.clone()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prints_signs_quotients_powers_and_parentheses() {
        let mut a = Arena::default();
        let (x, y, r) = (a.sym("q.x"), a.sym("q.y"), a.sym("p.r"));
        let s = a.sin(x);
        let c = a.cos(x);
        let c2 = a.pow(c, 2);
        let inv_r = a.pow(r, -1);
        let two = a.num(2.0);
        let t1 = a.mul(&[two, s, inv_r]);
        let sum = a.add(&[x, y]);
        let sq = a.pow(sum, 2);
        let neg = a.neg(sq);
        let e = a.add(&[t1, neg, c2]);
        let mut p = Printer::new(&a, 1000);
        let text = p.print(e).expect("short");
        // Canonical order is by id; check the pieces rather than one ordering.
        for piece in ["2*sin(q.x)/p.r", "cos(q.x)^2", "- (q.x + q.y)^2"] {
            assert!(text.contains(piece), "{piece:?} missing in {text:?}");
        }
        let half = a.num(-0.5);
        let m = a.mul(&[half, y]);
        assert_eq!(Printer::new(&a, 1000).print(m).as_deref(), Some("-0.5*q.y"));
        let inv = a.pow(sum, -1);
        assert_eq!(
            Printer::new(&a, 1000).print(inv).as_deref(),
            Some("1/(q.x + q.y)")
        );
    }

    #[test]
    fn length_cap_gives_none_and_numbers_read_naturally() {
        let mut a = Arena::default();
        let mut e = a.sym("q.x");
        for k in 0..50 {
            let s = a.sym(&format!("p.long_parameter_name_{k}"));
            let prod = a.mul(&[e, s]);
            e = a.add(&[prod, s]);
        }
        assert!(Printer::new(&a, 200).print(e).is_none());
        assert!(Printer::new(&a, 1_000_000).print(e).is_some());
        assert_eq!(format_number(3.0), "3");
        assert_eq!(format_number(-0.001), "-0.001");
        assert_eq!(format_number(1e-20), "1e-20");
    }
}
