// ptisim objects: the ground truth of a scene's components (centroid, axis,
// length) in ENU and WGS84, as a table or a CSV file.

#include <cstdio>
#include <memory>

#include "sim/dataset/objects_csv.h"
#include "sim/scene/scene.h"
#include "slam/core/error.h"
#include "slam/core/output_dir.h"
#include "slam/core/text_file.h"
#include "tools/ptisim/common.h"

namespace ptisim::tools {

void AddObjectsCommand(CLI::App* app) {
  struct Options {
    SceneOptions scene;
    std::string out;
    bool force = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app->add_subcommand(
      "objects",
      "List a scene's components with ground-truth positions in ENU and WGS84");
  options->scene.AddTo(cmd);
  cmd->add_option("--out", options->out, "write CSV here instead of printing a table");
  cmd->add_flag("--force", options->force, "replace an existing file");
  cmd->callback([options] {
    CheckSets(options->scene.sets, kSceneSetPrefixes);
    if (!options->out.empty())
      slam::CheckWritableFile(
          {options->out, options->force, {ResolveDataPath(options->scene.scene)}});
    const sim::Scene scene = LoadScene(options->scene);
    const std::string text = sim::ObjectsCsv(scene);
    if (options->out.empty()) {
      std::fputs(text.c_str(), stdout);
      return;
    }
    slam::WriteTextFile(options->out, text);
    std::printf("wrote %s (%zu components)\n", options->out.c_str(),
                scene.components.size());
  });
}

}  // namespace ptisim::tools
