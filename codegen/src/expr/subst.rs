//! Substitution: replace nodes (usually symbols) by expressions, re-simplifying.

use super::arena::{Arena, Id, Node};
use std::collections::BTreeMap;

impl Arena {
    /// `es` with every occurrence of a key of `map` replaced by its value.
    ///
    /// One pass in increasing id order rebuilds each reachable node from its
    /// substituted children with the canonicalising constructors, so the results
    /// are simplified (e.g. substituting `x -> 0` folds products to 0). Nodes none
    /// of whose children changed keep their id.
    pub fn substitute(&mut self, es: &[Id], map: &BTreeMap<Id, Id>) -> Vec<Id> {
        let order = self.reachable(es);
        let mut memo = self.take_memo();
        memo.begin(self.len());
        let new_of =
            |memo: &super::arena::Memo, id: Id| Id(memo.get(id).expect("child before parent"));
        let mut kids: Vec<Id> = Vec::new();
        for &id in &order {
            let v = if let Some(&v) = map.get(&id) {
                v
            } else {
                kids.clear();
                let mut changed = false;
                for &k in self.operands(id) {
                    let nk = new_of(&memo, k);
                    changed |= nk != k;
                    kids.push(nk);
                }
                if !changed {
                    id
                } else {
                    match self.node(id) {
                        Node::Add(_) => self.add(&kids),
                        Node::Mul(_) => self.mul(&kids),
                        Node::Pow(_, k) => self.pow(kids[0], k),
                        Node::Sin(_) => self.sin(kids[0]),
                        Node::Cos(_) => self.cos(kids[0]),
                        Node::Num(_) | Node::Sym(_) => id,
                    }
                }
            };
            memo.set(id, v.0);
        }
        let out = es.iter().map(|&e| new_of(&memo, e)).collect();
        self.put_memo(memo);
        out
    }
}
