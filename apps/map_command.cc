#include "apps/map_command.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "apps/map_locate.h"
#include "apps/map_merge.h"
#include "apps/map_truth.h"
#include "common/params.h"
#include "drivers/files/map_io.h"
#include "maps/map_store.h"
#include "maps/map_summary.h"

namespace galio {
namespace {

struct MapOptions {
  std::string map_dir;
  std::string out;
  bool check_truth = false;
};

void RunInfo(const MapOptions& o) {
  const SessionMap map = ReadSessionMap(o.map_dir);
  std::printf("map %s\n%s", o.map_dir.c_str(), MapSummaryText(map).c_str());
  if (o.check_truth) std::printf("%s", MapTruthText(map).c_str());
}

void RunExport(const MapOptions& o) {
  const std::string ext = std::filesystem::path(o.out).extension().string();
  if (ext != ".pcd" && ext != ".ply") {
    throw ConfigError("--out '" + o.out + "': the file must end in .pcd or .ply");
  }
  SessionMap map = ReadSessionMap(o.map_dir);
  // The dense map is kept in the map frame; the export is in its ENU.
  TransformCloud(map.georeference.T_enu_map, &map.dense);
  if (ext == ".pcd") {
    WriteMapPcd(o.out, map.dense);
  } else {
    WriteMapPly(o.out, map.dense);
  }
  std::printf("wrote %zu points to %s (local ENU at the map's origin, metres)\n",
              map.dense.points.size(), o.out.c_str());
}

}  // namespace

void AddMapCommand(CLI::App* app) {
  CLI::App* cmd = app->add_subcommand("map", "Saved maps (RUN/map): what one holds, export it");
  cmd->require_subcommand(1);
  auto info_options = std::make_shared<MapOptions>();
  CLI::App* info =
      cmd->add_subcommand("info", "Sessions, extent, keyframes, pose graph and georeference");
  info->add_option("MAPDIR", info_options->map_dir, "a saved map (RUN/map)")->required();
  info->add_flag("--check-truth", info_options->check_truth,
                 "simulated data: the keyframes' error against their sessions' ground truth");
  info->callback([info_options] { RunInfo(*info_options); });
  auto export_options = std::make_shared<MapOptions>();
  CLI::App* exp = cmd->add_subcommand("export", "The dense map as a PCD or PLY file");
  exp->add_option("MAPDIR", export_options->map_dir, "a saved map (RUN/map)")->required();
  exp->add_option("--out", export_options->out, "FILE.pcd or FILE.ply")->required();
  exp->callback([export_options] { RunExport(*export_options); });
  AddMapLocateCommand(cmd);
  AddMapMergeCommand(cmd);
}

}  // namespace galio
