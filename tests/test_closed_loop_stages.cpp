// The closed loop's stages one at a time (closed_loop.h): each against an independent
// computation of what it should give, without running a whole scenario.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "micro_auv/model.hpp"
#include "random_pose.h"
#include "remora/app/closed_loop.h"

namespace {

using Micro = remora::micro_auv::Model;
using remora::Vector6;

TEST(RunSchedule, RoundsTheStepsAndTheSamplesAndRefusesWhatCannotRun) {
  remora::Scenario s;
  s.duration = 2.0;
  s.step = 1e-3;
  s.sample_period = 0.0125;  // 12.5 steps: a row every 13 (round half away from zero)
  const remora::RunSchedule schedule = remora::run_schedule(s);
  EXPECT_EQ(schedule.steps, 2000);
  EXPECT_EQ(schedule.sample_every, 13);
  EXPECT_EQ(schedule.progress_every, 20);

  s.sample_period = 1e-6;  // finer than the step: every step
  EXPECT_EQ(remora::run_schedule(s).sample_every, 1);
  s.sample_period = 100.0;  // beyond the run: the first row only
  EXPECT_EQ(remora::run_schedule(s).sample_every, 2001);

  remora::Scenario bad = s;
  bad.step = 0.0;
  EXPECT_THROW(remora::run_schedule(bad), std::invalid_argument);
  bad = s;
  bad.sample_period = 0.0;
  EXPECT_THROW(remora::run_schedule(bad), std::invalid_argument);
  bad = s;
  bad.max_steps = 1999;
  EXPECT_THROW(remora::run_schedule(bad), std::invalid_argument);
}

TEST(PerturbationPeak, IsTheLargestForwardDifferenceOfSigmaLessTheAuxiliaryControl) {
  const double h = 0.01;
  // σ_k and u_a,k over four steps; Δ_k = (σ_{k+1} − σ_k) / h − u_a,k, computed here by hand.
  std::vector<Vector6> sigma(4, Vector6::Zero()), u_a(4, Vector6::Zero());
  sigma[1](2) = 0.03;   // Δ_0(2) = 3
  u_a[1](4) = -2.0;     // Δ_1(4) = +2
  sigma[3](0) = -0.05;  // Δ_2(0) = −5: the largest |Δ|, in the step starting at 2 h
  remora::PerturbationPeak peak;
  for (int k = 0; k < 4; ++k) peak.add(k * h, h, sigma[k], u_a[k]);
  EXPECT_NEAR(peak.max(), 5.0, 1e-12);
  EXPECT_DOUBLE_EQ(peak.max_time(), 2 * h);

  remora::PerturbationPeak one;  // a single step has no difference
  one.add(0.0, h, sigma[3], u_a[3]);
  EXPECT_EQ(one.max(), 0.0);
}

// |Jᵀ B Δτ| with B = S(0) is |S(q) Δτ|, S(q) the generated input matrix at q.
TEST(AllocationError, IsTheGeneratedInputMatrixTimesTheThrustShortfall) {
  const Micro::Params p;
  Micro::InputMatrix B, S;
  Micro::input_matrix(p, Vector6::Zero(), &B);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector6 q = remora::test::random_pose(rng);
    Micro::input_matrix(p, q, &S);
    const Micro::ThrustVector commanded = Micro::ThrustVector::Random();
    const Micro::ThrustVector applied = Micro::ThrustVector::Random();
    const double expected = (S * (applied - commanded)).norm();
    EXPECT_NEAR(remora::allocation_error(B, remora::attitude_frame(q), applied, commanded),
                expected, 1e-12 * (1.0 + expected))
        << "q = " << q.transpose();
  }
}

// A thruster bank and a controller that record what the schedule does to them.
struct RecordingBank {
  std::vector<int> failed_now;
  void set_failed(int i) { failed_now.push_back(i); }
  const std::vector<int>& failed() const { return failed_now; }
};
struct RecordingController {
  int calls = 0;
  remora::AllocationStatus status;
  const remora::AllocationStatus& set_failed_thrusters(const std::vector<int>&,
                                                       const std::vector<std::string>&) {
    ++calls;
    status.rank = 6 - static_cast<int>(calls);
    return status;
  }
};

TEST(FailureSchedule, FailsTheThrustersDueAtOnceAndRecordsEachWithItsStep) {
  remora::FailureSchedule schedule({{3, 1}, {3, 4}, {7, 0}});
  RecordingBank bank;
  RecordingController controller;
  std::vector<remora::ThrusterFailureEvent> events;
  const std::vector<std::string> names = {"a", "b", "c", "d", "e", "f"};
  for (long k = 0; k < 10; ++k)
    schedule.apply_due(k, 0.5 * static_cast<double>(k), bank, controller, names, events);
  EXPECT_EQ(bank.failed_now, (std::vector<int>{1, 4, 0}));
  EXPECT_EQ(controller.calls, 2) << "one reconfiguration per step with failures";
  ASSERT_EQ(events.size(), 3U);
  EXPECT_EQ(events[0].name, "b");
  EXPECT_EQ(events[1].name, "e");
  EXPECT_EQ(events[2].name, "a");
  EXPECT_DOUBLE_EQ(events[0].time, 1.5);
  EXPECT_DOUBLE_EQ(events[2].time, 3.5);
  EXPECT_EQ(events[1].allocation_rank, 5);
  EXPECT_EQ(events[2].allocation_rank, 4);
}

TEST(GuidanceStep, IsTheCommandWithoutARouteAndTheLosGuidancesWithOne) {
  remora::Scenario s;
  Vector6 command;
  command << 0.5, 0, 0, 0, 0, 0.1;
  s.command_b = command;
  std::optional<remora::LosGuidance> none;
  const remora::GuidanceStep held =
      remora::guidance_step(s, none, Eigen::Vector3d(1, 2, 3), Eigen::Matrix3d::Identity());
  EXPECT_EQ(held.V_d, command);
  EXPECT_EQ(held.waypoint, -1);

  remora::Scenario route =
      remora::read_scenario_file(std::string(REMORA_SOURCE_DIR) + "/runtime/app/scenarios/S3.yaml");
  const remora::Route& waypoints = route.route.value();
  std::optional<remora::LosGuidance> guidance(std::in_place, waypoints.los, waypoints.waypoints);
  remora::LosGuidance reference(waypoints.los, waypoints.waypoints);
  const Eigen::Vector3d p(0.3, -0.2, 0.1);
  const Eigen::Matrix3d A = remora::attitude_frame(Vector6::Zero()).A;
  const remora::GuidanceStep g = remora::guidance_step(route, guidance, p, A);
  const remora::LosCommand expected = reference.update(p, A);
  EXPECT_EQ(g.V_d, expected.velocity_b);
  EXPECT_EQ(g.waypoint, expected.active_waypoint);
  EXPECT_EQ(g.cross_track, reference.distance_to_route(p));
  EXPECT_EQ(g.active_line, reference.cross_track_error(p));
}

TEST(DrawModels, FeedForwardWhatTheDampingFormCancels) {
  const Micro::Params nominal;
  remora::Scenario s;
  s.uncertainty.enabled = true;
  s.uncertainty.relative = 0.15;
  s.damping_feedforward = remora::DampingFeedforward::nominal;
  const remora::DrawModels<Micro> plain = remora::draw_models<Micro>(s, nominal);
  EXPECT_EQ(plain.controller.N_rr, nominal.N_rr);
  EXPECT_EQ(plain.fed_forward.N_rr, nominal.N_rr);
  EXPECT_NE(plain.perturbed.params.N_rr, nominal.N_rr) << "the plant gets the draw";

  s.damping_feedforward = remora::DampingFeedforward::guaranteed;
  const remora::DrawModels<Micro> guaranteed = remora::draw_models<Micro>(s, nominal);
  const double fraction = remora::guaranteed_damping_fraction(0.15);
  EXPECT_DOUBLE_EQ(guaranteed.controller.N_rr, fraction * nominal.N_rr);
  EXPECT_DOUBLE_EQ(guaranteed.fed_forward.N_rr, fraction * nominal.N_rr);

  s.damping_feedforward = remora::DampingFeedforward::passive;
  const remora::DrawModels<Micro> passive = remora::draw_models<Micro>(s, nominal);
  EXPECT_EQ(passive.controller.N_rr, nominal.N_rr);
  EXPECT_EQ(passive.fed_forward.N_rr, 0.0) << "the passive form feeds no damping forward";
  EXPECT_EQ(passive.perturbed.params.N_rr, plain.perturbed.params.N_rr) << "the same draw";
}

TEST(OutcomeOf, NamesEachWayThePlantFails) {
  using Kind = remora::PlantDiverged::Kind;
  EXPECT_EQ(remora::outcome_of(Kind::non_finite), remora::RunOutcome::diverged);
  EXPECT_EQ(remora::outcome_of(Kind::singular), remora::RunOutcome::singular);
  EXPECT_EQ(remora::outcome_of(Kind::too_stiff), remora::RunOutcome::too_stiff);
}

}  // namespace
