// Random poses for the tests of the kinematics and the controller: positions in [-5, 5] m,
// roll and yaw in [-pi, pi], pitch within 1.2 rad of level (inside the Euler angles' domain,
// away from the singularity at ±pi/2).
#pragma once

#include <random>

#include "remora/control/kinematics.h"

namespace remora::test {

inline constexpr double kMaxAbsTheta = 1.2;  // [rad]

/// q = [x y z phi theta psi], drawn from `rng`.
inline Vector6 random_pose(std::mt19937_64& rng) {
  constexpr double kPi = 3.14159265358979323846;
  std::uniform_real_distribution<double> position(-5.0, 5.0), angle(-kPi, kPi),
      pitch(-kMaxAbsTheta, kMaxAbsTheta);
  Vector6 q;
  q << position(rng), position(rng), position(rng), angle(rng), pitch(rng), angle(rng);
  return q;
}

}  // namespace remora::test
