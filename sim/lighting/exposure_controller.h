#pragma once
// The camera's exposure loop: turns each frame's metered gain (the gain that
// would bring that frame to target grey, Sensor::MeteredGain) into the gain
// the camera actually uses. Fixed exposure ignores the meter; auto exposure
// follows it with a first-order lag in log space, so after a sudden change in
// light the image is too bright or too dark for a while and then recovers
// (the "pumping" of real UAV cameras).

#include <string>

namespace ptisim::sim {

class ExposureController {
 public:
  enum class Mode { kFixed, kAuto };

  struct Options {
    Mode mode = Mode::kAuto;  // fixed: always `gain`; auto: follow the meter
    double gain = 1.0;        // fixed mode's gain (radiance -> exposed units), > 0
    double adaptation_s =
        0.5;  // auto: time constant of the log-space lag, s; 0 = instant
    double initial_gain = 0.0;  // auto: gain before the first frame; <= 0 starts on the
                                // first frame's metered gain (no initial transient)
    double min_gain = 1e-4;     // auto: lower limit of the gain, > 0
    double max_gain = 1e4;      // auto: upper limit of the gain, >= min_gain
    double compensation_stops = 0.0;  // auto: exposure compensation, stops (+1 = x2)

    // True when every field is finite and in range.
    bool Check() const;
  };

  // Throws slam::InputError naming the first bad option when !options.Check().
  explicit ExposureController(const Options& options);

  // Gain for the frame at `t_s` (seconds, non-decreasing between calls) whose
  // metered gain is `metered_gain` (> 0). Fixed: options.gain. Auto: the log
  // gain moves towards log(metered * 2^compensation) by 1 - exp(-dt / tau),
  // then is clamped to [min_gain, max_gain].
  double Update(double t_s, double metered_gain);

  // Forgets the history: the next Update starts as the first one did.
  void Reset();

  // Gain returned by the last Update (options.gain or initial_gain before).
  double gain() const { return gain_; }
  // The options this controller was built with.
  const Options& options() const { return options_; }

 private:
  Options options_;
  double gain_ = 1.0;    // current gain
  double last_t_s_ = 0;  // time of the last Update, s
  bool started_ = false;
};

// "fixed" / "auto".
std::string ExposureModeName(ExposureController::Mode mode);

}  // namespace ptisim::sim
