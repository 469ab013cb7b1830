//! Forward-mode symbolic differentiation: `d/dx`, many outputs at once, and `d/dt`.
//!
//! One pass over the reachable nodes in increasing id order (children first)
//! computes every node's derivative from its children's, so a shared
//! subexpression is differentiated once however often it is used, and no
//! recursion can overflow the stack on deep DAGs.

use super::arena::{Arena, Id, Node};
use std::collections::BTreeMap;

impl Arena {
    /// The partial derivative `de/dx` of `e` with respect to the symbol `x`.
    pub fn diff(&mut self, e: Id, x: Id) -> Id {
        self.diff_many(&[e], x)[0]
    }

    /// `[de_1/dx, ..., de_n/dx]` with one shared memo table (cost linear in the
    /// union of the expressions' DAGs).
    pub fn diff_many(&mut self, es: &[Id], x: Id) -> Vec<Id> {
        let one = self.num(1.0);
        self.forward(es, &[(x, one)])
    }

    /// Total time derivative `de/dt = sum_x (de/dx) * rates[x]` of every `e` in `es`;
    /// symbols missing from `rates` are constant in time.
    pub fn time_derivative(&mut self, es: &[Id], rates: &BTreeMap<Id, Id>) -> Vec<Id> {
        let seeds: Vec<(Id, Id)> = rates.iter().map(|(&k, &v)| (k, v)).collect();
        self.forward(es, &seeds)
    }

    /// Directional derivative of `es` along `seeds` (node -> derivative of that node).
    ///
    /// Rules, with `d` the derivative: `d(sum t_i) = sum d t_i`;
    /// `d(prod f_i) = sum_i d f_i prod_{j != i} f_j`; `d(b^k) = k b^(k-1) d b`;
    /// `d sin a = cos a d a`; `d cos a = -sin a d a`.
    fn forward(&mut self, es: &[Id], seeds: &[(Id, Id)]) -> Vec<Id> {
        let order = self.reachable(es);
        let zero = self.num(0.0);
        let mut memo = self.take_memo();
        memo.begin(self.len());
        // Seeds are looked up with a binary search: there are few of them.
        let mut seeds = seeds.to_vec();
        seeds.sort_unstable();
        let d_of =
            |memo: &super::arena::Memo, id: Id| Id(memo.get(id).expect("child before parent"));
        let mut buf: Vec<Id> = Vec::new();
        let mut terms: Vec<Id> = Vec::new();
        for &id in &order {
            let d = if let Ok(k) = seeds.binary_search_by_key(&id, |s| s.0) {
                seeds[k].1
            } else {
                match self.node(id) {
                    Node::Num(_) | Node::Sym(_) => zero,
                    Node::Add(_) => {
                        terms.clear();
                        let mut grouped = false;
                        for &t in self.operands(id) {
                            grouped |= matches!(self.node(t), Node::Add(_));
                            let dt = d_of(&memo, t);
                            if dt != zero {
                                terms.push(dt);
                            }
                        }
                        // A sum built with partial sums kept whole keeps its derivative's too.
                        if grouped {
                            self.add_grouped(&terms)
                        } else {
                            self.add(&terms)
                        }
                    }
                    Node::Mul(_) => {
                        let factors = self.operands(id).to_vec();
                        terms.clear();
                        for (i, &f) in factors.iter().enumerate() {
                            let df = d_of(&memo, f);
                            if df == zero {
                                continue;
                            }
                            buf.clear();
                            buf.extend(
                                factors
                                    .iter()
                                    .enumerate()
                                    .filter(|&(j, _)| j != i)
                                    .map(|(_, &g)| g),
                            );
                            buf.push(df);
                            terms.push(self.mul(&buf));
                        }
                        self.add(&terms)
                    }
                    Node::Pow(b, k) => {
                        let db = d_of(&memo, b);
                        if db == zero {
                            zero
                        } else {
                            let kn = self.num(f64::from(k));
                            let p = self.pow(b, k - 1);
                            self.mul(&[kn, p, db])
                        }
                    }
                    Node::Sin(a) => {
                        let da = d_of(&memo, a);
                        if da == zero {
                            zero
                        } else {
                            let c = self.cos(a);
                            self.mul(&[c, da])
                        }
                    }
                    Node::Cos(a) => {
                        let da = d_of(&memo, a);
                        if da == zero {
                            zero
                        } else {
                            let s = self.sin(a);
                            let m1 = self.num(-1.0);
                            self.mul(&[m1, s, da])
                        }
                    }
                }
            };
            memo.set(id, d.0);
        }
        let out = es.iter().map(|&e| d_of(&memo, e)).collect();
        self.put_memo(memo);
        out
    }
}
