// The SymPy-derived C of the seed vehicle (tests/bench/sympy/, written by
// tests/bench/sympy_model.py) beside Remora's generated model, as tests/test_sympy_reference.cpp
// and tests/bench/bench_sympy.cpp call them: parameters filled by name from a generated Params,
// the SymPy outputs mapped into Eigen, and forward dynamics by Eigen's LLT on the SymPy M.
//
// RemoraModel is the one place that calls the generated API: adapt it, and only it, when that
// API changes.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

#include "micro_auv/model.hpp"
#include "micro_auv_sympy.h"

namespace remora::sympy_reference {

using Params = remora::micro_auv::Params<double>;
using Vector3 = remora::micro_auv::Vector3<double>;
using Vector6 = remora::micro_auv::Vector6<double>;
using Matrix6 = remora::micro_auv::Matrix6<double>;
using ThrustVector = remora::micro_auv::ThrustVector<double>;
using InputMatrix = remora::micro_auv::InputMatrix<double>;
using AnglesParams = micro_auv_sympy_params_angles;
using VectorsParams = micro_auv_sympy_params_vectors;
static_assert(MICRO_AUV_SYMPY_NUM_THRUSTERS == remora::micro_auv::kNumThrusters,
              "the SymPy C and the generated model have different thrusters");

/// Remora's generated model for one set of parameters.
class RemoraModel {
 public:
  explicit RemoraModel(const Params& p) : p_(p) {}  // prepared once, as the plant holds it
  void dynamics(const Vector6& q, const Vector6& qdot, const Vector3& v_c_w, Matrix6* M, Vector6* H,
                InputMatrix* S) const noexcept {
    remora::micro_auv::dynamics(p_, q, qdot, v_c_w, M, H, S);
  }
  void forward_dynamics(const Vector6& q, const Vector6& qdot, const Vector3& v_c_w,
                        const ThrustVector& tau, Vector6* qddot) const noexcept {
    remora::micro_auv::forward_dynamics(p_, q, qdot, v_c_w, tau, qddot);
  }

 private:
  remora::micro_auv::PreparedParams<double> p_;
};

/// The Params field `name`; throws std::invalid_argument if there is none.
inline double param(const Params& p, std::string_view name) {
  bool found = false;
  double out = 0.0;
  p.for_each([&](std::string_view field, double v) {
    if (field == name) {
      out = v;
      found = true;
    }
  });
  if (!found) throw std::invalid_argument("no Params field named '" + std::string(name) + "'");
  return out;
}

/// A SymPy parameter struct filled by field name from `p`. `<thruster>_alpha` (the paper's
/// thruster angle, eq. 17) is atan2 of the thruster's direction; it throws std::invalid_argument
/// when that direction is not horizontal, which the paper's form cannot express.
template <typename Struct, std::size_t N>
Struct sympy_params(const Params& p, const micro_auv_sympy_field (&fields)[N]) {
  Struct s{};
  for (const micro_auv_sympy_field& f : fields) {
    const std::string_view name(f.name);
    constexpr std::string_view kAlpha = "_alpha";
    double value = 0.0;
    if (name.size() > kAlpha.size() && name.substr(name.size() - kAlpha.size()) == kAlpha) {
      const std::string thruster(name.substr(0, name.size() - kAlpha.size()));
      if (param(p, thruster + "_d_z") != 0.0)
        throw std::invalid_argument("thruster " + thruster + " is not horizontal");
      value = std::atan2(param(p, thruster + "_d_y"), param(p, thruster + "_d_x"));
    } else {
      value = param(p, name);
    }
    *reinterpret_cast<double*>(reinterpret_cast<char*>(&s) + f.offset) = value;
  }
  return s;
}

inline AnglesParams angles_params(const Params& p) {
  return sympy_params<AnglesParams>(p, micro_auv_sympy_params_angles_fields);
}
inline VectorsParams vectors_params(const Params& p) {
  return sympy_params<VectorsParams>(p, micro_auv_sympy_params_vectors_fields);
}

/// The SymPy C's outputs (row-major M and S) in Eigen types.
struct SympyOutputs {
  Eigen::Matrix<double, 6, 6, Eigen::RowMajor> M;
  Vector6 H;
  Eigen::Matrix<double, 6, MICRO_AUV_SYMPY_NUM_THRUSTERS, Eigen::RowMajor> S;
};

/// One of the SymPy C's dynamics functions.
template <typename Struct>
using SympyDynamics = void (*)(const Struct*, const double*, const double*, const double*, double*,
                               double*, double*);

template <typename Struct>
void sympy_dynamics(SympyDynamics<Struct> f, const Struct& p, const Vector6& q, const Vector6& qdot,
                    const Vector3& v_c_w, SympyOutputs* out) noexcept {
  f(&p, q.data(), qdot.data(), v_c_w.data(), out->M.data(), out->H.data(), out->S.data());
}

/// qddot = M^{-1} (S tau - H) with M, H, S from the SymPy C and Eigen's LLT of M (what a SymPy
/// user writes): the reference of the generated forward_dynamics.
template <typename Struct>
void sympy_forward_dynamics(SympyDynamics<Struct> f, const Struct& p, const Vector6& q,
                            const Vector6& qdot, const Vector3& v_c_w, const ThrustVector& tau,
                            SympyOutputs* work, Vector6* qddot) noexcept {
  sympy_dynamics(f, p, q, qdot, v_c_w, work);
  *qddot = work->M.llt().solve(work->S * tau - work->H);
}

}  // namespace remora::sympy_reference
