#include "sim/segmenter/segmenter_io.h"

namespace ptisim::sim {
namespace {

using slam::YamlMap;

// Reads `false_blobs_per_kpx: {class: rate, ...}` over the base rates.
void ReadBlobRates(const YamlMap& m, SimulatedSegmenter::Options* o) {
  if (!m.Has("false_blobs_per_kpx")) return;
  const YamlMap rates = m.Map("false_blobs_per_kpx");
  for (int c = 0; c < kNumObjectClasses; ++c) {
    const auto cls = static_cast<ObjectClass>(c);
    if (cls == ObjectClass::kSky || cls == ObjectClass::kInsulator) continue;
    o->false_blobs_per_kpx[c] =
        rates.Number(ObjectClassName(cls), o->false_blobs_per_kpx[c], 0.0, 100.0);
  }
  rates.Finish();
}

}  // namespace

SimulatedSegmenter::Options ReadSegmenterOptions(const YamlMap& m) {
  SimulatedSegmenter::Options o = SimulatedSegmenter::Profile(
      m.Choice("profile", "segnet-paper", SimulatedSegmenter::ProfileNames()));
  o.miss_max_probability = m.Number("miss_max_probability", o.miss_max_probability, 0, 1);
  o.miss_half_area_px = m.Number("miss_half_area_px", o.miss_half_area_px, 1e-3, 1e7);
  o.miss_area_slope = m.Number("miss_area_slope", o.miss_area_slope, 1e-3, 50);
  o.miss_half_depth_m = m.Number("miss_half_depth_m", o.miss_half_depth_m, 0, 1e5);
  o.miss_depth_slope = m.Number("miss_depth_slope", o.miss_depth_slope, 1e-3, 50);
  o.glint_hole_probability =
      m.Number("glint_hole_probability", o.glint_hole_probability, 0, 1);
  o.glint_hole_grow_px = m.Int("glint_hole_grow_px", o.glint_hole_grow_px, 0, 50);
  o.void_fraction = m.Number("void_fraction", o.void_fraction, 0, 0.99);
  o.void_scale_px = m.Number("void_scale_px", o.void_scale_px, 0.1, 1000);
  o.edge_bias_px = m.Number("edge_bias_px", o.edge_bias_px, -50, 50);
  o.edge_noise_px = m.Number("edge_noise_px", o.edge_noise_px, 0, 50);
  o.edge_scale_px = m.Number("edge_scale_px", o.edge_scale_px, 0.1, 1000);
  o.fill_gaps_px = m.Int("fill_gaps_px", o.fill_gaps_px, 0, 50);
  ReadBlobRates(m, &o);
  o.false_blob_radius_px =
      m.Number("false_blob_radius_px", o.false_blob_radius_px, 0.1, 200);
  o.false_blob_lifetime_frames =
      m.Int("false_blob_lifetime_frames", o.false_blob_lifetime_frames, 1, 1000000);
  o.coherence_frames = m.Number("coherence_frames", o.coherence_frames, 1e-3, 1e6);
  o.latency_frames = m.Int("latency_frames", o.latency_frames, 0, 10000);
  m.Finish();
  return o;
}

SimulatedSegmenter::Options LoadSegmenterOptions(
    const std::string& path, const std::vector<slam::YamlOverride>& overrides) {
  return ReadSegmenterOptions(YamlMap::Load(path, overrides, "segmenter."));
}

}  // namespace ptisim::sim
