// A closed loop on the model of this project's own vehicle (my_rov.yaml), generated at build time
// by remora_add_vehicle: the ASMC controller (gains of the paper's Table 2) holds a surge command
// of 0.3 m/s for 5 s from rest, in still water, on the plant (RK4 at 1 kHz). The controller's
// model is the plant's (no uncertainty). Exits 1 unless the surge speed is within 0.01 m/s of the
// command at the end.
#include <cmath>
#include <exception>

#include <Eigen/Core>
#include <fmt/format.h>

#include "my_rov/model.hpp"
#include "remora/control/controller.h"
#include "remora/control/kinematics.h"
#include "remora/control/plant.h"

int main() {
  using Model = remora::my_rov::Model;
  constexpr double kCommand = 0.3;     // [m/s] commanded surge speed
  constexpr double kDuration = 5.0;    // [s]
  constexpr double kTolerance = 0.01;  // [m/s]
  try {
    const Model::Params params{};                  // the vehicle file's values
    remora::PlantSettings settings;                // h = 1 ms
    remora::Plant<Model> plant(params, settings);  // at rest at the origin
    remora::SlidingModeController<Model> controller(params, remora::SlidingModeGains::asmc(),
                                                    plant.state().q);
    remora::Vector6 V_d = remora::Vector6::Zero();  // commanded body velocity [u v w p q r]
    V_d(0) = kCommand;
    const Eigen::Vector3d no_current = Eigen::Vector3d::Zero();

    const auto steps = static_cast<long>(std::lround(kDuration / settings.step));
    double sigma_norm = 0.0;
    for (long k = 0; k < steps; ++k) {
      const auto& out = controller.update(plant.state().q, plant.state().qdot, V_d, settings.step);
      sigma_norm = out.sigma.norm();
      (void)plant.step(out.tau, no_current);
    }
    const remora::Vector6 nu = remora::body_velocity(plant.state().q, plant.state().qdot);
    const double u = nu(0);
    fmt::print("{} ({} thrusters), ASMC, surge command {} m/s for {:.1f} s from rest:\n",
               Model::name, Model::num_thrusters, kCommand, plant.time());
    fmt::print("  final surge speed u = {:.5f} m/s (error {:.2e}), |sigma| = {:.3e}\n", u,
               u - kCommand, sigma_norm);
    if (!(std::abs(u - kCommand) <= kTolerance)) {
      fmt::print("FAIL: |u - {}| = {:.4f} m/s > {} m/s\n", kCommand, std::abs(u - kCommand),
                 kTolerance);
      return 1;
    }
    fmt::print("OK: |u - {}| <= {} m/s\n", kCommand, kTolerance);
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "surge_hold: error: {}\n", e.what());
    return 2;
  }
}
