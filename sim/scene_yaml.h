// Reads one YAML map of a scene file key by key, checking types, units and ranges. Every key
// of the map must be read before Finish(), so a misspelt key, or a key that belongs to another
// kind of object, is reported instead of silently ignored. Errors are ConfigError with the
// message "<file>: <path>.<key>: <problem>", e.g. "scenes/x.yaml: boxes[3].size: ...".
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <set>
#include <string>
#include <vector>

#include "sensor_models/ray_query.h"

namespace galio {

// A closed interval; a YAML scalar v reads as [v, v], a pair [a, b] as [a, b] with a <= b.
struct Interval {
  double lo = 0;
  double hi = 0;
  double At(double u) const { return lo + u * (hi - lo); }  // u in [0, 1]
};

// Material from its name as written by MaterialName(): "asphalt", "concrete", ...
// Returns false for an unknown name.
bool MaterialFromName(const std::string& name, Material* material);

class SceneYaml;
struct Scene;

// The entries of a `movers:` list (scenes/README.md) added to scene->movers; a scenario's
// traffic uses the same. A mover `along_route` needs scene->route.
void ReadMovers(std::vector<SceneYaml> list, Scene* scene);

class SceneYaml {
 public:
  // `path` is the key path of `node` within the file ("" for the document root).
  SceneYaml(YAML::Node node, std::string file, std::string path);

  // Parses a file; a missing file or a YAML syntax error is a ConfigError naming the file.
  static SceneYaml Load(const std::string& file);

  bool Has(const std::string& key) const;

  // Scalars. lo/hi bound the accepted value (inclusive); a value outside is an error.
  double Double(const std::string& key, double fallback, double lo, double hi);
  double RequiredDouble(const std::string& key, double lo, double hi);
  bool Bool(const std::string& key, bool fallback);
  std::string String(const std::string& key, const std::string& fallback);
  std::string RequiredString(const std::string& key);
  Material MaterialOf(const std::string& key, Material fallback);

  // Fixed-size vectors written as [x, y] or [x, y, z]; each component within [lo, hi].
  Eigen::Vector2d Vec2(const std::string& key, const Eigen::Vector2d& fallback, double lo,
                       double hi);
  Eigen::Vector2d RequiredVec2(const std::string& key, double lo, double hi);
  Eigen::Vector3d Vec3(const std::string& key, const Eigen::Vector3d& fallback, double lo,
                       double hi);
  Eigen::Vector3d RequiredVec3(const std::string& key, double lo, double hi);

  // A value or a [min, max] pair, both ends within [lo, hi].
  Interval Range(const std::string& key, const Interval& fallback, double lo, double hi);
  Interval RequiredRange(const std::string& key, double lo, double hi);

  // A required list of [x, y] points with at least min_count entries.
  std::vector<Eigen::Vector2d> Points(const std::string& key, size_t min_count, double lo,
                                      double hi);

  // A nested map (an empty one when the key is absent) and a list of maps (empty if absent).
  SceneYaml Map(const std::string& key);
  std::vector<SceneYaml> List(const std::string& key);

  // The value of a key as it is (an empty node when absent), for maps whose keys are not known
  // in advance (a scenario's `set:` of any parameter); the key counts as read.
  YAML::Node Raw(const std::string& key) { return Take(key, false); }

  // Throws for the first key of this map that was never read.
  void Finish() const;

  // Throws ConfigError "<file>: <path>.<key>: <problem>" (key may be empty).
  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  std::string KeyPath(const std::string& key) const;

 private:
  YAML::Node Take(const std::string& key, bool required);
  double Number(const YAML::Node& node, const std::string& key, double lo, double hi) const;
  std::vector<double> Numbers(const YAML::Node& node, const std::string& key, size_t count,
                              double lo, double hi) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::set<std::string> read_;
};

}  // namespace galio
