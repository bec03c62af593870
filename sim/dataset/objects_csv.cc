#include "sim/dataset/objects_csv.h"

#include <cstdio>

#include "slam/core/geodetic.h"
#include "slam/core/random.h"

namespace ptisim::sim {
namespace {

slam::EnuFrame AnchorFrame(const Scene& scene) {
  return slam::EnuFrame(
      {scene.anchor.latitude_deg, scene.anchor.longitude_deg, scene.anchor.altitude_m});
}

}  // namespace

std::string ObjectsCsv(const Scene& scene) {
  const slam::EnuFrame enu = AnchorFrame(scene);
  std::string text =
      "instance,name,class,east_m,north_m,up_m,axis_e,axis_n,axis_u,length_m,latitude_"
      "deg,"
      "longitude_deg,altitude_m\n";
  char line[512];
  for (const Component& c : scene.components) {
    const slam::Wgs84 g = enu.ToWgs84(c.centroid_enu);
    std::snprintf(line, sizeof(line),
                  "%u,%s,%s,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.9f,%.9f,%.4f\n",
                  c.instance_id, c.name.c_str(), ObjectClassName(c.object_class),
                  c.centroid_enu.x(), c.centroid_enu.y(), c.centroid_enu.z(), c.axis.x(),
                  c.axis.y(), c.axis.z(), c.length_m, g.latitude_deg, g.longitude_deg,
                  g.altitude_m);
    text += line;
  }
  return text;
}

std::string SurveyCsv(const Scene& scene, double sigma_m, uint64_t seed) {
  const slam::EnuFrame enu = AnchorFrame(scene);
  slam::Rng rng(slam::HashCombine(seed, 0x5u));
  std::string text =
      "instance,name,class,east_m,north_m,up_m,sigma_m,latitude_deg,longitude_deg,"
      "altitude_m\n";
  char line[512];
  for (const Component& c : scene.components) {
    if (c.object_class != ObjectClass::kInsulator) continue;
    const Eigen::Vector3d p =
        c.centroid_enu + Eigen::Vector3d(rng.Normal(0, sigma_m), rng.Normal(0, sigma_m),
                                         rng.Normal(0, sigma_m));
    const slam::Wgs84 g = enu.ToWgs84(p);
    std::snprintf(line, sizeof(line), "%u,%s,%s,%.5f,%.5f,%.5f,%.4f,%.9f,%.9f,%.4f\n",
                  c.instance_id, c.name.c_str(), ObjectClassName(c.object_class), p.x(),
                  p.y(), p.z(), sigma_m, g.latitude_deg, g.longitude_deg, g.altitude_m);
    text += line;
  }
  return text;
}

}  // namespace ptisim::sim
