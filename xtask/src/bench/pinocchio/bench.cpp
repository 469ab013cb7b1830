// Pinocchio's side of `cargo xtask bench --against pinocchio`: its code-generated and generic M, C, G, C v + G and ABA.
//
// Usage: bench URDF GRAVITY SAMPLES SAMPLE_US WORKDIR JOINTS STATE
//   URDF      the description as our loader resolved it (fixed joints lumped, locks applied), written by xtask
//   JOINTS    comma-separated joint names in our full-tree order after (x, y, theta): right wheel, left
//             wheel, then the arm coordinates
//   STATE     comma-separated check state in that order, (x, y, theta, phi_R, phi_L, q_r)
//   WORKDIR   where CppADCodeGen writes and compiles its C sources (under target/)
// Once its code is generated and compiled, prints one JSON line on stdout: nv, the mass matrix at STATE in our
// full-tree coordinates and ordering, and the path of each term's generated C source. Then, for every line read
// from stdin, one timing round: a JSON line with per term the median time of the generated and the generic
// function (ns). The program ends at the end of its input.
//
// The root joint is Pinocchio's planar joint: q = (x, y, cos theta, sin theta), v = (u_x, u_y, omega) with u the
// base origin's velocity in the base frame (ours is (xdot, ydot) in the world). The mass matrix is therefore
// mapped with v = Q qd_f, Q = blockdiag(R(theta)^T, 1, I): M_f = Q^T M_pin Q, then permuted into our order.
// Generated functions are taped with CppAD on Pinocchio's own algorithms (crba, computeCoriolisMatrix,
// computeGeneralizedGravity, rnea with a = 0) and compiled by CppADCodeGen's GccCompiler with -O3 -march=x86-64;
// generic functions are Pinocchio's templates instantiated in double, compiled with the same flags (this file;
// the taping in tape.cpp runs once and is compiled with -O1 to keep the build short).

#include "tape.hpp"

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using Model = pinocchio::Model;
using Data = pinocchio::Data;
using VectorXd = Eigen::VectorXd;

// Keeps the compiler from discarding a computed result.
template<class T>
static inline void keep(T const & x)
{
  asm volatile("" : : "g"(&x) : "memory");
}

// Median per-call time in ns, as the Rust harness measures: calibrate the batch to one sample, then `samples`
// batches, sample s on input s % n.
static double median_ns(int samples, double sample_ns, int n, const std::function<void(int)> & f)
{
  using clk = std::chrono::steady_clock;
  std::uint64_t iters = 1;
  for (;;)
  {
    auto t = clk::now();
    for (std::uint64_t i = 0; i < iters; ++i)
      f(0);
    double el = std::chrono::duration<double, std::nano>(clk::now() - t).count();
    if (el >= sample_ns || iters >= (1ull << 30))
      break;
    iters *= 2;
  }
  std::vector<double> per;
  for (int s = 0; s < samples; ++s)
  {
    int k = s % n;
    auto t = clk::now();
    for (std::uint64_t i = 0; i < iters; ++i)
      f(k);
    per.push_back(std::chrono::duration<double, std::nano>(clk::now() - t).count() / double(iters));
  }
  std::sort(per.begin(), per.end());
  return per[per.size() / 2];
}

static std::vector<std::string> split(const std::string & s)
{
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    out.push_back(item);
  return out;
}

// A deterministic generator (xorshift64), uniform in [lo, hi).
struct Rng
{
  std::uint64_t x;
  double uniform(double lo, double hi)
  {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    return lo + (hi - lo) * double(x >> 11) / double(1ull << 53);
  }
};

int main(int argc, char ** argv)
{
  if (argc != 8)
  {
    std::cerr << "usage: bench URDF GRAVITY SAMPLES SAMPLE_US WORKDIR JOINTS STATE\n";
    return 2;
  }
  const std::string urdf = argv[1];
  const double gravity = std::stod(argv[2]);
  const int samples = std::stoi(argv[3]);
  const double sample_ns = 1000.0 * std::stod(argv[4]);
  const std::string dir = argv[5];
  const std::vector<std::string> joints = split(argv[6]);
  std::vector<double> state;
  for (const auto & v : split(argv[7]))
    state.push_back(std::stod(v));

  Model model;
  try
  {
    pinocchio::urdf::buildModel(urdf, pinocchio::JointModelPlanar(), model);
  }
  catch (const std::exception & e)
  {
    std::cerr << urdf << ": Pinocchio cannot load the URDF: " << e.what() << "\n";
    return 1;
  }
  model.gravity.linear(Eigen::Vector3d(0, 0, -gravity));
  const int nf = 3 + int(joints.size());
  if (model.nv != nf || int(state.size()) != nf)
  {
    std::cerr << urdf << ": Pinocchio's model has nv = " << model.nv << ", expected " << nf
              << " (planar root + " << joints.size() << " joints), state has " << state.size() << " values\n";
    return 1;
  }
  // Our full-tree coordinate k >= 3 is Pinocchio's joint `jid[k]`, velocity index `vidx[k]`.
  std::vector<int> vidx(nf), qidx(nf), qn(nf);
  for (int k = 0; k < 3; ++k)
    vidx[k] = k;
  for (int k = 3; k < nf; ++k)
  {
    const std::string & name = joints[k - 3];
    if (!model.existJointName(name))
    {
      std::cerr << urdf << ": joint '" << name << "' is not in Pinocchio's model\n";
      return 1;
    }
    const auto jid = model.getJointId(name);
    vidx[k] = model.idx_vs[jid];
    qidx[k] = model.idx_qs[jid];
    qn[k] = model.nqs[jid];
  }
  // Pinocchio's configuration of one of our full-tree states.
  auto to_q = [&](const std::vector<double> & s) {
    VectorXd q = VectorXd::Zero(model.nq);
    q[0] = s[0];
    q[1] = s[1];
    q[2] = std::cos(s[2]);
    q[3] = std::sin(s[2]);
    for (int k = 3; k < nf; ++k)
    {
      if (qn[k] == 2)
      {
        q[qidx[k]] = std::cos(s[k]);
        q[qidx[k] + 1] = std::sin(s[k]);
      }
      else
        q[qidx[k]] = s[k];
    }
    return q;
  };

  // The cross-check: M at STATE by the generic CRBA, in our coordinates and order.
  Data data(model);
  const VectorXd q0 = to_q(state);
  pinocchio::crba(model, data, q0, pinocchio::Convention::WORLD);
  data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(nf, nf);
  const double c = std::cos(state[2]), s = std::sin(state[2]);
  // v_pin = Q qd_f: (u_x, u_y) = R^T (xdot, ydot), the rest permuted.
  Q(vidx[0], 0) = c;
  Q(vidx[0], 1) = s;
  Q(vidx[1], 0) = -s;
  Q(vidx[1], 1) = c;
  for (int k = 2; k < nf; ++k)
    Q(vidx[k], k) = 1.0;
  const Eigen::MatrixXd m_f = Q.transpose() * data.M * Q;

  // Random inputs: 64 states, q as above, v and tau in [-1, 1).
  const int n_inputs = 64;
  Rng rng{0x9E3779B97F4A7C15ull};
  std::vector<VectorXd> qs, vs, xs_q, xs_qv;
  for (int i = 0; i < n_inputs; ++i)
  {
    std::vector<double> st(nf);
    st[0] = rng.uniform(-3, 3);
    st[1] = rng.uniform(-3, 3);
    for (int k = 2; k < nf; ++k)
      st[k] = rng.uniform(-1.5, 1.5);
    VectorXd q = to_q(st);
    VectorXd v(model.nv);
    for (int k = 0; k < model.nv; ++k)
      v[k] = rng.uniform(-1, 1);
    VectorXd qv(model.nq + model.nv);
    qv << q, v;
    qs.push_back(q);
    vs.push_back(v);
    xs_q.push_back(q);
    xs_qv.push_back(qv);
  }

  const Eigen::Index nq = model.nq, nv = model.nv;
  std::vector<std::pair<std::string, Generated>> gens;
  try
  {
    gens = generate_all(model, dir);
  }
  catch (const std::exception & e)
  {
    std::cerr << dir << ": CppADCodeGen failed to generate or compile: " << e.what() << "\n";
    return 1;
  }

  // The generated crba must reproduce the generic one at STATE, or its timing is not of the same function.
  {
    std::vector<double> y(nv * (nv + 1) / 2);
    gens[0].second.fun->ForwardZero(
      CppAD::cg::ArrayView<const double>(q0.data(), size_t(nq)), CppAD::cg::ArrayView<double>(y.data(), y.size()));
    double worst = 0;
    Eigen::Index k = 0;
    for (Eigen::Index i = 0; i < nv; ++i)
      for (Eigen::Index j = i; j < nv; ++j)
        worst = std::max(worst, std::abs(y[k++] - data.M(i, j)));
    if (worst > 1e-9 * (1.0 + data.M.cwiseAbs().maxCoeff()))
    {
      std::cerr << dir << ": generated crba differs from the generic one by " << worst << "\n";
      return 1;
    }
  }

  // The ready line: the model's size, M_f at the check state and the generated sources. Then one timing
  // round per line read from stdin, so that the caller can interleave these rounds with its own timing
  // (a slow phase of the machine then touches both sides of a round); end of input ends the program.
  {
    std::ostringstream out;
    out.precision(17);
    out << "{\"nv\":" << nv << ",\"nq\":" << nq << ",\"m_full\":[";
    for (int i = 0; i < nf; ++i)
      for (int j = 0; j < nf; ++j)
        out << (i + j ? "," : "") << m_f(i, j);
    out << "],\"sources\":{";
    for (std::size_t g = 0; g < gens.size(); ++g)
      out << (g ? "," : "") << "\"" << gens[g].first << "\":\"" << gens[g].second.source << "\"";
    out << "}}";
    std::cout << out.str() << std::endl;
  }
  std::string request;
  while (std::getline(std::cin, request))
  {
    std::ostringstream out;
    out.precision(17);
    out << "{\"terms\":{";
    for (std::size_t g = 0; g < gens.size(); ++g)
    {
      auto & gen = gens[g].second;
      std::vector<double> y(gen.fun->Range());
      const bool with_v = gens[g].first == "C" || gens[g].first == "bias";
      const auto & xs = with_v ? xs_qv : xs_q;
      const double t_gen = median_ns(samples, sample_ns, n_inputs, [&](int k) {
        gen.fun->ForwardZero(
          CppAD::cg::ArrayView<const double>(xs[k].data(), size_t(xs[k].size())),
          CppAD::cg::ArrayView<double>(y.data(), y.size()));
        keep(y[0]);
      });
      double t_lib = 0;
      const VectorXd zero = VectorXd::Zero(nv);
      if (gens[g].first == "M")
        t_lib = median_ns(samples, sample_ns, n_inputs, [&](int k) {
          pinocchio::crba(model, data, qs[k], pinocchio::Convention::WORLD);
          keep(data.M(0, 0));
        });
      else if (gens[g].first == "C")
        t_lib = median_ns(samples, sample_ns, n_inputs, [&](int k) {
          pinocchio::computeCoriolisMatrix(model, data, qs[k], vs[k]);
          keep(data.C(0, 0));
        });
      else if (gens[g].first == "G")
        t_lib = median_ns(samples, sample_ns, n_inputs, [&](int k) {
          pinocchio::computeGeneralizedGravity(model, data, qs[k]);
          keep(data.g[0]);
        });
      else
        t_lib = median_ns(samples, sample_ns, n_inputs, [&](int k) {
          pinocchio::rnea(model, data, qs[k], vs[k], zero);
          keep(data.tau[0]);
        });
      out << (g ? "," : "") << "\"" << gens[g].first << "\":{\"generated_ns\":" << t_gen
          << ",\"generic_ns\":" << t_lib << "}";
    }
    const double t_aba = median_ns(samples, sample_ns, n_inputs, [&](int k) {
      pinocchio::aba(model, data, qs[k], vs[k], vs[(k + 1) % n_inputs], pinocchio::Convention::WORLD);
      keep(data.ddq[0]);
    });
    out << ",\"ABA\":{\"generic_ns\":" << t_aba << "}}}";
    std::cout << out.str() << std::endl;
  }
  return 0;
}
