//! Dense symbolic matrices over an [`Arena`]: products, transposes, sums.

use super::arena::{Arena, Id};

/// A row-major matrix of expression ids.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Matrix {
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    /// Entries, row-major: entry (i, j) is `data[i * cols + j]`.
    pub data: Vec<Id>,
}

impl Matrix {
    /// A `rows x cols` matrix filled with `fill`.
    pub fn filled(rows: usize, cols: usize, fill: Id) -> Self {
        Matrix {
            rows,
            cols,
            data: vec![fill; rows * cols],
        }
    }

    /// The zero matrix.
    pub fn zeros(a: &mut Arena, rows: usize, cols: usize) -> Self {
        let z = a.num(0.0);
        Self::filled(rows, cols, z)
    }

    /// The identity matrix.
    pub fn identity(a: &mut Arena, n: usize) -> Self {
        let mut m = Self::zeros(a, n, n);
        let one = a.num(1.0);
        for i in 0..n {
            m.data[i * n + i] = one;
        }
        m
    }

    /// A column vector.
    pub fn column(data: Vec<Id>) -> Self {
        Matrix {
            rows: data.len(),
            cols: 1,
            data,
        }
    }

    /// Entry (i, j).
    pub fn get(&self, i: usize, j: usize) -> Id {
        self.data[i * self.cols + j]
    }

    /// Sets entry (i, j).
    pub fn set(&mut self, i: usize, j: usize, v: Id) {
        self.data[i * self.cols + j] = v;
    }

    /// The transpose.
    pub fn transpose(&self) -> Self {
        let mut data = Vec::with_capacity(self.data.len());
        for j in 0..self.cols {
            for i in 0..self.rows {
                data.push(self.get(i, j));
            }
        }
        Matrix {
            rows: self.cols,
            cols: self.rows,
            data,
        }
    }

    /// `self * rhs`; panics on a dimension mismatch (a bug in the caller).
    pub fn mul(&self, a: &mut Arena, rhs: &Matrix) -> Matrix {
        assert_eq!(self.cols, rhs.rows, "dimension mismatch");
        let mut data = Vec::with_capacity(self.rows * rhs.cols);
        let mut terms = Vec::with_capacity(self.cols);
        for i in 0..self.rows {
            for j in 0..rhs.cols {
                terms.clear();
                for k in 0..self.cols {
                    let (x, y) = (self.get(i, k), rhs.get(k, j));
                    if a.as_num(x) == Some(0.0) || a.as_num(y) == Some(0.0) {
                        continue;
                    }
                    terms.push(a.mul(&[x, y]));
                }
                data.push(a.add(&terms));
            }
        }
        Matrix {
            rows: self.rows,
            cols: rhs.cols,
            data,
        }
    }

    /// `self + rhs`.
    pub fn add(&self, a: &mut Arena, rhs: &Matrix) -> Matrix {
        assert_eq!(
            (self.rows, self.cols),
            (rhs.rows, rhs.cols),
            "dimension mismatch"
        );
        let data = self
            .data
            .iter()
            .zip(&rhs.data)
            .map(|(&x, &y)| a.add(&[x, y]))
            .collect();
        Matrix {
            rows: self.rows,
            cols: self.cols,
            data,
        }
    }

    /// `self - rhs`.
    pub fn sub(&self, a: &mut Arena, rhs: &Matrix) -> Matrix {
        assert_eq!(
            (self.rows, self.cols),
            (rhs.rows, rhs.cols),
            "dimension mismatch"
        );
        let data = self
            .data
            .iter()
            .zip(&rhs.data)
            .map(|(&x, &y)| a.sub(x, y))
            .collect();
        Matrix {
            rows: self.rows,
            cols: self.cols,
            data,
        }
    }

    /// `c * self` for an expression `c`.
    pub fn scale(&self, a: &mut Arena, c: Id) -> Matrix {
        let data = self.data.iter().map(|&x| a.mul(&[c, x])).collect();
        Matrix {
            rows: self.rows,
            cols: self.cols,
            data,
        }
    }

    /// Applies `f` to every entry.
    pub fn map(&self, a: &mut Arena, mut f: impl FnMut(&mut Arena, Id) -> Id) -> Matrix {
        let data = self.data.iter().map(|&x| f(a, x)).collect();
        Matrix {
            rows: self.rows,
            cols: self.cols,
            data,
        }
    }
}
