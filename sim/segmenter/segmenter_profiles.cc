// The built-in segmenter profiles. segnet-paper is calibrated by
// tests/sim/segmenter/segmenter_calibration_test.cc on the default scene.

#include <string>
#include <vector>

#include "sim/segmenter/segmenter.h"
#include "slam/core/error.h"

namespace ptisim::sim {
namespace {

using Options = SimulatedSegmenter::Options;

void SetBlobRates(Options* o, double tower, double fitting, double conductor,
                  double ground, double background) {
  o->false_blobs_per_kpx[static_cast<int>(ObjectClass::kTower)] = tower;
  o->false_blobs_per_kpx[static_cast<int>(ObjectClass::kFitting)] = fitting;
  o->false_blobs_per_kpx[static_cast<int>(ObjectClass::kConductor)] = conductor;
  o->false_blobs_per_kpx[static_cast<int>(ObjectClass::kGround)] = ground;
  o->false_blobs_per_kpx[static_cast<int>(ObjectClass::kBackground)] = background;
}

// The paper's SegNet (Section 4.3: 92.3 % MPA, 88.6 % mIoU on 418 test
// images): strings lose their rims and glinting patches, the gaps between
// discs fill in, clamps and steel next to the strings occasionally fire.
// Latency: 291 ms per segmentation (Table 8) is 6 frames at 20 Hz.
Options SegnetPaper() {
  Options o;
  o.miss_max_probability = 0.9;
  o.miss_half_area_px = 120.0;
  o.miss_area_slope = 2.0;
  o.miss_half_depth_m = 25.0;
  o.miss_depth_slope = 4.0;
  o.glint_hole_probability = 0.6;
  o.glint_hole_grow_px = 2;
  o.void_fraction = 0.04;
  o.void_scale_px = 8.0;
  o.edge_bias_px = -0.25;
  o.edge_noise_px = 2.0;
  o.edge_scale_px = 6.0;
  o.fill_gaps_px = 3;
  SetBlobRates(&o, 0.03, 1.1, 0.3, 0.002, 0.002);
  o.false_blob_radius_px = 4.0;
  o.false_blob_lifetime_frames = 20;
  o.coherence_frames = 20.0;
  o.latency_frames = 6;
  return o;
}

// Stress: about twice the paper's errors.
Options Noisy() {
  Options o = SegnetPaper();
  o.miss_half_area_px = 300.0;
  o.glint_hole_probability = 0.85;
  o.glint_hole_grow_px = 4;
  o.void_fraction = 0.08;
  o.edge_bias_px = -1.5;
  o.edge_noise_px = 3.0;
  o.fill_gaps_px = 4;
  SetBlobRates(&o, 0.2, 3.0, 1.0, 0.01, 0.01);
  o.false_blob_radius_px = 6.0;
  o.coherence_frames = 10.0;
  return o;
}

// A badly trained network: large voids, heavy misses and false alarms.
Options Poor() {
  Options o = Noisy();
  o.miss_max_probability = 1.0;
  o.miss_half_area_px = 800.0;
  o.miss_area_slope = 1.5;
  o.glint_hole_probability = 1.0;
  o.glint_hole_grow_px = 8;
  o.void_fraction = 0.2;
  o.void_scale_px = 8.0;
  o.edge_bias_px = -2.5;
  o.edge_noise_px = 5.0;
  o.fill_gaps_px = 6;
  SetBlobRates(&o, 0.5, 6.0, 2.0, 0.05, 0.05);
  o.false_blob_radius_px = 10.0;
  o.coherence_frames = 5.0;
  o.latency_frames = 10;
  return o;
}

}  // namespace

std::vector<std::string> SimulatedSegmenter::ProfileNames() {
  return {"perfect", "segnet-paper", "noisy", "poor"};
}

SimulatedSegmenter::Options SimulatedSegmenter::Profile(const std::string& name) {
  if (name == "perfect") return Options{};
  if (name == "segnet-paper") return SegnetPaper();
  if (name == "noisy") return Noisy();
  if (name == "poor") return Poor();
  throw slam::InputError(slam::InputLocation{"", 0, 0, "segmenter.profile"},
                         "unknown segmenter profile '" + name +
                             "' (known: " + slam::JoinChoices(ProfileNames()) + ")");
}

}  // namespace ptisim::sim
