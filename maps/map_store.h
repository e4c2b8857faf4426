// A saved map on disk (docs/formats.md, "A saved map"): a folder with
//   map.yaml             the manifest: format and version, the georeference, the sessions, and
//                        the names of the data files of the current generation;
//   keyframes.gN.bin     the keyframes (poses and de-skewed features) and the pose graph's edges,
//                        binary, little-endian, with a checksum;
//   fixes.gN.csv         the GNSS fixes of every session;
//   map.gN.pcd           the dense map (binary PCD, as map.pcd of a run).
// Writing a map writes generation N+1's data files, then map.yaml atomically, then removes the
// older generation's files: whenever the writer is killed, map.yaml names a complete map (the
// previous one until the new manifest is in place).
#pragma once

#include <functional>
#include <string>

#include "estimator/mapping/session_map.h"
#include "maps/keyframe_file.h"

namespace galio {

inline constexpr const char* kMapManifestFile = "map.yaml";

// `before_manifest`, for tests: called once the new data files are written, before map.yaml.
// Creates dir when missing. Throws InputError when dir exists and is not a galio map (nor
// empty), std::invalid_argument for a map that is not consistent (a keyframe of no session,
// an edge to no keyframe, a non-finite pose), std::runtime_error for a failed write; the map
// already in dir is then what it was.
void WriteSessionMap(const std::string& dir, const SessionMap& map,
                     const std::function<void()>& before_manifest = {});

// Throws InputError naming the file and the problem: no map there, a format or version this
// galio does not read, a missing or truncated data file, a checksum that does not match, a bad
// field.
SessionMap ReadSessionMap(const std::string& dir);

// True when dir holds a map.yaml (a map, or a damaged one ReadSessionMap will say is bad).
bool IsSessionMapDir(const std::string& dir);

}  // namespace galio
