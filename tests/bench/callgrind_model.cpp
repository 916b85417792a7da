// Instruction counts of the generated model, which the machine's load does not change: 1000 calls
// each of dynamics, forward_dynamics and inverse_dynamics of the seed vehicle at a moving state,
// each through a non-inlined wrapper so that callgrind reports it (inclusive of sincos). Not part
// of the build; docs/performance.md gives the commands:
//   g++ -std=c++17 -O2 -DNDEBUG -Igenerated -I/usr/include/eigen3 \
//       tests/bench/callgrind_model.cpp -o /tmp/callgrind_model
//   valgrind --tool=callgrind --callgrind-out-file=/tmp/model.cg /tmp/callgrind_model
//   callgrind_annotate --inclusive=yes /tmp/model.cg | grep call_
#define REMORA_MICRO_AUV_NO_EXTERN_TEMPLATES  // header only: no library to link
#include "micro_auv/model.hpp"

namespace auv = remora::micro_auv;
using Prepared = auv::PreparedParams<double>;

__attribute__((noinline)) void call_dynamics(const Prepared& p, const auv::Vector6<double>& q,
                                             const auv::Vector6<double>& qdot,
                                             const auv::Vector3<double>& v_c_w,
                                             auv::Matrix6<double>* M, auv::Vector6<double>* H,
                                             auv::InputMatrix<double>* S) {
  auv::dynamics(p, q, qdot, v_c_w, M, H, S);
}
__attribute__((noinline)) void call_forward_dynamics(const Prepared& p,
                                                     const auv::Vector6<double>& q,
                                                     const auv::Vector6<double>& qdot,
                                                     const auv::Vector3<double>& v_c_w,
                                                     const auv::ThrustVector<double>& tau,
                                                     auv::Vector6<double>* qddot) {
  auv::forward_dynamics(p, q, qdot, v_c_w, tau, qddot);
}
__attribute__((noinline)) void call_inverse_dynamics(const Prepared& p,
                                                     const auv::Vector6<double>& q,
                                                     const auv::Vector6<double>& qdot,
                                                     const auv::Vector3<double>& v_c_w,
                                                     const auv::Vector6<double>& qddot,
                                                     auv::Vector6<double>* tau_gen) {
  auv::inverse_dynamics(p, q, qdot, v_c_w, qddot, tau_gen);
}

int main(int argc, char**) {
  const Prepared p{};
  auv::Vector6<double> q, qdot, qddot, H, tau_gen;
  auv::Vector3<double> v_c_w;
  auv::ThrustVector<double> tau;
  q << 0.3, -0.2, 1.1, 0.12 * argc, -0.25, 0.7;  // argc: not a compile-time constant
  qdot << 0.4, -0.1, 0.05, 0.08, -0.03, 0.2;
  v_c_w << 0.5, 0.5, 0.0;
  tau << 1.0, 0.8, -0.3, 0.2, 0.25, -0.1;
  auv::Matrix6<double> M;
  auv::InputMatrix<double> S;
  double sink = 0.0;
  for (int i = 0; i < 1000; ++i) {
    q(3) += 1e-6;
    call_dynamics(p, q, qdot, v_c_w, &M, &H, &S);
    sink += M(0, 0) + H(5) + S(0, 0);
  }
  for (int i = 0; i < 1000; ++i) {
    q(3) += 1e-6;
    call_forward_dynamics(p, q, qdot, v_c_w, tau, &qddot);
    sink += qddot(5);
  }
  for (int i = 0; i < 1000; ++i) {
    q(3) += 1e-6;
    call_inverse_dynamics(p, q, qdot, v_c_w, qddot, &tau_gen);
    sink += tau_gen(5);
  }
  return sink > 1e300 ? 1 : 0;
}
