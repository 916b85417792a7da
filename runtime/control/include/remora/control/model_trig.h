// A generated model's functions each have a form that takes the sines and cosines of q's Euler
// angles (`Model::EulerTrig`, after q) instead of computing them: the plant's first stage and
// the controller call that form with the ones their AttitudeFrame already holds. A model type
// without EulerTrig (a hand-written reference model) is called with q alone.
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

}  // namespace remora
