//! The symbolic expression engine: a hash-consed DAG and one operation per file.
//!
//! - [`arena`]: nodes, ids, interning;
//! - [`simplify`]: canonicalising constructors (`add`, `mul`, `pow`, `sin`, `cos`);
//! - [`matrix`]: dense symbolic matrices.

pub mod arena;
pub mod matrix;
pub mod simplify;

pub use arena::{Arena, Id, Node};
pub use matrix::Matrix;
