// The symbols of a model: generalized coordinates q, generalized velocities qdot, thrusts tau and
// the vehicle's named runtime parameters. Every physical value stays a symbol, so that one
// generated model serves a perturbed plant and a nominal controller; only structure is fixed.
#pragma once

#include <ginac/ginac.h>

#include <array>
#include <map>
#include <string>
#include <vector>

#include "remora/vehicle_file/vehicle_file.h"

namespace remora::gen {

/// What a symbol stands for; the printer maps it to C++ text.
enum class SymbolRole { coordinate, velocity, acceleration, thrust, parameter };

struct SymbolInfo {
  SymbolRole role;
  int index;         // position in q, qdot, tau, or in the parameter table
  std::string name;  // unique, deterministic name ("phi", "phi_dot", "tau_2", "m", ...)
};

struct ModelSymbols {
  // q = [x y z phi theta psi] (equations.md §1). In H, T and the damping these velocity symbols
  // stand for the relative velocity qdot_r = qdot - v_c (equations.md §3, paper eq. 28).
  std::array<GiNaC::realsymbol, 6> q;
  std::array<GiNaC::realsymbol, 6> qdot;
  std::array<GiNaC::realsymbol, 6> qddot;  // accelerations, inputs of inverse dynamics
  std::vector<GiNaC::realsymbol> tau;
  std::vector<std::string> thruster_names;  // tau_i belongs to thruster_names[i]
  std::vector<GiNaC::realsymbol> params;    // in parameter_table() order
  std::vector<Parameter> table;

  /// The parameter symbol of a given name; throws if the table has no such name.
  const GiNaC::realsymbol& param(const std::string& name) const;
  /// Role and index of every symbol, keyed by its unique name.
  const std::map<std::string, SymbolInfo>& info() const { return info_; }

  std::map<std::string, SymbolInfo> info_;
  std::map<std::string, std::size_t> param_index_;
};

ModelSymbols make_symbols(const VehicleDescription& vehicle);

/// GiNaC matrix helpers used across the derivation.
GiNaC::matrix column(const std::vector<GiNaC::ex>& entries);
GiNaC::matrix vector3(const GiNaC::ex& a, const GiNaC::ex& b, const GiNaC::ex& c);

}  // namespace remora::gen
