#include "fcplan/trajectory/optimise.hpp"

#include <lbfgs.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <sstream>

#include "fcplan/core/angles.hpp"
#include "fcplan/core/error.hpp"
#include "fcplan/geometry/kdtree.hpp"
#include "fcplan/trajectory/problem.hpp"

namespace fcplan {
namespace {

using Clock = std::chrono::steady_clock;

// The feasible first guess, and the restart of each stage after the first, are checked on a
// coarser clock than the final result: they only have to be close, the fallback after the
// optimiser is exact.
constexpr double kFirstGuessDt = 0.05;
// The fallback's clock. Between samples 0.05 s apart the maxima of these smooth polynomials are
// missed by far less than the 0.1 % the fallback accepts; the checks afterwards use check_dt_s.
constexpr double kStretchDt = 0.05;
constexpr int kFirstGuessRounds = 12;

// Penalty continuation: a soft penalty first (its landscape is smooth, L-BFGS moves fast), then the
// configured weight from there, so little excess is left for the stretching to fix.
struct Stage {
  double scale;  // of the corridor and dynamics weights
  double share;  // of trajectory.max_iterations, at most (the last stage takes what is left)
  double delta;  // relative decrease over 3 iterations below which the stage stops
};
// Measured on the synthetic cylinder path (bench/trajectory_bench.cpp): 1e-3 for half the budget
// reaches in 100 iterations what the configured weight alone reaches in 200.
constexpr std::array<Stage, 2> kStages{{{1e-3, 0.5, 1e-5}, {1.0, 1.0, 1e-6}}};
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// liblbfgs talks C: the cost travels as the instance pointer. Its SSE builds want n to be a multiple
// of 16, so the variables are padded with entries that have zero gradient and never move.
struct Lbfgs {
  TrajectoryCost* cost = nullptr;
  int n = 0;
  int iterations = 0, evaluations = 0;
  bool failed = false;  // an evaluation threw (a degenerate system): reported, never thrown through C

  static lbfgsfloatval_t evaluate(void* self, const lbfgsfloatval_t* x, lbfgsfloatval_t* g, int n_padded,
                                  lbfgsfloatval_t /*step*/) {
    auto* me = static_cast<Lbfgs*>(self);
    ++me->evaluations;
    std::fill(g, g + n_padded, 0.0);
    try {
      const double f = me->cost->evaluate(x, g);
      if (std::isfinite(f)) return f;
    } catch (const Error&) {
    }
    me->failed = true;
    std::fill(g, g + n_padded, 0.0);
    return 1e300;
  }
  static int progress(void* self, const lbfgsfloatval_t*, const lbfgsfloatval_t*, lbfgsfloatval_t, lbfgsfloatval_t,
                      lbfgsfloatval_t, lbfgsfloatval_t, int, int k, int) {
    static_cast<Lbfgs*>(self)->iterations = k;
    return 0;
  }
};

// L-BFGS stopped by its line search, not by convergence or the budget.
bool line_search_failed(int code) {
  return code == LBFGSERR_ROUNDING_ERROR || code == LBFGSERR_MAXIMUMLINESEARCH || code == LBFGSERR_MINIMUMSTEP ||
         code == LBFGSERR_MAXIMUMSTEP || code == LBFGSERR_INCORRECT_TMINMAX || code == LBFGSERR_WIDTHTOOSMALL ||
         code == LBFGSERR_OUTOFINTERVAL;
}
constexpr int kRestarts = 4;  // per stage

std::string status_text(int code) {
  switch (code) {
    case LBFGS_SUCCESS: return "converged";
    case LBFGS_STOP: return "stopped: relative decrease below tolerance";
    case LBFGS_ALREADY_MINIMIZED: return "already minimised";
    case LBFGSERR_MAXIMUMITERATION: return "iteration budget reached (trajectory.max_iterations)";
    case LBFGSERR_ROUNDING_ERROR: return "stopped: rounding limits further progress";
    case LBFGSERR_MAXIMUMLINESEARCH: return "stopped: line search budget reached";
    case LBFGSERR_MINIMUMSTEP: return "stopped: line search step at its minimum";
    default: return "stopped with liblbfgs code " + std::to_string(code);
  }
}

// Runs L-BFGS from x; x holds the best point found on return.
int run_lbfgs(TrajectoryCost& cost, Eigen::VectorXd& x, int max_iterations, double delta, Lbfgs& state) {
  const int n = cost.dimension();
  const int padded = (n + 15) / 16 * 16;
  lbfgsfloatval_t* buffer = lbfgs_malloc(padded);
  if (!buffer) throw PlanningError("out of memory for the trajectory optimiser (" + std::to_string(padded) + " variables)");
  std::fill(buffer, buffer + padded, 0.0);
  std::copy(x.data(), x.data() + n, buffer);
  lbfgs_parameter_t param;
  lbfgs_parameter_init(&param);
  param.m = 16;              // correction pairs kept: curvature memory for a few hundred variables
  param.epsilon = 1e-6;      // ||g|| / max(1, ||x||) at convergence
  param.past = 3;            // stop when the cost fell by less than delta (relative) over 3 iterations
  param.delta = delta;
  param.max_iterations = max_iterations;
  param.max_linesearch = 40;
  state.cost = &cost;
  state.n = n;
  lbfgsfloatval_t fx = 0.0;
  const int code = lbfgs(padded, buffer, &fx, &Lbfgs::evaluate, &Lbfgs::progress, &state, &param);
  std::copy(buffer, buffer + n, x.data());
  lbfgs_free(buffer);
  return code;
}

double path_length(const std::vector<TrajectoryState>& samples) {
  double length = 0.0;
  for (std::size_t k = 1; k < samples.size(); ++k) length += (samples[k].position - samples[k - 1].position).norm();
  return length;
}

std::string percent(double factor) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << 100.0 * (factor - 1.0) << " %";
  return s.str();
}

}  // namespace

StretchReport stretch_to_limits(const MinimumJerk::Knots& knots, Eigen::VectorXd& durations, const LimitsConfig& limits,
                                double dt_s, int rounds) {
  constexpr double kAccept = 1.0 + 1e-3;  // numerically at the limit
  constexpr double kGlobalMargin = 1.0005;  // a global stretch's factor over the worst piece's
  StretchReport report;
  MinimumJerk minco;
  minco.solve(knots, durations);
  std::vector<double> factor = piece_stretch_factors(minco.trajectory(), limits, dt_s);
  const double before = durations.sum();
  const Eigen::VectorXd given = durations;
  report.worst_before = *std::max_element(factor.begin(), factor.end());
  std::vector<char> touched(factor.size(), 0);
  for (; report.rounds < rounds && *std::max_element(factor.begin(), factor.end()) > kAccept; ++report.rounds) {
    // A piece stretched alone changes its neighbours' boundary velocities (the pieces are coupled),
    // which can push them over instead; its neighbours take the square root of its factor.
    std::vector<double> scale(factor.size(), 1.0);
    for (std::size_t i = 0; i < factor.size(); ++i)
      if (factor[i] > kAccept) {
        const double f = std::min(factor[i], 2.0) * 1.002;  // a hair more, so a round usually settles it
        scale[i] = std::max(scale[i], f);
        if (i > 0) scale[i - 1] = std::max(scale[i - 1], std::sqrt(f));
        if (i + 1 < factor.size()) scale[i + 1] = std::max(scale[i + 1], std::sqrt(f));
      }
    for (std::size_t i = 0; i < factor.size(); ++i)
      if (scale[i] > 1.0) {
        durations[static_cast<int>(i)] *= scale[i];
        report.largest_local = std::max(report.largest_local, scale[i]);
        if (!touched[i]) ++report.pieces;
        touched[i] = 1;
      }
    minco.solve(knots, durations);
    factor = piece_stretch_factors(minco.trajectory(), limits, dt_s);
  }
  const double worst = *std::max_element(factor.begin(), factor.end());
  if (worst > kAccept) {
    // With the knots fixed and rest at both ends, the minimum-jerk trajectory for durations s T is the
    // original slowed down by s: speed / s, acceleration / s^2, jerk / s^3, rates / s. The worst
    // piece's factor therefore meets every limit everywhere.
    report.global = worst * kGlobalMargin;
    durations *= report.global;
  }
  // The same argument for the given durations and their own worst factor: when that is the shorter
  // flight (local rounds can push coupled neighbours over instead of settling), it is the answer.
  if (report.worst_before > kAccept && before * report.worst_before * kGlobalMargin < durations.sum()) {
    report.global = report.worst_before * kGlobalMargin;
    report.local_discarded = true;
    durations = given * report.global;
  }
  report.added_s = durations.sum() - before;
  return report;
}

std::vector<std::string> StretchReport::notes() const {
  std::vector<std::string> out;
  if (rounds > 0 && !local_discarded) {
    std::ostringstream s;
    s << "time-stretched " << pieces << " piece(s) by up to " << percent(largest_local) << " in " << rounds
      << " round(s): the optimiser left a limit " << percent(worst_before) << " over";
    out.push_back(s.str());
  }
  if (local_discarded)
    out.push_back("the optimiser left a limit " + percent(worst_before) + " over; slowing its trajectory down as a " +
                  "whole by " + percent(global) + " was shorter than stretching pieces (" + std::to_string(rounds) +
                  " round(s))");
  else if (global > 1.0)
    out.push_back("time-stretched the whole trajectory by " + percent(global) +
                  " because local stretching did not meet the limits");
  if (!out.empty()) {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(1);
    s << "time stretching added " << added_s << " s";
    out.push_back(s.str());
  }
  return out;
}

TrajectoryResult optimise_trajectory(const CoveragePath& path, const VoxelGrid& inflated, const std::vector<Vec3>& cloud,
                                     const TrajectoryStageConfig& config) {
  config.validate();
  const TrajectoryConfig& tc = config.trajectory;
  TrajectoryResult result;
  const auto t0 = Clock::now();
  const TrajectoryProblem problem = build_problem(path, inflated, config);
  result.corridors = problem.corridors;
  result.piece_corridor = problem.piece_corridor;
  result.knot_waypoint = problem.knot_waypoint;
  result.notes = problem.notes;
  result.corridor_ms = ms_since(t0);

  const auto t1 = Clock::now();
  // Start from a feasible allocation: the knots at full speed, stretched where a limit says no. The
  // optimiser then only trades time against slack, which converges far faster than from a guess
  // that breaks the jerk limit everywhere.
  Eigen::VectorXd durations = problem.durations;
  MinimumJerk::Knots knots = problem.knots;
  stretch_to_limits(knots, durations, config.limits, kFirstGuessDt, kFirstGuessRounds);
  TrajectoryCost cost(problem, config);
  Eigen::VectorXd x = cost.encode(durations, knots);
  Eigen::VectorXd grad;
  result.initial_cost = cost.evaluate(x, grad);
  if (tc.max_iterations > 0) {
    const Eigen::VectorXd x0 = x;
    bool failed = false;
    int code = 0;
    for (std::size_t stage = 0; stage < kStages.size() && result.iterations < tc.max_iterations; ++stage) {
      if (stage > 0 && !failed) {
        // The soft stage leaves limits well over (on MBS a 790 s flight, 832 s once stretched).
        // Started from there, the full weight would spend its first ~150 iterations slowing the
        // whole flight down (to 900 s on MBS) before shortening it again; stretched where a limit
        // says no, the stage starts feasible in time and shortens the flight from the start. MBS at
        // 400 / 600 / 800 iterations: 839.9 / 830.2 / 830.9 -> 837.3 / 820.9 / 815.0 s; Pipe and
        // Christ within 0.3 s.
        try {
          cost.decode(x, durations, knots);
          stretch_to_limits(knots, durations, config.limits, kFirstGuessDt, kFirstGuessRounds);
          x = cost.encode(durations, knots);
        } catch (const Error&) {
          failed = true;  // a degenerate system: the first guess below, as for a failed evaluation
          break;
        }
      }
      cost.set_penalty_scale(kStages[stage].scale);
      const int remaining = tc.max_iterations - result.iterations;
      const int budget = stage + 1 == kStages.size()
                             ? remaining
                             : std::min(remaining, std::max(1, static_cast<int>(kStages[stage].share * tc.max_iterations)));
      // A failed line search ends L-BFGS with budget left (MBS at 1000 / 1500 iterations stopped
      // after 788 / 908: 822.0 / 818.9 s). It restarts from the point reached, with a fresh
      // curvature memory, while it still moves: all iterations, 818.3 / 808.5 s.
      for (int used = 0, attempt = 0; used < budget; ++attempt) {
        Lbfgs state;
        code = run_lbfgs(cost, x, budget - used, kStages[stage].delta, state);
        result.iterations += state.iterations;
        result.evaluations += state.evaluations;
        result.restarts += attempt > 0 ? 1 : 0;
        failed = failed || state.failed;
        used += state.iterations;
        if (failed || !line_search_failed(code) || attempt == kRestarts || (attempt > 0 && state.iterations == 0)) break;
      }
    }
    result.optimiser_status = status_text(code);
    cost.evaluate(x, grad);
    if (failed || !std::isfinite(cost.terms().total())) {
      x = x0;  // a degenerate evaluation: keep the slow, safe first guess and let the fallback fit it
      cost.evaluate(x, grad);
      result.notes.push_back("the optimiser hit a degenerate trajectory (" + result.optimiser_status +
                             "); the initial time allocation is used instead");
    }
    cost.decode(x, durations, knots);
  } else {
    result.optimiser_status = "not run (trajectory.max_iterations = 0)";
  }
  result.final_terms = cost.terms();
  result.optimise_ms = ms_since(t1);

  const auto t2 = Clock::now();
  const StretchReport stretch = stretch_to_limits(knots, durations, config.limits, kStretchDt, tc.advanced.repair_rounds);
  result.time_stretched = stretch.changed();
  for (const std::string& note : stretch.notes()) result.notes.push_back(note);
  MinimumJerk minco;
  minco.solve(knots, durations);
  result.trajectory = minco.trajectory();
  result.trajectory.set_pitch_range(deg2rad(config.camera.pitch_min()), deg2rad(config.camera.pitch_max()));
  result.repair_ms = ms_since(t2);
  result.time_ms = ms_since(t0);

  const auto t3 = Clock::now();
  result.waypoint_times_s.assign(path.waypoints.size(), 0.0);
  for (std::size_t i = 0; i < problem.knot_waypoint.size(); ++i)
    if (problem.knot_waypoint[i] >= 0)
      result.waypoint_times_s[static_cast<std::size_t>(problem.knot_waypoint[i])] = result.trajectory.start_of(i);
  const KdTree tree(cloud);
  result.checks = check_trajectory(result.trajectory, tree, result.corridors, result.piece_corridor, config, tc.advanced.check_dt_s);
  result.violations = violations_of(result.checks, result.trajectory, config);
  if (result.checks.pitch_saturated_s > 0.0) {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(1);
    s << "the gimbal pitch saturates at camera.pitch_min_deg/pitch_max_deg for " << result.checks.pitch_saturated_s
      << " s, where the pitch polynomial overshoots between knots";
    result.notes.push_back(s.str());
  }
  result.samples = result.trajectory.sample_every(tc.sample_dt_s);
  result.execution_time_s = result.trajectory.duration_s();
  result.length_m = path_length(result.samples);
  result.check_ms = ms_since(t3);
  return result;
}

}  // namespace fcplan
