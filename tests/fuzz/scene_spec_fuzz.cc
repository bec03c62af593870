// Fuzzes the scene file reader (sim::ParseSceneSpec, what `--scene` reads).
// Only the parse: building the triangles (sim::BuildScene) renders textures
// and takes far longer than the 2 s an input may take, and its input is the
// checked SceneSpec, not the user's bytes.

#include <string>
#include <string_view>

#include "sim/scene/scene_spec.h"
#include "tests/fuzz/fuzz_util.h"

namespace ptisim::fuzz {

void FuzzOneInput(std::string_view input) {
  sim::ParseSceneSpec(std::string(input), "fuzz/scene.yaml");
}

}  // namespace ptisim::fuzz
