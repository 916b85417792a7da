// A generated model's functions each have a form that takes the sines and cosines of q's Euler
// angles (`Model::EulerTrig`, after q) instead of computing them: the plant's first stage and
// the controller call that form with the ones their AttitudeFrame already holds, through
// forward_dynamics_in_frame and inverse_dynamics_in_frame (and the other *_in_frame forms). A model type without EulerTrig (a
// hand-written reference model) is called with q alone.
#pragma once

#include <type_traits>

#include "remora/control/kinematics.h"

namespace remora {

/// Whether Model has the forms that take `typename Model::EulerTrig`.
template <class Model, class = void>
struct takes_euler_trig : std::false_type {};
template <class Model>
struct takes_euler_trig<Model, std::void_t<typename Model::EulerTrig>> : std::true_type {};

/// The model's EulerTrig from a frame of the same q (attitude_frame).
template <class Model>
[[nodiscard]] typename Model::EulerTrig euler_trig_of(const AttitudeFrame& f) noexcept {
  return {f.sin_phi, f.cos_phi, f.sin_theta, f.cos_theta, f.sin_psi, f.cos_psi};
}

/// Model::forward_dynamics at q whose attitude_frame is `frame`: through the form that takes the
/// frame's sines and cosines when Model has it, else with q alone.
template <class Model, class Prepared>
void forward_dynamics_in_frame(const Prepared& prepared, const Vector6& q,
                               const AttitudeFrame& frame, const Vector6& qdot,
                               const Eigen::Vector3d& v_c_w,
                               const typename Model::ThrustVector& tau, Vector6* qddot) {
  if constexpr (takes_euler_trig<Model>::value)
    Model::forward_dynamics(prepared, q, euler_trig_of<Model>(frame), qdot, v_c_w, tau, qddot);
  else
    Model::forward_dynamics(prepared, q, qdot, v_c_w, tau, qddot);
}

/// Model::mass_matrix at q whose attitude_frame is `frame`, likewise.
template <class Model, class Prepared>
void mass_matrix_in_frame(const Prepared& prepared, const Vector6& q, const AttitudeFrame& frame,
                          Matrix6* M) {
  if constexpr (takes_euler_trig<Model>::value)
    Model::mass_matrix(prepared, q, euler_trig_of<Model>(frame), M);
  else
    Model::mass_matrix(prepared, q, M);
}

/// Model::bias_vector at q whose attitude_frame is `frame`, likewise.
template <class Model, class Prepared>
void bias_vector_in_frame(const Prepared& prepared, const Vector6& q, const AttitudeFrame& frame,
                          const Vector6& qdot, const Eigen::Vector3d& v_c_w, Vector6* H) {
  if constexpr (takes_euler_trig<Model>::value)
    Model::bias_vector(prepared, q, euler_trig_of<Model>(frame), qdot, v_c_w, H);
  else
    Model::bias_vector(prepared, q, qdot, v_c_w, H);
}

/// Model::inverse_dynamics at q whose attitude_frame is `frame`, likewise.
template <class Model, class Prepared>
void inverse_dynamics_in_frame(const Prepared& prepared, const Vector6& q,
                               const AttitudeFrame& frame, const Vector6& qdot,
                               const Eigen::Vector3d& v_c_w, const Vector6& qddot,
                               Vector6* tau_gen) {
  if constexpr (takes_euler_trig<Model>::value)
    Model::inverse_dynamics(prepared, q, euler_trig_of<Model>(frame), qdot, v_c_w, qddot, tau_gen);
  else
    Model::inverse_dynamics(prepared, q, qdot, v_c_w, qddot, tau_gen);
}

}  // namespace remora
