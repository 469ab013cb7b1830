//! A regressor and base parameters found numerically from a model's dynamics alone, for any robot
//! generated with symbolic parameters: the independent check of a generated regressor, and what
//! `identify --numeric-regressor` fits with.
//!
//! Standard parameters, per link in the order of the model's `Params` (`m_<link>` first appears):
//! theta_l = (m, m c_x, m c_y, m c_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz), the inertia about the link
//! frame's origin I_o = I_c + m (c^T c 1 - c c^T), named `m_l, mx_l, my_l, mz_l, xx_l, xy_l, xz_l,
//! yy_l, yz_l, zz_l`. The reduced dynamics' left-hand side Mbar nudot + Cbar nu + Gbar is linear in
//! theta, so column j of the regressor is exactly LHS(theta_0 + e_j) - LHS(theta_0) (the model
//! evaluated with the parameters of theta_0 + e_j). The base parameters come from the regressor
//! stacked over seeded random states: scanning the columns from the last link's to the first's,
//! a column is independent when its component orthogonal to the span of the columns kept so far
//! exceeds 1e-8 of its norm (modified Gram-Schmidt, twice); every other column is, by least squares,
//! the combination Y_D = Y_I K of the kept ones, so beta = theta_I + K theta_D.

use super::super::disturbance::uniform;
use super::{RobotModel, StandardFn};
use model::Dynamics;
use nalgebra::{DMatrix, DVector, SVector};
use rand_chacha::ChaCha8Rng;
use rand_core::SeedableRng;
use std::collections::BTreeMap;

/// The ten standard-parameter prefixes of a link, in order.
pub const STANDARD_PREFIXES: [&str; 10] =
    ["m", "mx", "my", "mz", "xx", "xy", "xz", "yy", "yz", "zz"];

/// The parameter accessors of a generated module: `Params::NAMES`, `Params::get_mut`,
/// `Model::new`.
#[derive(Clone, Copy)]
pub struct Accessors<P, D> {
    /// Field names in declaration order.
    pub names: &'static [&'static str],
    /// A field by name.
    pub field: for<'a> fn(&'a mut P, &str) -> Option<&'a mut f64>,
    /// The model of a parameter set.
    pub make: fn(P) -> D,
}

impl<P, D> core::fmt::Debug for Accessors<P, D> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Accessors")
            .field("names", &self.names)
            .finish_non_exhaustive()
    }
}

/// Standard parameters of every link of P (see the module documentation).
pub fn standard_parameters<P: Copy, D>(acc: &Accessors<P, D>, p: &P) -> DVector<f64> {
    let links = links(acc.names);
    let mut p = *p;
    let mut theta = DVector::zeros(10 * links.len());
    for (l, link) in links.iter().enumerate() {
        let mut get = |k: &str| (acc.field)(&mut p, &format!("{k}_{link}")).map_or(0.0, |v| *v);
        let m = get("m");
        let c = [get("cx"), get("cy"), get("cz")];
        let ic = [
            get("ixx"),
            get("ixy"),
            get("ixz"),
            get("iyy"),
            get("iyz"),
            get("izz"),
        ];
        let io = shift(&ic, m, &c, 1.0);
        let vals = [
            m,
            m * c[0],
            m * c[1],
            m * c[2],
            io[0],
            io[1],
            io[2],
            io[3],
            io[4],
            io[5],
        ];
        for (i, v) in vals.iter().enumerate() {
            theta[10 * l + i] = *v;
        }
    }
    theta
}

/// The inverse of [`standard_parameters`] on top of `p`: c = m c / m, I_c = I_o - m (c^T c 1 - c c^T);
/// a link with m = 0 keeps its centre of mass.
pub fn params_from_standard<P: Copy, D>(acc: &Accessors<P, D>, theta: &DVector<f64>, p: &mut P) {
    for (l, link) in links(acc.names).iter().enumerate() {
        let t = |i: usize| theta.get(10 * l + i).copied().unwrap_or(0.0);
        let m = t(0);
        let mut set = |k: &str, v: f64| {
            if let Some(slot) = (acc.field)(p, &format!("{k}_{link}")) {
                *slot = v;
            }
        };
        set("m", m);
        let c = if m != 0.0 {
            [t(1) / m, t(2) / m, t(3) / m]
        } else {
            [0.0; 3]
        };
        if m != 0.0 {
            set("cx", c[0]);
            set("cy", c[1]);
            set("cz", c[2]);
        }
        let ic = shift(&[t(4), t(5), t(6), t(7), t(8), t(9)], m, &c, -1.0);
        for (k, v) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"].iter().zip(ic) {
            set(k, v);
        }
    }
}

/// I + sign m (c^T c 1 - c c^T) on (xx, xy, xz, yy, yz, zz).
fn shift(i: &[f64; 6], m: f64, c: &[f64; 3], sign: f64) -> [f64; 6] {
    let [x, y, z] = *c;
    let k = sign * m;
    [
        i[0] + k * (y * y + z * z),
        i[1] - k * x * y,
        i[2] - k * x * z,
        i[3] + k * (x * x + z * z),
        i[4] - k * y * z,
        i[5] + k * (x * x + y * y),
    ]
}

/// The links of a parameter list: every `m_<link>`, in order.
pub fn links(names: &[&str]) -> Vec<String> {
    names
        .iter()
        .filter_map(|n| n.strip_prefix("m_").map(str::to_string))
        .collect()
}

/// The regressor and base parameters of one robot, found numerically.
pub struct NumericModel<P, D, const NQ: usize, const NV: usize> {
    acc: Accessors<P, D>,
    /// The model at theta_0 and at theta_0 + e_j for every j.
    models: Vec<D>,
    /// The parameters of the models (theta_0 is the description's).
    base: P,
    /// Standard-parameter names.
    pub standard_names: Vec<String>,
    /// Independent columns (indices into theta), in the order of theta.
    pub independent: Vec<usize>,
    /// P (NB x NTH): beta = P theta.
    pub base_map: DMatrix<f64>,
}

impl<P, D, const NQ: usize, const NV: usize> core::fmt::Debug for NumericModel<P, D, NQ, NV> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("NumericModel")
            .field("independent", &self.independent)
            .finish_non_exhaustive()
    }
}

impl<P: Copy + 'static, D, const NQ: usize, const NV: usize> NumericModel<P, D, NQ, NV> {
    /// Builds the model set at the description's parameters `base` and finds the base parameters
    /// from `samples` seeded random states.
    pub fn new<const NU: usize, const NC: usize>(
        acc: Accessors<P, D>,
        base: P,
        samples: usize,
    ) -> Self
    where
        D: Dynamics<f64, NQ, NV, NU, NC>,
    {
        let theta0 = standard_parameters(&acc, &base);
        let nth = theta0.len();
        let mut models = vec![(acc.make)(base)];
        for j in 0..nth {
            let mut th = theta0.clone();
            th[j] += 1.0;
            let mut p = base;
            params_from_standard(&acc, &th, &mut p);
            models.push((acc.make)(p));
        }
        let standard_names = links(acc.names)
            .iter()
            .flat_map(|l| STANDARD_PREFIXES.iter().map(move |k| format!("{k}_{l}")))
            .collect();
        let mut me = Self {
            acc,
            models,
            base,
            standard_names,
            independent: Vec::new(),
            base_map: DMatrix::zeros(0, nth),
        };
        let mut rng = ChaCha8Rng::seed_from_u64(18);
        let mut r = |a: f64| a * (2.0 * uniform(&mut rng) - 1.0);
        let mut y = DMatrix::zeros(samples * NV, nth);
        for s in 0..samples {
            let q = SVector::<f64, NQ>::from_fn(|_, _| r(3.0));
            let nu = SVector::<f64, NV>::from_fn(|_, _| r(2.0));
            let nd = SVector::<f64, NV>::from_fn(|_, _| r(2.0));
            let block = me.regressor::<NU, NC>(&q, &nu, &nd);
            y.view_mut((s * NV, 0), (NV, nth)).copy_from(&block);
        }
        // Independent columns, scanning from the last link's parameters to the first's.
        let mut basis: Vec<DVector<f64>> = Vec::new();
        let mut kept = Vec::new();
        let scale = (0..nth).map(|j| y.column(j).norm()).fold(0.0, f64::max);
        for j in (0..nth).rev() {
            let c = y.column(j).into_owned();
            let norm = c.norm();
            if norm <= 1e-12 * scale {
                continue;
            }
            let mut v = c.clone();
            for _ in 0..2 {
                for b in &basis {
                    let d = b.dot(&v);
                    v -= b * d;
                }
            }
            if v.norm() > 1e-8 * norm {
                let n = v.norm();
                basis.push(v / n);
                kept.push(j);
            }
        }
        kept.sort_unstable();
        let yi = DMatrix::from_fn(y.nrows(), kept.len(), |i, k| y[(i, kept[k])]);
        let svd = yi.svd(true, true);
        let mut p = DMatrix::zeros(kept.len(), nth);
        for j in 0..nth {
            let col = y.column(j).into_owned();
            let k = svd
                .solve(&col, 1e-14)
                .unwrap_or_else(|_| DVector::zeros(kept.len()));
            // Exactly the unit vector for kept columns; tiny coefficients of the fit are rounding.
            for i in 0..kept.len() {
                let v = if kept[i] == j {
                    1.0
                } else if kept.contains(&j) || k[i].abs() < 1e-10 {
                    0.0
                } else {
                    k[i]
                };
                p[(i, j)] = v;
            }
        }
        me.independent = kept;
        me.base_map = p;
        me
    }

    /// Y(q, nu, nudot) (NV x NTH): LHS(theta_0 + e_j) - LHS(theta_0).
    pub fn regressor<const NU: usize, const NC: usize>(
        &self,
        q: &SVector<f64, NQ>,
        nu: &SVector<f64, NV>,
        nudot: &SVector<f64, NV>,
    ) -> DMatrix<f64>
    where
        D: Dynamics<f64, NQ, NV, NU, NC>,
    {
        let lhs = |m: &D| {
            let t = m.reduced_forward_terms(q, nu);
            t.mbar * nudot + t.bias
        };
        let Some((first, rest)) = self.models.split_first() else {
            return DMatrix::zeros(NV, 0);
        };
        let l0 = lhs(first);
        let mut y = DMatrix::zeros(NV, rest.len());
        for (j, m) in rest.iter().enumerate() {
            let c = lhs(m) - l0;
            for i in 0..NV {
                y[(i, j)] = c[i];
            }
        }
        y
    }

    /// The base parameters' names (their independent column's) and expressions.
    pub fn base_names(&self) -> (Vec<String>, Vec<String>) {
        let names = self
            .independent
            .iter()
            .map(|j| self.standard_names[*j].clone())
            .collect();
        let exprs = (0..self.independent.len())
            .map(|i| {
                let mut terms = Vec::new();
                for j in 0..self.base_map.ncols() {
                    let c = self.base_map[(i, j)];
                    if c == 1.0 {
                        terms.push(self.standard_names[j].clone());
                    } else if c != 0.0 {
                        terms.push(format!("{c:.6e} {}", self.standard_names[j]));
                    }
                }
                terms.join(" + ")
            })
            .collect();
        (names, exprs)
    }

    /// The identification model of robot `robot`, with `nominal` as the starting point.
    pub fn robot_model<'a, const NU: usize, const NC: usize>(
        &'a self,
        robot: &'a str,
        nominal: BTreeMap<String, f64>,
    ) -> RobotModel<'a, NQ, NV>
    where
        D: Dynamics<f64, NQ, NV, NU, NC>,
    {
        let (base_names, base_expressions) = self.base_names();
        let cols = self.independent.clone();
        let standard_of: StandardFn<'a> = Box::new(move |named| {
            let mut p = self.base;
            for (n, v) in named {
                let slot = (self.acc.field)(&mut p, n)
                    .ok_or_else(|| format!("robot '{robot}' has no parameter '{n}'"))?;
                *slot = *v;
            }
            Ok(standard_parameters(&self.acc, &p))
        });
        RobotModel {
            robot,
            regressor: "numeric",
            base_names,
            base_expressions,
            base_regressor: Box::new(move |q, nu, nd| {
                let y = self.regressor::<NU, NC>(q, nu, nd);
                DMatrix::from_fn(NV, cols.len(), |i, k| y[(i, cols[k])])
            }),
            base_map: self.base_map.clone(),
            standard_of,
            params_of: Box::new(move |theta, on| {
                let mut p = self.base;
                for (n, v) in on {
                    if let Some(slot) = (self.acc.field)(&mut p, n) {
                        *slot = *v;
                    }
                }
                params_from_standard(&self.acc, theta, &mut p);
                self.acc
                    .names
                    .iter()
                    .filter_map(|n| (self.acc.field)(&mut p, n).map(|v| (n.to_string(), *v)))
                    .collect()
            }),
            nominal,
        }
    }
}
