#include "fcplan/trajectory/cost.hpp"

#include <cmath>

#include "fcplan/core/angles.hpp"

namespace fcplan {
namespace {

using Row6 = Eigen::Matrix<double, kPieceCoefficients, 1>;
using Vec5 = Eigen::Matrix<double, kTrajectoryDims, 1>;

// The basis (1, t, .., t^5) and its first four derivatives at t, without pow().
void bases(double t, Row6 (&b)[5]) {
  const double t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t;
  b[0] << 1.0, t, t2, t3, t4, t5;
  b[1] << 0.0, 1.0, 2.0 * t, 3.0 * t2, 4.0 * t3, 5.0 * t4;
  b[2] << 0.0, 0.0, 2.0, 6.0 * t, 12.0 * t2, 20.0 * t3;
  b[3] << 0.0, 0.0, 0.0, 6.0, 24.0 * t, 60.0 * t2;
  b[4] << 0.0, 0.0, 0.0, 0.0, 24.0, 120.0 * t;
}

// weight * max(0, e)^3 and its derivative, accumulated.
inline bool cubic(double e, double weight, double& phi, double& dphi) {
  if (e <= 0.0) return false;
  phi += weight * e * e * e;
  dphi = 3.0 * weight * e * e;
  return true;
}

// The squared norm of v's first three entries against limit^2: excess = |v|^2 / limit^2 - 1.
inline void norm_limit(const Vec5& v, double limit, double weight, double& phi, Vec5& grad) {
  const double inv = 1.0 / (limit * limit);
  double dphi = 0.0;
  if (cubic(v.head<3>().squaredNorm() * inv - 1.0, weight, phi, dphi)) grad.head<3>() += dphi * 2.0 * inv * v.head<3>();
}

inline void rate_limit(const Vec5& v, int dim, double limit, double weight, double& phi, Vec5& grad) {
  const double inv = 1.0 / (limit * limit);
  double dphi = 0.0;
  if (cubic(v[dim] * v[dim] * inv - 1.0, weight, phi, dphi)) grad[dim] += dphi * 2.0 * inv * v[dim];
}

}  // namespace

double duration_of(double tau) {
  return tau > 0.0 ? 1.0 + tau + 0.5 * tau * tau : 1.0 / (1.0 - tau + 0.5 * tau * tau);
}

double duration_derivative(double tau) {
  if (tau > 0.0) return 1.0 + tau;
  const double den = 1.0 - tau + 0.5 * tau * tau;
  return (1.0 - tau) / (den * den);
}

double tau_of(double duration_s) {
  return duration_s > 1.0 ? std::sqrt(2.0 * duration_s - 1.0) - 1.0 : 1.0 - std::sqrt(2.0 / duration_s - 1.0);
}

TrajectoryCost::TrajectoryCost(const TrajectoryProblem& problem, const TrajectoryStageConfig& config)
    : problem_(problem), pieces_(problem.pieces()) {
  for (int i = 0; i < problem.knots.rows(); ++i)
    for (int d = 0; d < kTrajectoryDims; ++d)
      if (problem.free(i, d)) free_.emplace_back(i, d);
  const TrajectoryConfig& tc = config.trajectory;
  samples_ = tc.advanced.samples_per_piece;
  energy_weight_ = tc.advanced.energy_weight;
  dynamics_weight_ = base_dynamics_weight_ = tc.advanced.dynamics_weight;
  corridor_weight_ = base_corridor_weight_ = tc.advanced.corridor_weight;
  v_max_ = config.limits.v_max_mps;
  a_max_ = config.limits.a_max_mps2;
  j_max_ = config.limits.j_max_mps3;
  pitch_rate_max_ = config.limits.pitch_rate_max_radps;
  yaw_rate_max_ = config.limits.yaw_rate_max_radps;
  pitch_min_ = deg2rad(config.camera.pitch_min());
  pitch_max_ = deg2rad(config.camera.pitch_max());
  knots_ = problem.knots;
  durations_ = problem.durations;
}

void TrajectoryCost::set_penalty_scale(double scale) {
  dynamics_weight_ = scale * base_dynamics_weight_;
  corridor_weight_ = scale * base_corridor_weight_;
}

Eigen::VectorXd TrajectoryCost::encode(const Eigen::VectorXd& durations, const MinimumJerk::Knots& knots) const {
  Eigen::VectorXd x(dimension());
  for (int i = 0; i < pieces_; ++i) x[i] = tau_of(durations[i]);
  for (std::size_t k = 0; k < free_.size(); ++k) x[pieces_ + static_cast<int>(k)] = knots(free_[k].first, free_[k].second);
  return x;
}

void TrajectoryCost::decode(const Eigen::VectorXd& x, Eigen::VectorXd& durations, MinimumJerk::Knots& knots) const {
  durations.resize(pieces_);
  for (int i = 0; i < pieces_; ++i) durations[i] = duration_of(x[i]);
  knots = problem_.knots;
  for (std::size_t k = 0; k < free_.size(); ++k) knots(free_[k].first, free_[k].second) = x[pieces_ + static_cast<int>(k)];
}

double TrajectoryCost::evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& grad) {
  grad.resize(dimension());
  return evaluate(x.data(), grad.data());
}

double TrajectoryCost::evaluate(const double* x, double* grad) {
  for (int i = 0; i < pieces_; ++i) durations_[i] = duration_of(x[i]);
  for (std::size_t k = 0; k < free_.size(); ++k) knots_(free_[k].first, free_[k].second) = x[pieces_ + static_cast<int>(k)];
  minco_.solve(knots_, durations_);

  terms_ = CostTerms{};
  terms_.time_s = durations_.sum();
  grad_c_.setZero(6 * pieces_, kTrajectoryDims);
  grad_t_.setOnes(pieces_);  // d(sum T)/dT
  if (energy_weight_ > 0.0) {
    MinimumJerk::Coefficients gc = MinimumJerk::Coefficients::Zero(6 * pieces_, kTrajectoryDims);
    Eigen::VectorXd gt = Eigen::VectorXd::Zero(pieces_);
    terms_.energy = energy_weight_ * minco_.jerk_energy(&gc, &gt);
    grad_c_ += energy_weight_ * gc;
    grad_t_ += energy_weight_ * gt;
  }
  for (int i = 0; i < pieces_; ++i) {
    double gt = 0.0;
    piece_penalty(i, grad_c_.middleRows(6 * i, kPieceCoefficients), gt);
    grad_t_[i] += gt;
  }
  minco_.propagate_gradient(grad_c_, grad_t_, grad_knots_, grad_t_total_);
  for (int i = 0; i < pieces_; ++i) grad[i] = grad_t_total_[i] * duration_derivative(x[i]);
  for (std::size_t k = 0; k < free_.size(); ++k)
    grad[pieces_ + static_cast<int>(k)] = grad_knots_(free_[k].first, free_[k].second);
  return terms_.total();
}

// Samples t_j = j T / K, j = 0..K, weighted by the trapezoidal rule. The explicit T-derivative has two
// parts: the quadrature step T / K, and the sample times moving with T (d t_j / dT = j / K).
double TrajectoryCost::piece_penalty(int piece, Eigen::Ref<MinimumJerk::Coefficients> grad_c, double& grad_t) {
  const double duration = durations_[piece];
  const auto c = minco_.coefficients().middleRows<kPieceCoefficients>(6 * piece);
  const Aabb& box = problem_.penalty_boxes[static_cast<std::size_t>(problem_.piece_corridor[static_cast<std::size_t>(piece)])];
  const double step = duration / samples_;
  double total = 0.0;
  Row6 b[5];
  for (int j = 0; j <= samples_; ++j) {
    const double t = j * step;
    bases(t, b);
    const Vec5 pos = c.transpose() * b[0];
    const Vec5 vel = c.transpose() * b[1];
    const Vec5 acc = c.transpose() * b[2];
    const Vec5 jerk = c.transpose() * b[3];
    Vec5 gp = Vec5::Zero(), gv = Vec5::Zero(), ga = Vec5::Zero(), gj = Vec5::Zero();
    double corridor = 0.0, dynamics = 0.0, d = 0.0;
    for (int a = 0; a < 3; ++a) {
      if (cubic(box.min[a] - pos[a], corridor_weight_, corridor, d)) gp[a] -= d;
      if (cubic(pos[a] - box.max[a], corridor_weight_, corridor, d)) gp[a] += d;
    }
    if (cubic(pitch_min_ - pos[kPitchDim], corridor_weight_, corridor, d)) gp[kPitchDim] -= d;
    if (cubic(pos[kPitchDim] - pitch_max_, corridor_weight_, corridor, d)) gp[kPitchDim] += d;
    norm_limit(vel, v_max_, dynamics_weight_, dynamics, gv);
    norm_limit(acc, a_max_, dynamics_weight_, dynamics, ga);
    norm_limit(jerk, j_max_, dynamics_weight_, dynamics, gj);
    rate_limit(vel, kPitchDim, pitch_rate_max_, dynamics_weight_, dynamics, gv);
    rate_limit(vel, kYawDim, yaw_rate_max_, dynamics_weight_, dynamics, gv);
    if (corridor == 0.0 && dynamics == 0.0) continue;
    const double w = (j == 0 || j == samples_ ? 0.5 : 1.0) * step;
    terms_.corridor += w * corridor;
    terms_.dynamics += w * dynamics;
    const double phi = corridor + dynamics;
    total += w * phi;
    grad_c.noalias() += w * (b[0] * gp.transpose() + b[1] * gv.transpose() + b[2] * ga.transpose() +
                             b[3] * gj.transpose());
    const Vec5 snap = c.transpose() * b[4];
    const double dphi_dt = gp.dot(vel) + gv.dot(acc) + ga.dot(jerk) + gj.dot(snap);
    grad_t += w / duration * phi + w * (static_cast<double>(j) / samples_) * dphi_dt;
  }
  return total;
}

}  // namespace fcplan
