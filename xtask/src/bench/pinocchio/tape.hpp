// The interface between the two halves of the Pinocchio bench: what tape.cpp generates for bench.cpp to time.
#pragma once

#include <pinocchio/codegen/cppadcg.hpp>

#include <pinocchio/multibody.hpp>

#include <memory>
#include <string>
#include <utility>
#include <vector>

// One code-generated function: the compiled library, its model and the path of its forward-zero C source.
struct Generated
{
  std::unique_ptr<CppAD::cg::DynamicLib<double>> lib;
  std::unique_ptr<CppAD::cg::GenericModel<double>> fun;
  std::string source;
};

// M (crba, upper triangle row by row), C (computeCoriolisMatrix, row-major), G (computeGeneralizedGravity) and
// C v + G (rnea with a = 0), in that order, keyed "M", "C", "G", "bias"; inputs q, or (q, v) for C and bias.
// Sources and libraries go to `dir`. Throws on a CppADCodeGen or compiler failure.
std::vector<std::pair<std::string, Generated>> generate_all(const pinocchio::Model & model, const std::string & dir);
