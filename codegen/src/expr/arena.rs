//! The hash-consed expression arena: nodes, ids and canonicalising constructors.
//!
//! Every expression lives in one [`Arena`] as a [`Node`] addressed by a `Copy`
//! [`Id`]. Children are always created before their parents, so `Id` order is a
//! topological order of the DAG and every pass can be a forward loop over ids
//! instead of a recursion that could overflow the stack on deep expressions.
//! Structurally equal expressions are interned to one id.

use hashbrown::HashTable;
use rustc_hash::FxHasher;
use std::collections::BTreeMap;
use std::hash::{Hash, Hasher};

/// Index of a node in an [`Arena`]; children always have smaller ids than parents.
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Id(pub u32);

impl Id {
    /// The position of the node in the arena.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Index of a named symbol in an [`Arena`]'s symbol table.
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct SymId(pub u32);

/// A slice of the arena's shared child list, used by the n-ary nodes.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub struct Span {
    /// First child in `Arena::children`.
    pub start: u32,
    /// Number of children.
    pub len: u32,
}

/// One expression node; 16 bytes.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A finite f64 constant, stored as its bits (never `-0.0`).
    Num(u64),
    /// A named symbol.
    Sym(SymId),
    /// Sum of at least two terms, sorted by id, at most one `Num` (first); a term is itself a
    /// sum only when built by [`Arena::add_grouped`].
    Add(Span),
    /// Product of at least two factors, sorted by id, at most one `Num` (first).
    Mul(Span),
    /// Integer power `base^exp` with `exp` not in {0, 1}.
    Pow(Id, i32),
    /// Sine.
    Sin(Id),
    /// Cosine.
    Cos(Id),
}

/// The expression arena. See the module documentation.
#[derive(Debug, Default, Clone)]
pub struct Arena {
    nodes: Vec<Node>,
    children: Vec<Id>,
    table: HashTable<Id>,
    symbols: Vec<String>,
    symbol_ids: BTreeMap<String, Id>,
    memo: Memo,
}

/// A reusable id-indexed scratch table with generation stamps.
///
/// Passes (differentiation, substitution, reachability) need a table indexed by
/// node id. Allocating and clearing an arena-sized vector per call would cost
/// O(arena) each time; with stamps, starting a pass is O(1) and the pass costs
/// only the nodes it touches.
#[derive(Debug, Default, Clone)]
pub(crate) struct Memo {
    stamp: Vec<u32>,
    val: Vec<u32>,
    generation: u32,
}

impl Memo {
    /// Starts a new pass over ids below `n`, invalidating every entry.
    pub(crate) fn begin(&mut self, n: usize) {
        if self.stamp.len() < n {
            self.stamp.resize(n, 0);
            self.val.resize(n, 0);
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.generation = 1;
        }
    }

    /// The value stored for `id` in this pass.
    pub(crate) fn get(&self, id: Id) -> Option<u32> {
        let i = id.index();
        (i < self.stamp.len() && self.stamp[i] == self.generation).then(|| self.val[i])
    }

    /// Stores a value for `id` (which must be below the `n` given to `begin`).
    pub(crate) fn set(&mut self, id: Id, v: u32) {
        let i = id.index();
        self.stamp[i] = self.generation;
        self.val[i] = v;
    }
}

fn hash_node(node: &Node, children: &[Id]) -> u64 {
    let mut h = FxHasher::default();
    match *node {
        Node::Add(s) | Node::Mul(s) => {
            std::mem::discriminant(node).hash(&mut h);
            children[s.start as usize..(s.start + s.len) as usize].hash(&mut h);
        }
        other => other.hash(&mut h),
    }
    h.finish()
}

impl Arena {
    /// An empty arena with room for `nodes` nodes.
    pub fn with_capacity(nodes: usize) -> Self {
        Arena {
            nodes: Vec::with_capacity(nodes),
            children: Vec::with_capacity(nodes * 2),
            ..Default::default()
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when the arena holds no node.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind an id.
    pub fn node(&self, id: Id) -> Node {
        self.nodes[id.index()]
    }

    /// The children of an `Add` or `Mul` span.
    pub fn span(&self, s: Span) -> &[Id] {
        &self.children[s.start as usize..(s.start + s.len) as usize]
    }

    /// The operands of a node (empty for leaves), in canonical order.
    pub fn operands(&self, id: Id) -> &[Id] {
        match &self.nodes[id.index()] {
            Node::Add(s) | Node::Mul(s) => self.span(*s),
            Node::Pow(b, _) | Node::Sin(b) | Node::Cos(b) => std::slice::from_ref(b),
            Node::Num(_) | Node::Sym(_) => &[],
        }
    }

    /// The value of a `Num` node.
    pub fn as_num(&self, id: Id) -> Option<f64> {
        match self.nodes[id.index()] {
            Node::Num(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// The name of a symbol node.
    pub fn symbol_name(&self, id: Id) -> Option<&str> {
        match self.nodes[id.index()] {
            Node::Sym(s) => Some(&self.symbols[s.0 as usize]),
            _ => None,
        }
    }

    /// Every symbol created so far, by name.
    pub fn symbols(&self) -> &BTreeMap<String, Id> {
        &self.symbol_ids
    }

    /// Approximate heap bytes held by the arena.
    pub fn heap_bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<Node>()
            + self.children.capacity() * std::mem::size_of::<Id>()
            + self.table.capacity() * (std::mem::size_of::<Id>() + 1)
            + self.memo.stamp.capacity() * 2 * std::mem::size_of::<u32>()
            + self.symbols.iter().map(|s| s.capacity()).sum::<usize>()
    }

    /// Every node reachable from `roots`, in increasing id order (children first).
    ///
    /// The one reachability pass of the engine (evaluation, counting, CSE, the normal form,
    /// substitution, differentiation and emission all start from it). Iterative depth-first
    /// marking, so arbitrarily deep DAGs cannot overflow the stack; cost is linear in the
    /// reachable part plus a sort, and the arena is not touched.
    pub fn reachable(&self, roots: &[Id]) -> Vec<Id> {
        let mut seen = rustc_hash::FxHashSet::default();
        let mut out = Vec::new();
        let mut stack: Vec<Id> = roots.to_vec();
        while let Some(id) = stack.pop() {
            if seen.insert(id) {
                out.push(id);
                stack.extend_from_slice(self.operands(id));
            }
        }
        out.sort_unstable();
        out
    }

    /// The symbols among the nodes reachable from `roots`, in increasing id order.
    pub fn reachable_symbols(&self, roots: &[Id]) -> Vec<Id> {
        let mut v = self.reachable(roots);
        v.retain(|&id| matches!(self.node(id), Node::Sym(_)));
        v
    }

    /// Takes the scratch table out of the arena for a pass that also builds nodes.
    pub(crate) fn take_memo(&mut self) -> Memo {
        std::mem::take(&mut self.memo)
    }

    /// Returns the scratch table taken with [`Arena::take_memo`].
    pub(crate) fn put_memo(&mut self, memo: Memo) {
        self.memo = memo;
    }

    /// Interns a node whose children already exist and are canonical.
    pub(crate) fn intern_node(&mut self, node: Node, kids: &[Id]) -> Id {
        let Arena {
            nodes,
            children,
            table,
            ..
        } = self;
        let h = hash_node_with(&node, kids);
        let eq = |id: &Id| {
            let other = nodes[id.index()];
            match (node, other) {
                (Node::Add(_), Node::Add(s)) | (Node::Mul(_), Node::Mul(s)) => {
                    &children[s.start as usize..(s.start + s.len) as usize] == kids
                }
                (a, b) => a == b,
            }
        };
        if let Some(id) = table.find(h, eq) {
            return *id;
        }
        let node = match node {
            Node::Add(_) | Node::Mul(_) => {
                let start = u32::try_from(children.len()).expect("arena child list exceeds u32");
                children.extend_from_slice(kids);
                let span = Span {
                    start,
                    len: kids.len() as u32,
                };
                if matches!(node, Node::Add(_)) {
                    Node::Add(span)
                } else {
                    Node::Mul(span)
                }
            }
            other => other,
        };
        let id = Id(u32::try_from(nodes.len()).expect("arena exceeds u32 nodes"));
        nodes.push(node);
        let (nodes_ref, children_ref) = (&*nodes, &*children);
        table.insert_unique(h, id, |i| hash_node(&nodes_ref[i.index()], children_ref));
        id
    }

    /// A constant; `-0.0` becomes `0.0`.
    ///
    /// A non-finite value (e.g. from `1 / 0` in a description) is stored as is so
    /// that construction never panics; evaluation propagates it and emission
    /// reports it as an error naming the function.
    pub fn num(&mut self, v: f64) -> Id {
        let v = if v == 0.0 { 0.0 } else { v };
        self.intern_node(Node::Num(v.to_bits()), &[])
    }

    /// An integer constant.
    pub fn int(&mut self, v: i64) -> Id {
        self.num(v as f64)
    }

    /// The symbol called `name`, created on first use.
    pub fn sym(&mut self, name: &str) -> Id {
        if let Some(id) = self.symbol_ids.get(name) {
            return *id;
        }
        let s = SymId(self.symbols.len() as u32);
        self.symbols.push(name.to_owned());
        let id = self.intern_node(Node::Sym(s), &[]);
        self.symbol_ids.insert(name.to_owned(), id);
        id
    }
}

fn hash_node_with(node: &Node, kids: &[Id]) -> u64 {
    let mut h = FxHasher::default();
    match node {
        Node::Add(_) | Node::Mul(_) => {
            std::mem::discriminant(node).hash(&mut h);
            kids.hash(&mut h);
        }
        other => other.hash(&mut h),
    }
    h.finish()
}
