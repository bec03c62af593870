#include "sim/segmenter/segmenter_io.h"

#include <memory>

namespace ptisim::sim {
namespace {

using slam::YamlMap;

// An example that reaches every field, for DescribeSegmenterOptions: the
// blob rates are read only when given.
constexpr const char* kExampleSegmenter = "{false_blobs_per_kpx: {}}";

// Reads `false_blobs_per_kpx: {class: rate, ...}` over the base rates.
void ReadBlobRates(const YamlMap& m, SimulatedSegmenter::Options* o) {
  if (!m.Has("false_blobs_per_kpx")) return;
  const YamlMap rates = m.MapOrEmpty(
      "false_blobs_per_kpx",
      "false-positive blobs per 1000 visible pixels of an instance, by its class");
  for (int c = 0; c < kNumObjectClasses; ++c) {
    const auto cls = static_cast<ObjectClass>(c);
    if (cls == ObjectClass::kSky || cls == ObjectClass::kInsulator) continue;
    o->false_blobs_per_kpx[c] =
        rates.Number(ObjectClassName(cls), o->false_blobs_per_kpx[c], 0.0, 100.0,
                     "blobs per 1000 pixels of this class");
  }
  rates.Finish();
}

}  // namespace

SimulatedSegmenter::Options ReadSegmenterOptions(const YamlMap& m) {
  SimulatedSegmenter::Options o = SimulatedSegmenter::Profile(
      m.Choice("profile", "segnet-paper", SimulatedSegmenter::ProfileNames(),
               "the base: every other field defaults to this profile's value"));
  o.miss_max_probability = m.Number("miss_max_probability", o.miss_max_probability, 0, 1,
                                    "miss probability of a vanishing string");
  o.miss_half_area_px = m.Number("miss_half_area_px", o.miss_half_area_px, 1e-3, 1e7,
                                 "visible area at which the area term is max / 2");
  o.miss_area_slope = m.Number("miss_area_slope", o.miss_area_slope, 1e-3, 50,
                               "steepness of the area term");
  o.miss_half_depth_m = m.Number("miss_half_depth_m", o.miss_half_depth_m, 0, 1e5,
                                 "median depth giving max / 2; 0: no depth term");
  o.miss_depth_slope = m.Number("miss_depth_slope", o.miss_depth_slope, 1e-3, 50,
                                "steepness of the depth term");
  o.glint_hole_probability = m.Number("glint_hole_probability", o.glint_hole_probability,
                                      0, 1, "fraction of blinded string pixels lost");
  o.glint_hole_grow_px = m.Int("glint_hole_grow_px", o.glint_hole_grow_px, 0, 50,
                               "blinded = (glint | saturated) dilated by this");
  o.void_fraction = m.Number("void_fraction", o.void_fraction, 0, 0.99,
                             "fraction of any predicted pixels lost");
  o.void_scale_px = m.Number("void_scale_px", o.void_scale_px, 0.1, 1000,
                             "feature size of the void patterns");
  o.edge_bias_px = m.Number("edge_bias_px", o.edge_bias_px, -50, 50,
                            "mean boundary shift: < 0 erodes, > 0 dilates");
  o.edge_noise_px = m.Number("edge_noise_px", o.edge_noise_px, 0, 50,
                             "amplitude of the ragged boundary shift, +-");
  o.edge_scale_px = m.Number("edge_scale_px", o.edge_scale_px, 0.1, 1000,
                             "length scale of the raggedness along the edge");
  o.fill_gaps_px = m.Int("fill_gaps_px", o.fill_gaps_px, 0, 50,
                         "closing radius that fills the gaps between discs");
  ReadBlobRates(m, &o);
  o.false_blob_radius_px = m.Number("false_blob_radius_px", o.false_blob_radius_px, 0.1,
                                    200, "mean blob radius");
  o.false_blob_lifetime_frames =
      m.Int("false_blob_lifetime_frames", o.false_blob_lifetime_frames, 1, 1000000,
            "frames a blob persists before it is redrawn");
  o.coherence_frames = m.Number("coherence_frames", o.coherence_frames, 1e-3, 1e6,
                                "frames over which noise fields and misses change");
  o.latency_frames = m.Int("latency_frames", o.latency_frames, 0, 10000,
                           "frames from capture until the mask is ready");
  m.Finish();
  return o;
}

SimulatedSegmenter::Options LoadSegmenterOptions(
    const std::string& path, const std::vector<slam::YamlOverride>& overrides) {
  return ReadSegmenterOptions(YamlMap::Load(path, overrides, "segmenter."));
}

slam::FieldLog DescribeSegmenterOptions() {
  auto log = std::make_shared<slam::FieldLog>();
  ReadSegmenterOptions(YamlMap::Describe(kExampleSegmenter, "<example segmenter>", log));
  return *log;
}

}  // namespace ptisim::sim
