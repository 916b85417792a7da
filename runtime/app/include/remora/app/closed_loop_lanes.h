// Several closed loops at once, their plants' substeps in the lanes of one SIMD batch
// (docs/performance.md, "Campaigns on SIMD lanes"): each lane is one run — its scenario, its
// draw, its controller, guidance, current, indicators and files, stepped as ClosedLoop steps
// it — and the lanes' exponential RK4 substeps run together (LaneSubsteps). A lane whose run
// ends (diverged, warned, finished) is refilled with the next scenario. Every run's result and
// files are those of run_closed_loop bit for bit (tests/test_closed_loop_lanes.cpp).
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "remora/app/closed_loop.h"
#include "remora/control/lane_substep.h"

namespace remora {

/// The exponential RK4 substeps of lanes() plants at once: an engine compiled for one SIMD
/// architecture (make_lane_substeps).
template <class Model>
class LaneSubsteps {
 public:
  static constexpr int kThrusters = Model::num_thrusters;
  virtual ~LaneSubsteps() = default;
  /// The number of plants it steps together.
  virtual std::size_t lanes() const noexcept = 0;
  /// The parameters of the plant in lane `lane`.
  virtual void set_params(std::size_t lane, const typename Model::Params& params) = 0;
  /// One substep of every lane: in[i] to out[i], lanes() each.
  virtual void run(const LaneSubstepInput<kThrusters>* in, LaneSubstepOutput* out) = 0;
};

/// The engine of the best SIMD architecture this build has for Model and this processor runs
/// (AVX2: 4 lanes), or null: none (the runs then go one at a time). Defined for the built-in
/// vehicles (lanes_avx2.cpp).
template <class Model>
std::unique_ptr<LaneSubsteps<Model>> make_lane_substeps();

/// One run in a lane: what run_closed_loop holds, kept between the lane's steps.
template <class Model>
struct LaneRun {
  LaneRun(LaneTask lane_task, const RunOptions& options)
      : task(std::move(lane_task)),
        vehicle(vehicle_setup<Model>(task.scenario)),
        names(thruster_names_of<Model>()),
        models(draw_models<Model>(task.scenario, vehicle.nominal)),
        result(run_identity<Model>(task.scenario, models, names)) {
    predict_draw<Model>(task.scenario, models, result);
    loop = std::make_unique<ClosedLoop<Model>>(task.scenario, models, result.prediction, names,
                                               options, vehicle.limits);
    result.thruster_limits.assign(loop->limits().begin(), loop->limits().end());
    result.anti_windup = task.scenario.thrusters.anti_windup;
  }
  LaneRun(const LaneRun&) = delete;
  LaneRun& operator=(const LaneRun&) = delete;

  LaneTask task;
  VehicleSetup<Model> vehicle;
  std::vector<std::string> names;
  DrawModels<Model> models;
  RunResult result;
  std::unique_ptr<ClosedLoop<Model>> loop;  // never null
  long k = 0;                               // the step under way
  int substeps = 0;                         // its substeps (Plant::begin_step)
  int substep = 0;                          // the next of them
};

/// Runs the scenarios `next` gives in the lanes of `engine` until it gives none, handing each
/// finished run to `done` and each that threw to `failed`. Each round runs the next substep of
/// every lane at once; a lane whose step has no substep left ends it and begins its next step
/// (its controller, guidance, current: in doubles), so a stiff lane's many substeps do not hold
/// the others. With fewer than kLeastBusy lanes busy (the campaign's last runs) the substeps run
/// in doubles, one lane at a time. A scenario whose plant does not step in parts
/// (Plant::steps_in_parts: the rk4 or fixed_rk4 integrator, the damping-only coupling) runs on
/// its own, as run_closed_loop runs it.
template <class Model>
void run_in_lanes(LaneSubsteps<Model>& engine, const LaneSource& next, const LaneSink& done,
                  const LaneFailure& failed, const RunOptions& options) {
  constexpr int kThrusters = Model::num_thrusters;
  // Below it, a batch costs more than the busy lanes' substeps one at a time (4 lanes: a batch
  // costs about 2.5 substeps in doubles).
  constexpr std::size_t kLeastBusy = 3;
  const std::size_t n = engine.lanes();
  std::vector<std::unique_ptr<LaneRun<Model>>> lanes(n);
  std::vector<LaneSubstepInput<kThrusters>> in(n);
  std::vector<LaneSubstepOutput> out(n);
  bool open = true;

  const auto end_lane = [&](std::size_t i) {
    LaneRun<Model>& r = *lanes[i];
    try {
      r.loop->finish(r.k, r.result);
      done(r.task, std::move(r.result));
    } catch (const std::exception& e) {
      failed(r.task, e);
    }
    lanes[i].reset();
  };
  // Runs `part` on lane i's run; a divergence of its plant ends the run, any other exception
  // fails it. False: the lane is empty.
  const auto guarded = [&](std::size_t i, auto&& part) {
    LaneRun<Model>& r = *lanes[i];
    try {
      part(r);
      return true;
    } catch (const PlantDiverged& e) {
      r.loop->diverged(r.k, e, r.result);
      end_lane(i);
    } catch (const std::exception& e) {
      failed(r.task, e);
      lanes[i].reset();
    }
    return false;
  };
  // Step r.k up to the plant's substeps.
  const auto begin = [&](std::size_t i) {
    return guarded(i, [&](LaneRun<Model>& r) {
      r.substep = 0;
      r.loop->begin_step(r.k, r.result);
      r.substeps = r.loop->plant().begin_step(r.loop->current());
    });
  };
  // The end of lane i's step after its substeps; then its next step's beginning.
  const auto end = [&](std::size_t i) {
    bool ended = false;
    if (!guarded(i, [&](LaneRun<Model>& r) {
          (void)r.loop->plant().end_step(r.loop->thrust(), r.loop->current());
          const bool go_on = r.loop->end_step(r.k, r.result);
          ++r.k;
          ended = !go_on || r.k == r.loop->steps();
        }))
      return;
    if (ended)
      end_lane(i);
    else
      begin(i);
  };
  // Lane i, empty, refilled with the next run that begins a step (or left empty: none left).
  const auto fill = [&](std::size_t i) {
    while (open && !lanes[i]) {
      std::optional<LaneTask> task = next();
      if (!task) {
        open = false;
        break;
      }
      try {
        auto run = std::make_unique<LaneRun<Model>>(*task, options);
        if (!run->loop->plant().steps_in_parts() || run->loop->steps() == 0) {
          run->loop->run(run->result);
          done(run->task, std::move(run->result));
          continue;
        }
        engine.set_params(i, run->models.perturbed.params);
        lanes[i] = std::move(run);
      } catch (const std::exception& e) {
        failed(*task, e);
        continue;
      }
      begin(i);
    }
  };

  for (;;) {
    for (std::size_t i = 0; i < n; ++i)
      if (!lanes[i]) fill(i);
    const auto busy = static_cast<std::size_t>(
        std::count_if(lanes.begin(), lanes.end(), [](const auto& r) { return r != nullptr; }));
    if (busy == 0) return;
    if (busy < kLeastBusy) {
      for (std::size_t i = 0; i < n; ++i) {
        if (!lanes[i]) continue;
        ClosedLoop<Model>& loop = *lanes[i]->loop;
        loop.plant().run_substep(lanes[i]->substep, loop.thrust(), loop.current());
      }
    } else {
      // An empty lane keeps its last input: its result is not read.
      for (std::size_t i = 0; i < n; ++i) {
        if (!lanes[i]) continue;
        ClosedLoop<Model>& loop = *lanes[i]->loop;
        const Plant<Model>& plant = loop.plant();
        const typename Plant<Model>::SubstepStart start =
            plant.substep_start_of(lanes[i]->substep, loop.current());
        lane_substep_input<kThrusters>(plant.substep_length(), start.rates, start.frame, start.nu_r,
                                       plant.state().q, plant.state().qdot, loop.current(),
                                       loop.thrust(), in[i]);
      }
      engine.run(in.data(), out.data());
      for (std::size_t i = 0; i < n; ++i)
        if (lanes[i]) lanes[i]->loop->plant().end_substep(substep_end_of(out[i]));
    }
    for (std::size_t i = 0; i < n; ++i)
      if (lanes[i] && ++lanes[i]->substep == lanes[i]->substeps) end(i);
  }
}

}  // namespace remora
