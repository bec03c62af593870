#pragma once
// Synthetic scenes with closed-form truth, shared by the tests.

#include <string>

#include <Eigen/Core>

#include "sim/scene/scene.h"

namespace ptisim::testing {

// A square plane of side `size_m` at x = `distance_m`, facing -x (towards a
// camera at the origin looking east), one instance (id 1, class ground).
sim::Scene MakePlaneScene(double distance_m, double size_m = 100.0);

// A UV sphere (instance 7, class insulator) of radius `radius_m` at `centre`,
// tessellated finely enough that its silhouette is within 0.1 % of the radius.
sim::Scene MakeSphereScene(const Eigen::Vector3d& centre, double radius_m);

// A small scene with two instances of different classes and a textured,
// metallic and a dielectric material.
sim::Scene MakeTwoBoxScene();

// The repository's default scene file.
std::string DefaultScenePath();

}  // namespace ptisim::testing
