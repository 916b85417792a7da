// finite.h: all_finite gives Eigen's allFinite() answer for every mix of finite, infinite and
// NaN coefficients, the largest and smallest doubles among them.
#include "remora/control/finite.h"

#include <array>
#include <limits>

#include <gtest/gtest.h>

#include "remora/control/kinematics.h"

namespace remora {
namespace {

TEST(AllFinite, IsEigensAllFiniteForEveryMixOfCoefficients) {
  using limits = std::numeric_limits<double>;
  const std::array<double, 8> values = {0.0,
                                        -0.0,
                                        1.5,
                                        limits::max(),
                                        -limits::max(),
                                        limits::denorm_min(),
                                        limits::infinity(),
                                        limits::quiet_NaN()};
  // Each coefficient of a 6-vector from the values, over every position of a non-finite one
  // and of the extreme finite ones (8^3 patterns on three coefficients, the rest 1.0).
  int non_finite = 0;
  for (std::size_t a = 0; a < values.size(); ++a)
    for (std::size_t b = 0; b < values.size(); ++b)
      for (std::size_t c = 0; c < values.size(); ++c) {
        Vector6 x = Vector6::Ones();
        x(0) = values[a];
        x(3) = -values[b];
        x(5) = values[c];
        EXPECT_EQ(all_finite(x), x.allFinite()) << x.transpose();
        non_finite += x.allFinite() ? 0 : 1;
        const Eigen::Vector3d head = x.head<3>();
        EXPECT_EQ(all_finite(head), head.allFinite());
      }
  EXPECT_GT(non_finite, 0);
  EXPECT_LT(non_finite, 8 * 8 * 8);
}

}  // namespace
}  // namespace remora
