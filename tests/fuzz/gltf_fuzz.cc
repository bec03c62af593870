// Fuzzes the glTF 2.0 importer (sim::ImportGltf: models a scene file places),
// .gltf text and .glb binary alike (the importer tells them by the "glTF"
// magic, not the name). It takes a path: the input is written to a file in
// the scratch folder first; buffers and images a .gltf names by relative URI
// resolve against that folder.

#include <string_view>

#include "sim/scene/gltf_io.h"
#include "sim/scene/scene.h"
#include "tests/fuzz/fuzz_util.h"

namespace ptisim::fuzz {

void FuzzOneInput(std::string_view input) {
  sim::Scene scene;
  sim::ImportGltf(ScratchFile("model.glb", input), sim::GltfImportOptions{}, &scene);
}

}  // namespace ptisim::fuzz
