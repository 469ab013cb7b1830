//! Operation counts of expression sets, with sharing (DAG) and without (tree).

use super::arena::{Arena, Id, Node};
use std::fmt;

/// Arithmetic operation counts: an n-ary sum is n-1 additions, an n-ary product
/// n-1 multiplications, an integer power one `pow`, sin and cos one `trig` each.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: u64,
    /// Multiplications and divisions.
    pub mul: u64,
    /// Integer powers.
    pub pow: u64,
    /// Sines and cosines.
    pub trig: u64,
    /// The sum of the above.
    pub total: u64,
}

impl OpCount {
    /// Adds `times` copies of node `id`'s own operations (saturating).
    fn add_node(&mut self, arena: &Arena, id: Id, times: u64) {
        let n = arena.operands(id).len() as u64;
        let slot = match arena.node(id) {
            Node::Num(_) | Node::Sym(_) => return,
            Node::Add(_) => &mut self.add,
            Node::Mul(_) => &mut self.mul,
            Node::Pow(..) => &mut self.pow,
            Node::Sin(_) | Node::Cos(_) => &mut self.trig,
        };
        let ops = match arena.node(id) {
            Node::Add(_) | Node::Mul(_) => n.saturating_sub(1),
            _ => 1,
        };
        let k = ops.saturating_mul(times);
        *slot = slot.saturating_add(k);
        self.total = self.total.saturating_add(k);
    }
}

impl fmt::Display for OpCount {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} ops ({} add, {} mul, {} pow, {} trig)",
            self.total, self.add, self.mul, self.pow, self.trig
        )
    }
}

/// Operations of the DAG of `outputs`, each distinct node counted once.
pub fn dag_ops(arena: &Arena, outputs: &[Id]) -> OpCount {
    let mut c = OpCount::default();
    for id in arena.reachable(outputs) {
        c.add_node(arena, id, 1);
    }
    c
}

/// Operations of `outputs` written out as trees (no sharing; saturating): the
/// "before CSE" count.
///
/// A node's multiplicity is the number of root-to-node paths, accumulated from
/// parents to children in decreasing id order, so the cost is linear in the DAG
/// even when the tree is exponentially large.
pub fn tree_ops(arena: &Arena, outputs: &[Id]) -> OpCount {
    let order = arena.reachable(outputs);
    let pos = |id: Id| order.binary_search(&id).expect("reachable");
    let mut mult = vec![0u64; order.len()];
    for &o in outputs {
        mult[pos(o)] += 1;
    }
    let mut c = OpCount::default();
    for i in (0..order.len()).rev() {
        let id = order[i];
        c.add_node(arena, id, mult[i]);
        for &k in arena.operands(id) {
            let j = pos(k);
            mult[j] = mult[j].saturating_add(mult[i]);
        }
    }
    c
}
