// ptisim export-gltf: writes a scene as binary glTF (opens in Blender).

#include <cstdio>
#include <memory>

#include "sim/scene/gltf_io.h"
#include "slam/core/output_dir.h"
#include "tools/ptisim/common.h"

namespace ptisim::tools {

void AddExportGltfCommand(CLI::App* app) {
  struct Options {
    SceneOptions scene;
    std::string out;
    bool force = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd =
      app->add_subcommand("export-gltf", "Write a scene as binary glTF 2.0 (.glb)");
  options->scene.AddTo(cmd);
  cmd->add_option("--out", options->out, "output .glb file")->required();
  cmd->add_flag("--force", options->force, "replace an existing file");
  cmd->callback([options] {
    CheckSets(options->scene.sets, kSceneSetPrefixes);
    slam::CheckWritableFile(
        {options->out, options->force, {ResolveDataPath(options->scene.scene)}});
    const sim::Scene scene = LoadScene(options->scene);
    sim::ExportGlb(scene, options->out);
    std::printf("wrote %s\n", options->out.c_str());
  });
}

}  // namespace ptisim::tools
