//! The statement order of an emitted function: which output entry next, and its dependencies
//! depth-first before its store.
//!
//! Statement order never changes a value (no operation is reassociated); it decides how many
//! temporaries are alive at once, which on a portable x86-64 build (16 SSE registers, two-operand
//! arithmetic) is what the machine code's register copies, spills and reloads grow with. The
//! entries of a Coriolis matrix, for instance, share most temporaries with their transposed entry,
//! which the matrix's storage order puts a whole column block away.
//!
//! The order is greedy: after each entry, the next is the one whose own temporaries change the
//! number of live values least (see [`entry_order`]).

use super::arena::{Arena, Node};
use super::cse::Plan;
use super::emit::Output;

/// One statement of the body: a node of the plan (by position) or the store of an output entry
/// (output, row-major index).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Step {
    Node(usize),
    Store(usize, usize),
}

/// One nonzero output entry: output, row-major index and the plan position of its root.
#[derive(Clone, Copy, Debug)]
struct Entry {
    output: usize,
    index: usize,
    root: usize,
}

/// The body's statements: the nonzero entries of every output in [`entry_order`], each preceded
/// by its not yet scheduled dependencies depth-first (operands before users, in operand order) and
/// followed by its store. Deterministic: it depends only on the outputs and the arena.
pub(crate) fn schedule(arena: &Arena, plan: &Plan, outputs: &[Output]) -> Vec<Step> {
    let mut entries = Vec::new();
    for (o, out) in outputs.iter().enumerate() {
        for col in 0..out.cols {
            for row in 0..out.rows {
                let k = row * out.cols + col;
                let e = out.data[k];
                if arena.as_num(e) != Some(0.0) {
                    entries.push(Entry {
                        output: o,
                        index: k,
                        root: plan.pos(e),
                    });
                }
            }
        }
    }
    let mut done = vec![false; plan.order.len()];
    let mut steps = Vec::with_capacity(plan.order.len() + entries.len());
    // An explicit stack (node position, next operand) keeps deep chains off the call stack.
    let mut stack: Vec<(usize, usize)> = Vec::new();
    for e in entry_order(arena, plan, &entries) {
        let Entry {
            output,
            index,
            root,
        } = entries[e];
        if !done[root] {
            stack.push((root, 0));
        }
        while let Some(&mut (at, ref mut next)) = stack.last_mut() {
            let ops = arena.operands(plan.order[at]);
            if let Some(&child) = ops.get(*next) {
                *next += 1;
                let c = plan.pos(child);
                if !done[c] {
                    done[c] = true;
                    stack.push((c, 0));
                }
            } else {
                done[at] = true;
                steps.push(Step::Node(at));
                stack.pop();
            }
        }
        steps.push(Step::Store(output, index));
    }
    steps
}

/// True for the temporaries whose live ranges the order tracks: computed values held in a
/// register or a stack slot. Literals are read from memory by the instruction that uses them, and
/// the angles' sines and cosines come from the batch at the start of the function.
fn tracked(arena: &Arena, plan: &Plan, at: usize) -> bool {
    plan.temp[at]
        && !matches!(
            arena.node(plan.order[at]),
            Node::Num(_) | Node::Sym(_) | Node::Sin(_) | Node::Cos(_)
        )
}

/// The order in which the entries are emitted (indices into `entries`).
///
/// With `cone(e)` the tracked temporaries entry `e` reads directly or through other nodes, a
/// temporary is live from the first entry that computes it until the last entry whose cone holds
/// it. Each step emits the unscheduled entry with the least `open - close`, where `open` counts the
/// temporaries of its cone it would compute that a later entry also needs, and `close` those
/// already computed that no other unscheduled entry needs (it ends their live range); ties go to
/// the entry reusing most computed temporaries, then to the earlier entry in storage order.
/// Both counts are kept up to date as entries are scheduled, so the cost is the sum of the cone
/// sizes plus entries squared for the choice.
fn entry_order(arena: &Arena, plan: &Plan, entries: &[Entry]) -> Vec<usize> {
    let n = plan.order.len();
    // cones[e]: the tracked temporaries below entry e, each once (`seen` holds the entry that last
    // visited a node, so one array serves every walk).
    let mut seen = vec![usize::MAX; n];
    let mut stack = Vec::new();
    let mut cones: Vec<Vec<usize>> = Vec::with_capacity(entries.len());
    for (e, entry) in entries.iter().enumerate() {
        let mut cone = Vec::new();
        stack.push(entry.root);
        seen[entry.root] = e;
        while let Some(at) = stack.pop() {
            if tracked(arena, plan, at) {
                cone.push(at);
            }
            for &k in arena.operands(plan.order[at]) {
                let c = plan.pos(k);
                if seen[c] != e {
                    seen[c] = e;
                    stack.push(c);
                }
            }
        }
        cone.sort_unstable();
        cones.push(cone);
    }
    // holders[t]: the entries whose cone holds temporary t.
    let mut holders: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (e, cone) in cones.iter().enumerate() {
        for &t in cone {
            holders[t].push(e);
        }
    }
    let mut remaining: Vec<usize> = holders.iter().map(Vec::len).collect();
    let mut computed = vec![false; n];
    let mut scheduled = vec![false; entries.len()];
    let mut open: Vec<i64> = cones
        .iter()
        .map(|c| c.iter().filter(|&&t| remaining[t] >= 2).count() as i64)
        .collect();
    let mut close = vec![0i64; entries.len()];
    let mut reuse = vec![0i64; entries.len()];
    let mut order = Vec::with_capacity(entries.len());
    for _ in 0..entries.len() {
        let Some(best) = (0..entries.len())
            .filter(|&e| !scheduled[e])
            .min_by_key(|&e| (open[e] - close[e], -reuse[e], e))
        else {
            break;
        };
        scheduled[best] = true;
        order.push(best);
        for &t in &cones[best] {
            let (was_computed, r) = (computed[t], remaining[t]);
            computed[t] = true;
            remaining[t] = r - 1;
            // The others' counts change only when t is first computed, or when one holder is left.
            if was_computed && r != 2 {
                continue;
            }
            for &h in &holders[t] {
                if scheduled[h] {
                    continue;
                }
                if !was_computed {
                    reuse[h] += 1;
                    if r >= 2 {
                        open[h] -= 1;
                    }
                }
                if r == 2 {
                    close[h] += 1;
                }
            }
        }
    }
    order
}
