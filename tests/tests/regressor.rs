//! The generated identification regressor and base parameters of every robot with symbolic
//! parameters, against the generated reduced dynamics and the independent numeric oracle.
//!
//! For random physical parameter sets (masses, centres of mass and inertias changed by up to
//! 30 %, each inertia a random rotation of a consistent tensor) and random states:
//! Y(q, nu, nudot) standard_parameters(p) must equal Mbar nudot + Cbar nu + Gbar of the generated
//! functions of the same model to 1e-12 relative (the scale of an entry is the sum of the
//! magnitudes of its terms), and the oracle's (numeric CRBA, finite-difference Christoffel
//! symbols, numeric folding and projection, which share nothing with the generator) to 1e-7;
//! Y_b beta = Y theta for physical and for arbitrary theta, at the description's wheel radius
//! and at others (the grouping coefficients are functions of it); the stacked regressor has rank NB and
//! its base columns full rank; the unidentifiable parameters' columns are zero; and
//! params_from_standard inverts standard_parameters.

use codegen::description::load;
use model::{Dynamics, Identification};
use nalgebra::{DMatrix, DVector, Matrix3, SVector, UnitQuaternion, Vector3};
use std::collections::BTreeMap;
use tests::oracle::Oracle;

/// Rounding allowance against the generated functions, relative to each entry's scale.
const REL: f64 = 1e-12;
/// Allowance against the oracle, whose Cbar comes from finite differences of M.
const ORACLE_REL: f64 = 1e-7;
/// Random states per parameter set.
const STATES: usize = 40;

/// A xorshift generator of uniform doubles in [lo, hi).
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Link names of a model: the suffixes of its `m_<link>` standard parameters.
fn links(standard: &[&str]) -> Vec<String> {
    standard
        .iter()
        .filter_map(|s| s.strip_prefix("m_"))
        .map(str::to_owned)
        .collect()
}

/// A physical random variation of the parameters `defaults` (field name -> value): per link the
/// mass times [0.7, 1.3], the centre of mass moved by up to 30 % of its distance from the origin
/// plus 1 cm, and an inertia about the centre of mass R diag(I) R^T with I the moments of a
/// random second-moment tensor (so the triangle inequality holds) at the scale of the default;
/// the `wheels` keep their centre of mass and the shape of their inertia.
fn random_params(
    defaults: &BTreeMap<String, f64>,
    links: &[String],
    wheels: &[String],
    rng: &mut Rng,
) -> BTreeMap<String, f64> {
    let mut p = defaults.clone();
    for l in links {
        let get = |k: &str| defaults[&format!("{k}_{l}")];
        p.insert(format!("m_{l}"), get("m") * rng.uniform(0.7, 1.3));
        if wheels.contains(l) {
            // The model assumes axisymmetric wheels (the oracle does not): the centre of mass
            // stays on the axis and the inertia scales as a whole.
            let k = rng.uniform(0.7, 1.3);
            for f in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"] {
                p.insert(format!("{f}_{l}"), get(f) * k);
            }
            continue;
        }
        let c = Vector3::new(get("cx"), get("cy"), get("cz"));
        let reach = 0.3 * c.norm() + 0.01;
        for (k, axis) in ["cx", "cy", "cz"].iter().enumerate() {
            p.insert(format!("{axis}_{l}"), c[k] + rng.uniform(-reach, reach));
        }
        let trace = get("ixx") + get("iyy") + get("izz");
        let scale = if trace > 0.0 { trace / 2.0 } else { 1e-4 };
        let s: Vec<f64> = (0..3).map(|_| scale * rng.uniform(0.05, 1.0)).collect();
        let moments = Matrix3::from_diagonal(&Vector3::new(s[1] + s[2], s[0] + s[2], s[0] + s[1]));
        let axis = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        let r = UnitQuaternion::from_scaled_axis(axis * 3.0).to_rotation_matrix();
        let i = r.matrix() * moments * r.matrix().transpose();
        let names = ["x", "y", "z"];
        for a in 0..3 {
            for b in a..3 {
                p.insert(format!("i{}{}_{l}", names[a], names[b]), i[(a, b)]);
            }
        }
    }
    p
}

/// |x - y| against `tol` times the scale (at least a tiny absolute floor).
fn close(x: f64, y: f64, scale: f64, tol: f64) -> bool {
    (x - y).abs() <= tol * scale.max(1e-300) + 1e-300
}

/// The rank of `w` with its columns scaled to unit norm (zero columns left zero).
fn scaled_rank(w: &DMatrix<f64>) -> usize {
    let mut s = w.clone();
    for mut c in s.column_iter_mut() {
        let n = c.norm();
        if n > 0.0 {
            c /= n;
        }
    }
    let sv = s.singular_values();
    let max = sv.max();
    sv.iter().filter(|&&x| x > 1e-8 * max).count()
}

macro_rules! check_robot {
    ($m:ident, $seed:expr) => {{
        use model::$m as m;
        let (_, yaml) = tests::robots()
            .into_iter()
            .find(|(n, _)| n == m::NAME)
            .expect("the robot's description");
        let robot = load(&yaml).expect("the description loads");
        let defaults: BTreeMap<String, f64> = m::Params::<f64>::NAMES
            .iter()
            .map(|&n| (n.to_owned(), m::Params::<f64>::default().get(n).expect("a field")))
            .collect();
        let links = links(&m::STANDARD_PARAMETERS);
        let wheels: Vec<String> = [robot.right_wheel, robot.left_wheel]
            .iter()
            .map(|&j| codegen::derive::params::sanitize(&robot.links[robot.joints[j].child].name))
            .collect();
        assert_eq!(m::NTH, 10 * links.len(), "{}: ten standard parameters per link", m::NAME);
        let mut rng = Rng($seed);
        let mut samples = Vec::new();
        for set in 0..3 {
            let mut values = random_params(&defaults, &links, &wheels, &mut rng);
            // The grouping coefficients are functions of the wheel radius: change it too.
            if set > 0 {
                *values.get_mut("r").expect("r") *= rng.uniform(0.7, 1.3);
            }
            let mut p = m::Params::<f64>::default();
            for (k, v) in &values {
                *p.get_mut(k).expect("a field") = *v;
            }
            let model = m::Model::new(p);
            let oracle = Oracle::with_params(&robot, &values);
            let theta = m::standard_parameters(&p);
            assert_eq!(theta, model.standard_parameters());
            // The inverse conversion gives back every field (to rounding).
            let mut back = m::Params::<f64>::default();
            *back.get_mut("r").expect("r") = p.r * 1.5;
            m::params_from_standard(&theta, &mut back);
            assert_eq!(back.r, p.r * 1.5, "{}: params_from_standard keeps the wheel radius", m::NAME);
            for (k, v) in &values {
                if k == "r" {
                    continue;
                }
                let got = back.get(k).expect("a field");
                assert!(
                    (got - v).abs() <= 1e-14 * (1.0 + v.abs()) * 10.0,
                    "{}: params_from_standard(standard_parameters(p)).{k} = {got}, want {v}",
                    m::NAME
                );
            }
            let beta = m::base_parameters(&p, &theta);
            let arbitrary: SVector<f64, { m::NTH }> = SVector::from_fn(|_, _| rng.uniform(-1.0, 1.0));
            let beta_arbitrary = model.base_parameters(&arbitrary);
            for _ in 0..STATES {
                let q: SVector<f64, { m::NQ }> = SVector::from_fn(|_, _| rng.uniform(-2.0, 2.0));
                let nu: SVector<f64, { m::NV }> = SVector::from_fn(|_, _| rng.uniform(-2.0, 2.0));
                let nudot: SVector<f64, { m::NV }> = SVector::from_fn(|_, _| rng.uniform(-2.0, 2.0));
                let y = model.regressor(&q, &nu, &nudot);
                let yb = model.base_regressor(&q, &nu, &nudot);
                if set == 0 {
                    samples.push(y);
                }
                let (mbar, cbar, gbar) = (
                    model.reduced_mass_matrix(&q),
                    model.reduced_coriolis_matrix(&q, &nu),
                    model.reduced_gravity_vector(&q),
                );
                let lhs = mbar * nudot + cbar * nu + gbar;
                let (qs, nus, nds) = (q.as_slice(), nu.as_slice(), nudot.as_slice());
                let o_lhs = oracle.mbar(qs) * DVector::from_column_slice(nds)
                    + oracle.cbar(qs, nus) * DVector::from_column_slice(nus)
                    + oracle.gbar(qs);
                let y_theta = y * theta;
                let yb_beta = yb * beta;
                let (y_arb, yb_arb) = (y * arbitrary, yb * beta_arbitrary);
                for i in 0..m::NV {
                    let scale = (0..m::NV)
                        .map(|j| (mbar[(i, j)] * nudot[j]).abs() + (cbar[(i, j)] * nu[j]).abs())
                        .sum::<f64>()
                        + gbar[i].abs();
                    assert!(
                        close(y_theta[i], lhs[i], scale, REL),
                        "{}: (Y theta)[{i}] = {} but Mbar nudot + Cbar nu + Gbar = {} (scale {scale:e})",
                        m::NAME, y_theta[i], lhs[i]
                    );
                    assert!(
                        close(y_theta[i], o_lhs[i], scale, ORACLE_REL),
                        "{}: (Y theta)[{i}] = {} but the oracle's left-hand side is {}",
                        m::NAME, y_theta[i], o_lhs[i]
                    );
                    let yscale: f64 = (0..m::NTH).map(|j| (y[(i, j)] * theta[j]).abs()).sum();
                    assert!(
                        close(yb_beta[i], y_theta[i], yscale, REL),
                        "{}: (Y_b beta)[{i}] = {} but (Y theta)[{i}] = {}",
                        m::NAME, yb_beta[i], y_theta[i]
                    );
                    let ascale: f64 = (0..m::NTH).map(|j| (y[(i, j)] * arbitrary[j]).abs()).sum();
                    assert!(
                        close(yb_arb[i], y_arb[i], ascale, REL),
                        "{}: Y_b P theta = {} but Y theta = {} for an arbitrary theta",
                        m::NAME, yb_arb[i], y_arb[i]
                    );
                }
                for (k, &b) in m::BASE_COLUMNS.iter().enumerate() {
                    for i in 0..m::NV {
                        assert_eq!(yb[(i, k)], y[(i, b)], "{}: Y_b is Y's base columns", m::NAME);
                    }
                }
            }
        }
        let stacked = DMatrix::from_fn(samples.len() * m::NV, m::NTH, |i, j| samples[i / m::NV][(i % m::NV, j)]);
        // Structure: the rank of the stacked regressor is NB, the base columns have full rank,
        // and the unidentifiable parameters' columns vanish.
        assert_eq!(scaled_rank(&stacked), m::NB, "{}: rank of the stacked regressor", m::NAME);
        let base = DMatrix::from_fn(stacked.nrows(), m::NB, |i, k| stacked[(i, m::BASE_COLUMNS[k])]);
        assert_eq!(scaled_rank(&base), m::NB, "{}: the base columns' rank", m::NAME);
        let max_col = (0..m::NTH).map(|j| stacked.column(j).norm()).fold(0.0, f64::max);
        for name in m::UNIDENTIFIABLE {
            let j = m::STANDARD_PARAMETERS.iter().position(|s| s == &name).expect("a name");
            let n = stacked.column(j).norm();
            assert!(n <= 1e-12 * max_col, "{}: column of {name} has norm {n:e}", m::NAME);
        }
        let (nz, nd) = (m::UNIDENTIFIABLE.len(), m::REGROUPED.len());
        assert_eq!(nz + nd + m::NB, m::NTH, "{}: every standard parameter is accounted for", m::NAME);
        assert_eq!(m::BASE_PARAMETER_EXPRESSIONS.len(), m::NB);
        for (k, &b) in m::BASE_COLUMNS.iter().enumerate() {
            assert!(
                m::BASE_PARAMETER_EXPRESSIONS[k].starts_with(m::STANDARD_PARAMETERS[b]),
                "{}: base parameter {k} leads with its column's parameter",
                m::NAME
            );
        }
        // The trait's lists are the module's.
        assert_eq!(<m::Model<f64> as Identification<f64, { m::NQ }, { m::NV }, { m::NTH }, { m::NB }>>::BASE_PARAMETERS, &m::BASE_PARAMETERS[..]);
        // f32 works too (the regressor is generic over the scalar).
        let y32 = m::regressor(
            &m::Params::<f64>::default().cast::<f32>(),
            &SVector::<f32, { m::NQ }>::zeros(),
            &SVector::<f32, { m::NV }>::zeros(),
            &SVector::<f32, { m::NV }>::zeros(),
        );
        assert!(y32.iter().all(|x| x.is_finite()));
    }};
}

#[test]
fn paper_regressor_and_base_parameters() {
    check_robot!(paper, 0x9E37_79B9_7F4A_7C15);
}

#[test]
fn offset_base_regressor_and_base_parameters() {
    check_robot!(offset_base, 0xD1B5_4A32_D192_ED03);
}

#[test]
fn arm7_sym_regressor_and_base_parameters() {
    // The 7-DoF arm on its base, 10 links: the regressor beyond the paper's robot.
    check_robot!(arm7_sym, 0x94D0_49BB_1331_11EB);
}
