// A vehicle file of `n` thrusters for the generator's cost: the seed vehicle's body with its
// thrusters replaced by n on a circle of radius 0.1 m, each pushing at 1 rad to its radius and
// alternately up and down (every wrench axis reachable). Used by test_generator_cli and the
// generator benchmark.
#pragma once

#include <cmath>
#include <string>

namespace remora::test {

inline std::string many_thruster_vehicle(const std::string& seed_vehicle, int n) {
  std::string vehicle =
      seed_vehicle.substr(0, seed_vehicle.find("\nthrusters:\n")) + "\nthrusters:\n";
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    vehicle += "  - name: t" + std::to_string(i) + "\n    position: {value: [" +
               std::to_string(0.1 * std::cos(a)) + ", " + std::to_string(0.1 * std::sin(a)) + ", " +
               std::to_string(0.01 * (i % 3)) + "], unit: m}\n    direction: {value: [" +
               std::to_string(std::cos(a + 1)) + ", " + std::to_string(std::sin(a + 1)) + ", " +
               (i % 2 == 0 ? "0.3" : "-0.3") + "]}\n";
  }
  return vehicle;
}

}  // namespace remora::test
