// The generated functions never allocate (after Pinocchio's
// Eigen::internal::set_is_malloc_allowed(false) tests).
//
// Built with EIGEN_RUNTIME_NO_MALLOC (target_compile_definitions), so every Eigen heap allocation
// checks is_malloc_allowed() through eigen_assert. eigen_assert is redefined below, before any
// include, to throw: the check is then active in Release builds too (NDEBUG disables only
// Eigen's default assert) and a violation is an exception the test can observe. The generated
// headers are compiled in this translation unit (REMORA_*_NO_EXTERN_TEMPLATES, also set by CMake)
// so the code under test is built with these definitions, not the library's copy.
//
// The generated functions are noexcept: an allocation inside one of them would throw through
// noexcept and std::terminate the test binary — a loud failure (ctest reports it), not a pass.
#define eigen_assert(x)                     \
  do {                                      \
    if (!(x)) throw std::runtime_error(#x); \
  } while (false)

#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include <Eigen/Core>

#if !defined(EIGEN_RUNTIME_NO_MALLOC)
#error "test_no_allocation must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif
#if !defined(REMORA_MICRO_AUV_NO_EXTERN_TEMPLATES) ||  \
    !defined(REMORA_TILTED_AUV_NO_EXTERN_TEMPLATES) || \
    !defined(REMORA_BLUEROV2_HEAVY_NO_EXTERN_TEMPLATES)
#error "test_no_allocation must instantiate the generated templates itself"
#endif

#include "test_support.h"

namespace remora::test {
namespace {

/// Forbids Eigen heap allocation for its lifetime (and re-allows it on exit, also on a throw).
class NoMallocScope {
 public:
  NoMallocScope() { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoMallocScope() { Eigen::internal::set_is_malloc_allowed(true); }
  NoMallocScope(const NoMallocScope&) = delete;
  NoMallocScope& operator=(const NoMallocScope&) = delete;
};

// The guard itself works: a dynamic-size matrix under it is caught, and outside it is not.
TEST(NoAllocation, GuardCatchesADeliberateDynamicAllocation) {
  const auto allocate = [] {
    NoMallocScope guard;
    Eigen::MatrixXd m(3, 3);  // heap allocation
    m.setZero();
    return m.sum();
  };
  EXPECT_THROW(allocate(), std::runtime_error);
  EXPECT_TRUE(Eigen::internal::is_malloc_allowed()) << "the guard did not restore the flag";
  EXPECT_NO_THROW({
    Eigen::MatrixXd m(3, 3);
    m.setZero();
  });
}

template <typename Vehicle>
class NoAllocation : public ::testing::Test {};
TYPED_TEST_SUITE(NoAllocation, AllVehicles, VehicleName);

TYPED_TEST(NoAllocation, GeneratedFunctionsDoNotAllocate) {
  using V = TypeParam;
  using Model = typename V::Model;
  const typename V::Params p{};
  RandomStateGenerator rng;  // draws outside the guard
  for (int k = 0; k < 20; ++k) {
    const auto s = rng.template State<V::kNumThrusters>();
    // NaN until written: the finiteness check below also shows that every output was written.
    constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
    Matrix6 M = Matrix6::Constant(kUnset);
    Vector6 H = Vector6::Constant(kUnset), qddot = Vector6::Constant(kUnset);
    typename V::InputMatrix S = V::InputMatrix::Constant(kUnset);
    const typename V::ThrustVector tau = s.tau;
    double energy = 0.0;

    EXPECT_NO_THROW({
      NoMallocScope guard;
      Model::mass_matrix(p, s.q, &M);
      Model::bias_vector(p, s.q, s.qdot, s.v_c_w, &H);
      Model::input_matrix(p, s.q, &S);
      Model::dynamics(p, s.q, s.qdot, s.v_c_w, &M, &H, &S);
      Model::dynamics(p, s.q, s.qdot, s.v_c_w, nullptr, &H, nullptr);
      Model::forward_dynamics(p, s.q, s.qdot, s.v_c_w, tau, &qddot);
      energy = Model::kinetic_energy(p, s.q, s.qdot, s.v_c_w) + Model::potential_energy(p, s.q);
    }) << V::kName
       << " sample " << k;
    EXPECT_TRUE(M.allFinite() && H.allFinite() && S.allFinite() && qddot.allFinite() &&
                std::isfinite(energy));
  }
}

// The same through the namespace-level functions (the Model struct only forwards to them).
TEST(NoAllocation, NamespaceFunctionsDoNotAllocate) {
  RandomStateGenerator rng;
  const auto a = rng.State<micro_auv::kNumThrusters>();
  const auto b = rng.State<tilted_auv::kNumThrusters>();
  const auto c = rng.State<bluerov2_heavy::kNumThrusters>();
  const micro_auv::PreparedParams<double> pa{};
  const tilted_auv::PreparedParams<double> pb{};
  const bluerov2_heavy::PreparedParams<double> pc{};
  Matrix6 M;
  Vector6 H, qddot;
  micro_auv::InputMatrix<double> Sa;
  tilted_auv::InputMatrix<double> Sb;
  bluerov2_heavy::InputMatrix<double> Sc;
  const micro_auv::ThrustVector<double> tau_a = a.tau;
  const tilted_auv::ThrustVector<double> tau_b = b.tau;
  const bluerov2_heavy::ThrustVector<double> tau_c = c.tau;
  EXPECT_NO_THROW({
    NoMallocScope guard;
    micro_auv::mass_matrix(pa, a.q, &M);
    micro_auv::bias_vector(pa, a.q, a.qdot, a.v_c_w, &H);
    micro_auv::input_matrix(pa, a.q, &Sa);
    micro_auv::dynamics(pa, a.q, a.qdot, a.v_c_w, &M, &H, &Sa);
    micro_auv::forward_dynamics(pa, a.q, a.qdot, a.v_c_w, tau_a, &qddot);
    static_cast<void>(micro_auv::kinetic_energy(pa, a.q, a.qdot, a.v_c_w));
    static_cast<void>(micro_auv::potential_energy(pa, a.q));
    tilted_auv::mass_matrix(pb, b.q, &M);
    tilted_auv::bias_vector(pb, b.q, b.qdot, b.v_c_w, &H);
    tilted_auv::input_matrix(pb, b.q, &Sb);
    tilted_auv::dynamics(pb, b.q, b.qdot, b.v_c_w, &M, &H, &Sb);
    tilted_auv::forward_dynamics(pb, b.q, b.qdot, b.v_c_w, tau_b, &qddot);
    static_cast<void>(tilted_auv::kinetic_energy(pb, b.q, b.qdot, b.v_c_w));
    static_cast<void>(tilted_auv::potential_energy(pb, b.q));
    bluerov2_heavy::mass_matrix(pc, c.q, &M);
    bluerov2_heavy::bias_vector(pc, c.q, c.qdot, c.v_c_w, &H);
    bluerov2_heavy::input_matrix(pc, c.q, &Sc);
    bluerov2_heavy::dynamics(pc, c.q, c.qdot, c.v_c_w, &M, &H, &Sc);
    bluerov2_heavy::forward_dynamics(pc, c.q, c.qdot, c.v_c_w, tau_c, &qddot);
    static_cast<void>(bluerov2_heavy::kinetic_energy(pc, c.q, c.qdot, c.v_c_w));
    static_cast<void>(bluerov2_heavy::potential_energy(pc, c.q));
  });
}

}  // namespace
}  // namespace remora::test
