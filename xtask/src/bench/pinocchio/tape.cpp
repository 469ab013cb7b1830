// The code-generation half of the Pinocchio bench: CppAD tapes of Pinocchio's algorithms, compiled to C by CppADCodeGen.

#include "tape.hpp"

#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include <functional>

using CGD = CppAD::cg::CG<double>;
using ADS = CppAD::AD<CGD>;
using ADModel = pinocchio::ModelTpl<ADS>;
using ADData = pinocchio::DataTpl<ADS>;
using ADVec = Eigen::Matrix<ADS, Eigen::Dynamic, 1>;

// Tapes `build` (X -> Y) with CppAD, optimises the tape, writes the C source into `dir` and compiles it.
static Generated generate(
  const std::string & name, const std::string & dir, Eigen::Index nx, Eigen::Index ny,
  const std::function<void(const ADVec &, ADVec &)> & build)
{
  ADVec X = ADVec::Zero(nx);
  CppAD::Independent(X);
  ADVec Y(ny);
  build(X, Y);
  CppAD::ADFun<CGD> adfun;
  adfun.Dependent(X, Y);
  adfun.optimize("no_compare_op");
  CppAD::cg::ModelCSourceGen<double> cgen(adfun, name);
  cgen.setCreateForwardZero(true);
  CppAD::cg::ModelLibraryCSourceGen<double> libcgen(cgen);
  CppAD::cg::DynamicModelLibraryProcessor<double> proc(libcgen, dir + "/lib_" + name);
  CppAD::cg::GccCompiler<double> compiler("/usr/bin/gcc");
  compiler.setCompileFlags({"-O3", "-march=x86-64"});
  compiler.setCompileLibFlags({"-O3", "-march=x86-64", "-shared", "-rdynamic"});
  compiler.setTemporaryFolder(dir + "/tmp_" + name);
  compiler.setSourcesFolder(dir + "/src_" + name);
  compiler.setSaveToDiskFirst(true);
  Generated g;
  g.lib = proc.createDynamicLibrary(compiler, true);
  g.fun = g.lib->model(name);
  g.source = dir + "/src_" + name + "/" + name + "_forward_zero.c";
  return g;
}

std::vector<std::pair<std::string, Generated>> generate_all(const pinocchio::Model & model, const std::string & dir)
{
  const Eigen::Index nq = model.nq, nv = model.nv;
  const ADModel ad_model = model.cast<ADS>();
  std::vector<std::pair<std::string, Generated>> gens;
  {
    gens.emplace_back("M", generate("crba", dir, nq, nv * (nv + 1) / 2, [&](const ADVec & X, ADVec & Y) {
      ADData d(ad_model);
      pinocchio::crba(ad_model, d, X, pinocchio::Convention::WORLD);
      Eigen::Index k = 0;
      for (Eigen::Index i = 0; i < nv; ++i)
        for (Eigen::Index j = i; j < nv; ++j)
          Y[k++] = d.M(i, j);
    }));
    gens.emplace_back("C", generate("coriolis", dir, nq + nv, nv * nv, [&](const ADVec & X, ADVec & Y) {
      ADData d(ad_model);
      pinocchio::computeCoriolisMatrix(ad_model, d, X.head(nq), X.tail(nv));
      for (Eigen::Index i = 0; i < nv; ++i)
        for (Eigen::Index j = 0; j < nv; ++j)
          Y[i * nv + j] = d.C(i, j);
    }));
    gens.emplace_back("G", generate("gravity", dir, nq, nv, [&](const ADVec & X, ADVec & Y) {
      ADData d(ad_model);
      Y = pinocchio::computeGeneralizedGravity(ad_model, d, X);
    }));
    gens.emplace_back("bias", generate("rnea", dir, nq + nv, nv, [&](const ADVec & X, ADVec & Y) {
      ADData d(ad_model);
      const ADVec a = ADVec::Zero(nv);
      Y = pinocchio::rnea(ad_model, d, X.head(nq), X.tail(nv), a);
    }));
  }
  return gens;
}
