// ptisim: the PTI-Sim command line. Each subcommand is a thin shell over the
// libraries; bad input exits with code 2 and a message naming what to fix.

#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "slam/core/error.h"
#include "tools/ptisim/common.h"

int main(int argc, char** argv) {
  CLI::App app{"PTI-Sim: power-tower inspection simulator with embedded PTI-SLAM"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ptisim 0.1.0");
  ptisim::tools::AddSnapshotCommand(&app);
  ptisim::tools::AddViewsCommand(&app);
  ptisim::tools::AddExportGltfCommand(&app);
  ptisim::tools::AddObjectsCommand(&app);
  ptisim::tools::AddRenderCommand(&app);
  ptisim::tools::AddEvalCommand(&app);
  ptisim::tools::AddVocabCommand(&app);
  ptisim::tools::AddSlamCommand(&app);
  ptisim::tools::AddRunCommand(&app);
  ptisim::tools::AddBenchCommand(&app);
  ptisim::tools::AddSweepCommands(&app);
  ptisim::tools::AddDocsCommand(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; everything else is a usage error: 2.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const ptisim::slam::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
