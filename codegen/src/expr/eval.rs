//! An f64 interpreter for many outputs at once: the oracle that emitted code is checked against.

use super::arena::{Arena, Id, Node};
use crate::Error;
use std::collections::BTreeMap;

/// One instruction of the evaluation tape; operands are slot indices.
#[derive(Clone, Copy, Debug)]
enum Op {
    Const(f64),
    Input(u32),
    Add(u32, u32),
    Mul(u32, u32),
    Pow(u32, i32),
    Sin(u32),
    Cos(u32),
}

/// A compiled straight-line tape evaluating a set of outputs.
///
/// Slots are the reachable nodes in increasing id order, so one forward loop
/// evaluates everything; the tape owns its data and does not borrow the arena.
#[derive(Clone, Debug)]
pub struct Evaluator {
    ops: Vec<Op>,
    args: Vec<u32>,
    outputs: Vec<u32>,
    inputs: Vec<Id>,
    names: Vec<String>,
}

impl Evaluator {
    /// Compiles the DAG of `outputs`.
    pub fn new(arena: &Arena, outputs: &[Id]) -> Evaluator {
        let order = arena.reachable(outputs);
        // Slot of a node = its position in `order`, found by binary search.
        let slot = |id: Id| order.binary_search(&id).expect("reachable") as u32;
        let mut ops = Vec::with_capacity(order.len());
        let mut args = Vec::new();
        let mut inputs = Vec::new();
        let mut names = Vec::new();
        for &id in &order {
            let op = match arena.node(id) {
                Node::Num(b) => Op::Const(f64::from_bits(b)),
                Node::Sym(_) => {
                    inputs.push(id);
                    names.push(arena.symbol_name(id).unwrap_or("?").to_owned());
                    Op::Input(inputs.len() as u32 - 1)
                }
                n @ (Node::Add(_) | Node::Mul(_)) => {
                    let start = args.len() as u32;
                    args.extend(arena.operands(id).iter().map(|&k| slot(k)));
                    let len = args.len() as u32 - start;
                    if matches!(n, Node::Add(_)) {
                        Op::Add(start, len)
                    } else {
                        Op::Mul(start, len)
                    }
                }
                Node::Pow(b, k) => Op::Pow(slot(b), k),
                Node::Sin(a) => Op::Sin(slot(a)),
                Node::Cos(a) => Op::Cos(slot(a)),
            };
            ops.push(op);
        }
        let outputs = outputs.iter().map(|&o| slot(o)).collect();
        Evaluator {
            ops,
            args,
            outputs,
            inputs,
            names,
        }
    }

    /// The symbols the outputs depend on, sorted by id: the order of `eval`'s `values`.
    pub fn inputs(&self) -> &[Id] {
        &self.inputs
    }

    /// Evaluates every output; `values[i]` is the value of `inputs()[i]`.
    ///
    /// Panics if `values` is shorter than `inputs()` (a caller bug).
    pub fn eval(&self, values: &[f64]) -> Vec<f64> {
        assert!(
            values.len() >= self.inputs.len(),
            "evaluator: {} values for {} inputs",
            values.len(),
            self.inputs.len()
        );
        let mut v = vec![0.0; self.ops.len()];
        for (i, op) in self.ops.iter().enumerate() {
            v[i] = match *op {
                Op::Const(c) => c,
                Op::Input(k) => values[k as usize],
                Op::Add(s, n) => self.args[s as usize..(s + n) as usize]
                    .iter()
                    .map(|&a| v[a as usize])
                    .sum(),
                Op::Mul(s, n) => self.args[s as usize..(s + n) as usize]
                    .iter()
                    .map(|&a| v[a as usize])
                    .product(),
                Op::Pow(a, k) => v[a as usize].powi(k),
                Op::Sin(a) => v[a as usize].sin(),
                Op::Cos(a) => v[a as usize].cos(),
            };
        }
        self.outputs.iter().map(|&o| v[o as usize]).collect()
    }

    /// Evaluates with values looked up by symbol id; names the first unbound symbol.
    pub fn eval_map(&self, env: &BTreeMap<Id, f64>) -> Result<Vec<f64>, Error> {
        let mut values = Vec::with_capacity(self.inputs.len());
        for (id, name) in self.inputs.iter().zip(&self.names) {
            match env.get(id) {
                Some(&x) => values.push(x),
                None => return Err(Error::UnboundSymbol { name: name.clone() }),
            }
        }
        Ok(self.eval(&values))
    }
}
