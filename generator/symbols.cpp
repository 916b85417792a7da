#include "symbols.h"

#include <stdexcept>

namespace remora::gen {

namespace {
constexpr std::array<const char*, 6> kCoordinateNames = {"x", "y", "z", "phi", "theta", "psi"};
}

const GiNaC::realsymbol& ModelSymbols::param(const std::string& name) const {
  const auto it = param_index_.find(name);
  if (it == param_index_.end()) throw std::logic_error("no parameter named '" + name + "'");
  return params[it->second];
}

ModelSymbols make_symbols(const VehicleDescription& vehicle) {
  ModelSymbols s;
  auto record = [&s](const std::string& name, SymbolRole role, int index) {
    if (!s.info_.emplace(name, SymbolInfo{role, index, name}).second)
      throw std::logic_error("duplicate symbol name '" + name + "'");
  };
  for (int i = 0; i < 6; ++i) {
    s.q[i] = GiNaC::realsymbol(kCoordinateNames[i]);
    s.qdot[i] = GiNaC::realsymbol(std::string(kCoordinateNames[i]) + "_dot");
    record(kCoordinateNames[i], SymbolRole::coordinate, i);
    record(std::string(kCoordinateNames[i]) + "_dot", SymbolRole::velocity, i);
    s.qddot[i] = GiNaC::realsymbol(std::string(kCoordinateNames[i]) + "_ddot");
    record(std::string(kCoordinateNames[i]) + "_ddot", SymbolRole::acceleration, i);
  }
  for (std::size_t i = 0; i < vehicle.thrusters.size(); ++i) {
    const std::string name = "tau_" + std::to_string(i);
    s.tau.emplace_back(name);
    s.thruster_names.push_back(vehicle.thrusters[i].name);
    record(name, SymbolRole::thrust, static_cast<int>(i));
  }
  s.table = parameter_table(vehicle);
  for (std::size_t i = 0; i < s.table.size(); ++i) {
    // Parameter names are prefixed so that they can never collide with q, qdot or tau names.
    const std::string name = "p_" + s.table[i].name;
    s.params.emplace_back(name);
    s.param_index_.emplace(s.table[i].name, i);
    record(name, SymbolRole::parameter, static_cast<int>(i));
  }
  return s;
}

GiNaC::matrix column(const std::vector<GiNaC::ex>& entries) {
  GiNaC::matrix m(static_cast<unsigned>(entries.size()), 1);
  for (std::size_t i = 0; i < entries.size(); ++i) m(static_cast<unsigned>(i), 0) = entries[i];
  return m;
}

GiNaC::matrix vector3(const GiNaC::ex& a, const GiNaC::ex& b, const GiNaC::ex& c) {
  return column({a, b, c});
}

}  // namespace remora::gen
