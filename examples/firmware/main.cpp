// The generated micro-AUV model on a Cortex-M4F: forward dynamics (and M, H, S for a
// model-based controller) in single precision, no heap, no exceptions. A tiny freestanding
// program: the inputs are volatile (a debugger or a sensor task writes them), so the compiler
// cannot evaluate the model at compile time; the results go to volatile outputs.
// Built by .ci/firmware (see docs/firmware.md): arm-none-eabi-g++ -mcpu=cortex-m4
// -mfpu=fpv4-sp-d16 -mfloat-abi=hard -fno-exceptions -fno-rtti -O2.
#include "micro_auv/model.hpp"

namespace auv = remora::micro_auv;

// q [m, rad], qdot [m/s, rad/s], v_c (world frame) [m/s], tau [N] (s1 s2 s3 d1 d2 d3).
volatile float g_q[6] = {0.0f, 0.0f, 0.5f, 0.1f, 0.2f, 0.3f};
volatile float g_qdot[6] = {0.5f, 0.0f, 0.0f, 0.0f, 0.0f, 0.1f};
volatile float g_vc[3] = {0.1f, -0.05f, 0.0f};
volatile float g_tau[auv::kNumThrusters] = {1.0f, 1.0f, 0.5f, -0.2f, -0.2f, 0.1f};
volatile float g_qddot[6];
volatile float g_M00, g_H5, g_S00;
volatile unsigned g_evaluations;

namespace {

// The vehicle file's values and what derives from them, prepared once by the static constructors
// (startup.cpp runs them).
const auv::PreparedParams<float> kParams{};

// Not inlined, so that arm-none-eabi-nm reports each one's code size.
[[gnu::noinline]] void evaluate_forward_dynamics(const auv::Vector6<float>& q,
                                                 const auv::Vector6<float>& qdot,
                                                 const auv::Vector3<float>& vc,
                                                 const auv::ThrustVector<float>& tau,
                                                 auv::Vector6<float>* qddot) {
  auv::forward_dynamics(kParams, q, qdot, vc, tau, qddot);
}

[[gnu::noinline]] void evaluate_dynamics(const auv::Vector6<float>& q,
                                         const auv::Vector6<float>& qdot,
                                         const auv::Vector3<float>& vc, auv::Matrix6<float>* M,
                                         auv::Vector6<float>* H, auv::InputMatrix<float>* S) {
  auv::dynamics(kParams, q, qdot, vc, M, H, S);
}

}  // namespace

// Called by Reset_Handler (startup.cpp) once RAM and the FPU are ready.
extern "C" [[noreturn]] void firmware_main() {
  for (;;) {
    auv::Vector6<float> q, qdot, qddot, H;
    auv::Vector3<float> vc;
    auv::ThrustVector<float> tau;
    auv::Matrix6<float> M;
    auv::InputMatrix<float> S;
    for (int i = 0; i < 6; ++i) {
      q(i) = g_q[i];
      qdot(i) = g_qdot[i];
    }
    for (int i = 0; i < 3; ++i) vc(i) = g_vc[i];
    for (int i = 0; i < auv::kNumThrusters; ++i) tau(i) = g_tau[i];
    evaluate_forward_dynamics(q, qdot, vc, tau, &qddot);
    evaluate_dynamics(q, qdot, vc, &M, &H, &S);
    for (int i = 0; i < 6; ++i) g_qddot[i] = qddot(i);
    g_M00 = M(0, 0);
    g_H5 = H(5);
    g_S00 = S(0, 0);
    g_evaluations = g_evaluations + 1;
  }
}
