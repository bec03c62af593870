#include "sim/lighting/exposure_controller.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "slam/core/check.h"
#include "slam/core/error.h"

namespace ptisim::sim {
namespace {

// "field: rule" of the first option out of range, empty when all are fine.
std::string FirstProblem(const ExposureController::Options& o) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  const std::pair<bool, const char*> rules[] = {
      {positive(o.gain), "gain: must be > 0"},
      {std::isfinite(o.adaptation_s) && o.adaptation_s >= 0,
       "adaptation_s: must be >= 0"},
      {std::isfinite(o.initial_gain), "initial_gain: must be finite"},
      {positive(o.min_gain), "min_gain: must be > 0"},
      {positive(o.max_gain) && o.max_gain >= o.min_gain, "max_gain: must be >= min_gain"},
      {std::isfinite(o.compensation_stops) && std::abs(o.compensation_stops) <= 10,
       "compensation_stops: must be in [-10, 10]"},
  };
  for (const auto& [ok, problem] : rules) {
    if (!ok) return problem;
  }
  return {};
}

}  // namespace

bool ExposureController::Options::Check() const { return FirstProblem(*this).empty(); }

ExposureController::ExposureController(const Options& options) : options_(options) {
  const std::string problem = FirstProblem(options_);
  if (!problem.empty()) {
    slam::InputLocation where;
    where.field = "exposure." + problem.substr(0, problem.find(':'));
    throw slam::InputError(where, "bad exposure option " + problem);
  }
  Reset();
}

void ExposureController::Reset() {
  started_ = false;
  last_t_s_ = 0.0;
  gain_ = options_.mode == Mode::kFixed || options_.initial_gain <= 0
              ? options_.gain
              : std::clamp(options_.initial_gain, options_.min_gain, options_.max_gain);
}

double ExposureController::Update(double t_s, double metered_gain) {
  PTISIM_CHECK(std::isfinite(t_s) && std::isfinite(metered_gain) && metered_gain > 0)
      << "t_s " << t_s << " metered_gain " << metered_gain;
  PTISIM_CHECK(!started_ || t_s >= last_t_s_)
      << "time went back: " << t_s << " after " << last_t_s_;
  if (options_.mode == Mode::kFixed) {
    started_ = true;
    last_t_s_ = t_s;
    return gain_;
  }
  const double target = std::log(metered_gain) + options_.compensation_stops * M_LN2;
  double log_gain = std::log(gain_);
  if (!started_ && options_.initial_gain <= 0) {
    log_gain = target;  // start settled on the first frame's meter
  } else {
    // Exact discretisation of d(log g)/dt = (target - log g) / tau for a
    // target held over the frame interval: independent of the frame rate.
    const double dt = started_ ? t_s - last_t_s_ : 0.0;
    const double alpha =
        options_.adaptation_s > 0 ? 1.0 - std::exp(-dt / options_.adaptation_s) : 1.0;
    log_gain += alpha * (target - log_gain);
  }
  gain_ = std::clamp(std::exp(log_gain), options_.min_gain, options_.max_gain);
  started_ = true;
  last_t_s_ = t_s;
  return gain_;
}

std::string ExposureModeName(ExposureController::Mode mode) {
  return mode == ExposureController::Mode::kFixed ? "fixed" : "auto";
}

}  // namespace ptisim::sim
