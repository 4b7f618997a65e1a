// One coupled time step, in the order of app/coupled_step.hpp.
#include "app/coupled_step.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sl {

Wrench CoupledStep::scaled(const HullWrench& w) const {
  Wrench r = filtered_ ? w.filtered : w.raw;
  r.force *= scale_;
  r.torque *= scale_;
  return r;
}

double CoupledStep::hull_dt(double dt) {
  dt = std::min(dt, flow_.body_dt(launch_.state()));
  return std::min(dt, flow_.body_dt(launch_.predict_coupled(dt)));
}

Mat6 CoupledStep::estimate(double area) {
  dW_ = scale_ * flow_.wrench_sensitivity();
  dW_area_ = area;
  dW_age_ = 0;
  return dW_;
}

// Broyden's rank-one secant update (the "good" one) of ∂W/∂δ from each consecutive pair of the
// step's evaluations: the wrench is affine in δ within a step (up to the limiter of the hull
// pressure's reconstruction), so each pair gives the derivative along its Δδ, and the estimate
// carries it into the next steps, where the geometry has changed little. Without it the estimate
// is that of the last refresh (up to 50 steps or a tenth of the wetted area old). Δδ is measured
// with rotations times the hull's gyration radius, so that the update's direction weighs
// translation and rotation alike; pairs whose Δδ is below 1e-3 of the step's largest carry
// mostly the solves' tolerance and are skipped.
void CoupledStep::secant_update(std::size_t first) {
  double big = 0.0;
  for (std::size_t k = first + 1; k < evals_.size(); ++k)
    big = std::max(big, weight_.cwiseProduct(evals_[k].first - evals_[k - 1].first).norm());
  for (std::size_t k = first + 1; k < evals_.size(); ++k) {
    const Vec6 dd = evals_[k].first - evals_[k - 1].first;
    const Vec6 wd = weight_.cwiseProduct(weight_).cwiseProduct(dd);  // S² Δδ
    const double den = wd.dot(dd);
    if (!(den > 0.0) || std::sqrt(den) < 1e-3 * big) continue;
    dW_ += (evals_[k].second - evals_[k - 1].second - dW_ * dd) * wd.transpose() / den;
  }
}

CoupledStepReport CoupledStep::advance(double dt) {
  CoupledStepReport rep;
  // The estimate at another δt: the response to an offset is ρ/δt² G_c·δ in b, so ∂W/∂δ ∝ δt⁻².
  if (dW_dt_ > 0.0 && dt != dW_dt_) dW_ *= (dW_dt_ / dt) * (dW_dt_ / dt);
  dW_dt_ = dt;
  // pose*: where the hull is placed for the step; ũ on the faces of that geometry
  const RigidState predicted = launch_.predict_coupled(dt);
  flow_.begin_step(dt);
  flow_.place_body(predicted);
  flow_.classify();
  flow_.predict(dt);
  flow_.solve_pressure(dt);
  // The fluid's added-mass estimate: recomputed when the wetted surface changed by a tenth since
  // the last one (or every 50 steps), and inside a step whose iteration is slow; none while the
  // hull is dry.
  const double area = flow_.stats().wrench.wetted_area;
  if (area > 0.0 && (dW_area_ <= 0.0 || std::abs(area - dW_area_) > 0.1 * dW_area_ || ++dW_age_ >= 50)) {
    estimate(area);
    rep.refreshed = true;
  } else if (!(area > 0.0)) {
    dW_area_ = -1.0;
  }
  // the offsets and wrenches the loop evaluates, for the secant update of the estimate below
  evals_.clear();
  std::size_t first_pair = 0;  // the evaluations since the last estimate
  launch_.step_coupled(
      dt,
      [&](const RigidState& s) {
        const Wrench w = scaled(flow_.pressure_wrench(s));
        evals_.push_back({flow_.offset_of(s), motion::wrench6(w)});
        return w;
      },
      dW_area_ > 0.0 ? &dW_ : nullptr,
      [&] {
        rep.refreshed = true;
        first_pair = evals_.size() > 0 ? evals_.size() - 1 : 0;
        return estimate(area);
      });
  if (dW_area_ > 0.0) secant_update(first_pair);
  // the velocity of the step with the pressure of the last evaluation, then the surface
  flow_.finish_projection(dt, launch_.state());
  flow_.advect_surface(dt);
  rep.pressure_solves = flow_.coupled_solves();
  return rep;
}

void CoupledStep::save(Archive& a, const std::string& prefix) const {
  std::vector<double> v(dW_.data(), dW_.data() + 36);
  v.push_back(dW_area_);
  v.push_back(dW_dt_);
  a.num[prefix + "dW"] = v;
  a.ints[prefix + "dW_age"] = {dW_age_};
}

void CoupledStep::load(const Archive& a, const std::string& prefix) {
  const std::vector<double>& v = a.get_num(prefix + "dW");
  if (v.size() != 38) throw std::runtime_error("checkpoint: added-mass estimate of the wrong size");
  std::copy(v.begin(), v.begin() + 36, dW_.data());
  dW_area_ = v[36];
  dW_dt_ = v[37];
  dW_age_ = static_cast<int>(a.integer(prefix + "dW_age"));
}

}  // namespace sl
