//! The symbolic expression engine: a hash-consed DAG and one operation per file.
//!
//! - [`arena`]: nodes, ids, interning;
//! - [`simplify`]: canonicalising constructors (`add`, `mul`, `pow`, `sin`, `cos`);
//! - [`matrix`]: dense symbolic matrices;
//! - `diff` / `subst`: `Arena::diff`, `diff_many`, `time_derivative`, `substitute`;
//! - [`eval`]: the f64 interpreter; [`count`]: operation counts;
//! - [`nf`]: the trig-polynomial normal form (exact zero tests), its coefficients exact
//!   dyadic rationals (`dyadic`);
//! - [`poly`]: entries rewritten as coefficient x monomial sums from the normal form;
//! - [`cse`], `schedule` and [`emit`]: temporaries, statement order and Rust emission.

pub mod arena;
pub mod count;
pub mod cse;
mod diff;
mod dyadic;
pub mod emit;
pub mod eval;
pub mod matrix;
pub mod nf;
pub mod poly;
mod schedule;
pub mod simplify;
mod subst;

pub use arena::{Arena, Id, Node};
pub use count::{OpCount, dag_ops, tree_ops};
pub use emit::{EmitStats, FnSpec, Output, RetStruct, emit_fn, render_file};
pub use eval::Evaluator;
pub use matrix::Matrix;
