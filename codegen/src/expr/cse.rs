//! Common-subexpression planning for emission: which nodes get a `let` temporary.
//!
//! The DAG already shares structurally equal subexpressions; emission must only
//! decide what to name. A node is named when the emitted code would otherwise
//! evaluate it more than once: it has several users, it is the base of an integer
//! power (emitted as a repeated product), or it is a literal used more than once
//! (a conversion call each time). Single-use nodes are inlined, except that an
//! inline chain deeper than [`MAX_INLINE_DEPTH`] is cut by a temporary so that the
//! emitted expressions, and the token trees behind them, stay shallow.

use super::arena::{Arena, Id, Node};

/// The deepest expression inlined into one statement before a temporary is forced.
pub const MAX_INLINE_DEPTH: u32 = 24;

/// The emission plan of one expression set.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The reachable nodes in increasing id order.
    pub order: Vec<Id>,
    /// For each node of `order`: how many times emitted code reads it.
    pub uses: Vec<u32>,
    /// For each node of `order`: whether it is bound to a `let` temporary.
    pub temp: Vec<bool>,
}

impl Plan {
    /// Position of a reachable node in `order`.
    pub fn pos(&self, id: Id) -> usize {
        self.order.binary_search(&id).expect("node of the plan")
    }
}

/// True for constants emitted without a literal (`T::zero()`, `T::one()`, or a sign).
pub fn is_unit_literal(v: f64) -> bool {
    v == 0.0 || v.abs() == 1.0
}

/// True for `-x` or `1 x` with `x` a symbol: repeating it costs nothing (the sign is carried
/// to its user), so it never gets a temporary and every reader emits it.
pub fn is_signed_symbol(arena: &Arena, id: Id) -> bool {
    matches!(arena.node(id), Node::Mul(_))
        && matches!(arena.operands(id), [c, x]
            if arena.as_num(*c).is_some_and(is_unit_literal)
                && matches!(arena.node(*x), Node::Sym(_)))
}

/// Plans the temporaries of the expressions `outputs` (each output entry is one use).
pub fn plan(arena: &Arena, outputs: &[Id]) -> Plan {
    let order = arena.reachable(outputs);
    let pos = |id: Id| order.binary_search(&id).expect("reachable");
    let mut uses = vec![0u32; order.len()];
    for &o in outputs {
        uses[pos(o)] = uses[pos(o)].saturating_add(1);
    }
    for &id in &order {
        match arena.node(id) {
            Node::Pow(b, k) => {
                let p = pos(b);
                uses[p] = uses[p].saturating_add(k.unsigned_abs());
            }
            Node::Mul(_) => {
                for &k in arena.operands(id) {
                    // A unit coefficient becomes a sign, not a read of the literal.
                    if arena.as_num(k).is_some_and(is_unit_literal) {
                        continue;
                    }
                    let p = pos(k);
                    uses[p] = uses[p].saturating_add(1);
                }
            }
            _ => {
                for &k in arena.operands(id) {
                    let p = pos(k);
                    uses[p] = uses[p].saturating_add(1);
                }
            }
        }
    }
    let mut temp = vec![false; order.len()];
    let mut depth = vec![0u32; order.len()];
    for (i, &id) in order.iter().enumerate() {
        let node = arena.node(id);
        let d = arena
            .operands(id)
            .iter()
            .map(|&k| {
                let p = pos(k);
                if temp[p] { 0 } else { depth[p] }
            })
            .max()
            .map_or(0, |m| m + 1);
        depth[i] = d;
        temp[i] = match node {
            Node::Sym(_) => false,
            _ if is_signed_symbol(arena, id) => false,
            Node::Num(b) => uses[i] > 1 && !is_unit_literal(f64::from_bits(b)),
            _ => uses[i] > 1 || d > MAX_INLINE_DEPTH,
        };
    }
    Plan { order, uses, temp }
}
