#include "maps/map_store.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "common/input_error.h"
#include "drivers/files/atomic_file.h"
#include "drivers/files/map_io.h"
#include "maps/keyframe_file.h"

namespace fs = std::filesystem;

namespace galio {
namespace {

constexpr const char* kFormat = "galio-map";

std::string Join(const std::string& dir, const std::string& name) {
  return (fs::path(dir) / name).string();
}

std::string GenerationName(const char* stem, int generation, const char* ext) {
  return std::string(stem) + ".g" + std::to_string(generation) + ext;
}

// ---- fixes.csv ----

const std::string kFixesHeader =
    "session,t,east,north,up,sigma_h_m,sigma_v_m,used,map_x,map_y,map_z";

std::string FixesText(const SessionMap& map) {
  std::ostringstream out;
  out.precision(10);
  out << kFixesHeader << '\n';
  for (const MapFix& f : map.fixes) {
    out << f.session << ',' << f.t << ',' << f.antenna_enu.x() << ',' << f.antenna_enu.y() << ','
        << f.antenna_enu.z() << ',' << f.sigma_h_m << ',' << f.sigma_v_m << ',' << (f.used ? 1 : 0)
        << ',' << f.antenna_map.x() << ',' << f.antenna_map.y() << ',' << f.antenna_map.z() << '\n';
  }
  return out.str();
}

void ParseFixes(const std::string& path, SessionMap* map) {
  std::ifstream in(path);
  if (!in) throw InputError("map file '" + path + "': cannot be read");
  std::string line;
  std::getline(in, line);
  if (line != kFixesHeader) {
    throw InputError("map file '" + path + "': line 1: not the fixes header");
  }
  for (int number = 2; std::getline(in, line); ++number) {
    std::istringstream row(line);
    MapFix f;
    char c[10];
    int used = 0;
    row >> f.session >> c[0] >> f.t >> c[1] >> f.antenna_enu.x() >> c[2] >> f.antenna_enu.y() >>
        c[3] >> f.antenna_enu.z() >> c[4] >> f.sigma_h_m >> c[5] >> f.sigma_v_m >> c[6] >> used >>
        c[7] >> f.antenna_map.x() >> c[8] >> f.antenna_map.y() >> c[9] >> f.antenna_map.z();
    bool commas = true;
    for (char x : c) commas = commas && x == ',';
    if (!row || !commas || (used != 0 && used != 1) || !std::isfinite(f.t) ||
        !f.antenna_enu.allFinite() || !f.antenna_map.allFinite() || !(f.sigma_h_m >= 0) ||
        !(f.sigma_v_m >= 0)) {
      throw InputError("map file '" + path + "': line " + std::to_string(number) + ": not a fix (" +
                       kFixesHeader + ")");
    }
    f.used = used == 1;
    map->fixes.push_back(f);
  }
}

// ---- map.yaml ----

YAML::Node Vec(const Eigen::Vector3d& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  for (int i = 0; i < 3; ++i) n.push_back(v[i]);
  return n;
}

YAML::Node PoseNode(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.rotation());
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  for (double v : {T.translation().x(), T.translation().y(), T.translation().z(), q.x(), q.y(),
                   q.z(), q.w()}) {
    n.push_back(v);
  }
  return n;
}

std::string ManifestText(const SessionMap& map, int generation) {
  YAML::Node m;
  m["format"] = kFormat;
  m["version"] = kMapFormatVersion;
  m["generation"] = generation;
  m["files"]["keyframes"] = GenerationName("keyframes", generation, ".bin");
  m["files"]["fixes"] = GenerationName("fixes", generation, ".csv");
  m["files"]["dense"] = GenerationName("map", generation, ".pcd");
  const Georeference& g = map.georeference;
  m["georeference"]["georeferenced"] = g.georeferenced;
  m["georeference"]["latitude"] = g.latitude_deg;
  m["georeference"]["longitude"] = g.longitude_deg;
  m["georeference"]["altitude"] = g.altitude_m;
  m["georeference"]["T_enu_map"] = PoseNode(g.T_enu_map);
  m["georeference"]["sigma_enu_m"] = Vec(g.sigma_enu_m);
  m["counts"]["sessions"] = map.sessions.size();
  m["counts"]["keyframes"] = map.keyframes.size();
  m["counts"]["edges"] = map.edges.size();
  m["counts"]["fixes"] = map.fixes.size();
  m["counts"]["dense_points"] = map.dense.points.size();
  YAML::Node sessions(YAML::NodeType::Sequence);
  for (const MapSession& s : map.sessions) {
    YAML::Node n;
    n["id"] = s.id;
    n["start_time_utc"] = s.start_time_utc;
    n["dataset"] = s.dataset;
    n["galio_version"] = s.galio_version;
    n["gps_offset_enu_m"] = Vec(s.gps_offset_enu_m);
    n["gps_offset_sigma_m"] = Vec(s.gps_offset_sigma_m);
    sessions.push_back(n);
  }
  m["sessions"] = sessions;
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << m;
  return "# A galio map (docs/formats.md, \"A saved map\")\n" + std::string(e.c_str()) + "\n";
}

// Reads a key of map.yaml with its type checked, naming the key in the error.
class Manifest {
 public:
  explicit Manifest(const std::string& path) : path_(path) {
    try {
      root_ = YAML::LoadFile(path);
    } catch (const YAML::BadFile&) {
      throw InputError("map '" + fs::path(path).parent_path().string() +
                       "': no map.yaml (not a galio map)");
    } catch (const YAML::Exception& e) {
      Fail("", std::string("YAML error: ") + e.what());
    }
    if (!root_.IsMap()) Fail("", "not a map manifest");
  }
  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const {
    throw InputError("map file '" + path_ + "': " + (key.empty() ? "" : key + ": ") + problem);
  }
  YAML::Node At(const std::string& dotted) const {
    YAML::Node n = YAML::Clone(root_);
    std::stringstream ss(dotted);
    std::string part;
    while (std::getline(ss, part, '.')) {
      if (!n.IsMap() || !n[part]) Fail(dotted, "missing");
      n = n[part];
    }
    return n;
  }
  template <class T>
  T Get(const std::string& key) const {
    return As<T>(At(key), key);
  }
  template <class T>
  T As(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      Fail(key, "not a valid value");
    }
  }
  double Number(const YAML::Node& n, const std::string& key) const {
    const double v = As<double>(n, key);
    if (!std::isfinite(v)) Fail(key, "not a finite number");
    return v;
  }
  Eigen::Vector3d Vec3(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 3) Fail(key, "not a list of 3 numbers");
    return Eigen::Vector3d(Number(n[0], key), Number(n[1], key), Number(n[2], key));
  }
  Eigen::Isometry3d Pose(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 7) Fail(key, "not a pose [x, y, z, qx, qy, qz, qw]");
    double v[7];
    for (int i = 0; i < 7; ++i) v[i] = Number(n[i], key);
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (std::abs(q.norm() - 1.0) > 1e-6) Fail(key, "the rotation is not a unit quaternion");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    return T;
  }
  const YAML::Node& root() const { return root_; }

 private:
  std::string path_;
  YAML::Node root_;
};

void ParseManifest(const Manifest& m, SessionMap* map) {
  if (m.Get<std::string>("format") != kFormat)
    m.Fail("format", "not '" + std::string(kFormat) + "'");
  const int version = m.Get<int>("version");
  if (version != kMapFormatVersion) {
    m.Fail("version", std::to_string(version) + ": this galio reads version " +
                          std::to_string(kMapFormatVersion) +
                          (version > kMapFormatVersion
                               ? " (the map is newer)"
                               : " (the map is older: build it again with galio estimate)"));
  }
  Georeference& g = map->georeference;
  g.georeferenced = m.Get<bool>("georeference.georeferenced");
  g.latitude_deg = m.Number(m.At("georeference.latitude"), "georeference.latitude");
  g.longitude_deg = m.Number(m.At("georeference.longitude"), "georeference.longitude");
  g.altitude_m = m.Number(m.At("georeference.altitude"), "georeference.altitude");
  if (std::abs(g.latitude_deg) > 90 || std::abs(g.longitude_deg) > 180) {
    m.Fail("georeference", "latitude or longitude out of range");
  }
  g.T_enu_map = m.Pose(m.At("georeference.T_enu_map"), "georeference.T_enu_map");
  g.sigma_enu_m = m.Vec3(m.At("georeference.sigma_enu_m"), "georeference.sigma_enu_m");
  const YAML::Node sessions = m.At("sessions");
  if (!sessions.IsSequence()) m.Fail("sessions", "not a list");
  for (size_t i = 0; i < sessions.size(); ++i) {
    const std::string key = "sessions[" + std::to_string(i) + "]";
    const YAML::Node n = sessions[i];
    if (!n.IsMap() || !n["id"]) m.Fail(key, "not a session with an id");
    MapSession s;
    s.id = m.As<int>(n["id"], key + ".id");
    for (const auto& [field, value] :
         {std::pair{"start_time_utc", &s.start_time_utc}, std::pair{"dataset", &s.dataset},
          std::pair{"galio_version", &s.galio_version}}) {
      if (!n[field]) m.Fail(key + "." + field, "missing");
      *value = m.As<std::string>(n[field], key + "." + field);
    }
    for (const auto& [field, value] : {std::pair{"gps_offset_enu_m", &s.gps_offset_enu_m},
                                       std::pair{"gps_offset_sigma_m", &s.gps_offset_sigma_m}}) {
      if (!n[field]) m.Fail(key + "." + field, "missing");
      *value = m.Vec3(n[field], key + "." + field);
    }
    map->sessions.push_back(s);
  }
}

// A file name from the manifest: a plain name inside the map's folder.
std::string DataFile(const Manifest& m, const std::string& dir, const std::string& key) {
  const std::string name = m.Get<std::string>("files." + key);
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..") {
    m.Fail("files." + key, "'" + name + "' is not a file name in the map's folder");
  }
  const std::string path = Join(dir, name);
  if (!fs::is_regular_file(path)) m.Fail("files." + key, "'" + name + "' is missing");
  return path;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("map file '" + path + "': cannot be read");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The references between the parts hold: every keyframe's session exists, ids are unique,
// every edge joins two keyframes, every fix belongs to a session.
void CheckConsistent(const SessionMap& map, const std::function<void(const std::string&)>& fail) {
  std::vector<int> sessions;
  for (const MapSession& s : map.sessions) {
    if (std::find(sessions.begin(), sessions.end(), s.id) != sessions.end()) {
      fail("session " + std::to_string(s.id) + " twice");
    }
    sessions.push_back(s.id);
  }
  const auto has_session = [&](int id) {
    return std::find(sessions.begin(), sessions.end(), id) != sessions.end();
  };
  std::vector<int> ids;
  ids.reserve(map.keyframes.size());
  for (const MapKeyframe& k : map.keyframes) {
    if (!has_session(k.session)) {
      fail("keyframe " + std::to_string(k.id) + " of no session (" + std::to_string(k.session) +
           ")");
    }
    if (!k.T_map_imu.matrix().allFinite()) fail("keyframe " + std::to_string(k.id) + ": pose");
    ids.push_back(k.id);
  }
  std::sort(ids.begin(), ids.end());
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end()) fail("a keyframe id twice");
  for (const MapEdge& e : map.edges) {
    if (!std::binary_search(ids.begin(), ids.end(), e.a) ||
        !std::binary_search(ids.begin(), ids.end(), e.b)) {
      fail("an edge " + std::to_string(e.a) + " - " + std::to_string(e.b) + " to no keyframe");
    }
  }
  for (const MapFix& f : map.fixes) {
    if (!has_session(f.session)) fail("a fix of no session (" + std::to_string(f.session) + ")");
  }
}

// The generation the manifest in dir names (0: none); a damaged manifest counts as none, so
// that a new map can replace it.
int CurrentGeneration(const std::string& dir) {
  try {
    const YAML::Node m = YAML::LoadFile(Join(dir, kMapManifestFile));
    if (m["format"] && m["format"].as<std::string>() == kFormat && m["generation"]) {
      return std::max(0, m["generation"].as<int>());
    }
  } catch (const YAML::Exception&) {
  }
  return 0;
}

// Data files of other generations than `keep`: a killed write's, or the replaced map's.
void RemoveOtherGenerations(const std::string& dir, int keep) {
  static const std::regex data(R"((keyframes|fixes|map)\.g([0-9]+)\.(bin|csv|pcd)(\.tmp.*)?)");
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, m, data) && std::stoi(m[2].str()) != keep) fs::remove(e.path(), ec);
  }
}

}  // namespace

bool IsSessionMapDir(const std::string& dir) {
  return fs::is_regular_file(Join(dir, kMapManifestFile));
}

void WriteSessionMap(const std::string& dir, const SessionMap& map,
                     const std::function<void()>& before_manifest) {
  CheckConsistent(map, [](const std::string& problem) {
    throw std::invalid_argument("map not written: " + problem);
  });
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw InputError("map '" + dir + "': not a folder");
    if (!IsSessionMapDir(dir) && !fs::is_empty(dir, ec)) {
      throw InputError("map '" + dir + "': a folder that is not a galio map (no map.yaml); " +
                       "nothing written");
    }
  } else {
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error("cannot create the map folder '" + dir + "': " + ec.message());
  }
  const int generation = CurrentGeneration(dir) + 1;
  RemoveOtherGenerations(dir, generation - 1);  // what a killed write left
  const std::string keyframes = MapKeyframesBytes(map);
  WriteFileAtomically(Join(dir, GenerationName("keyframes", generation, ".bin")),
                      [&](std::ostream& out) { out.write(keyframes.data(), keyframes.size()); });
  const std::string fixes = FixesText(map);
  WriteFileAtomically(Join(dir, GenerationName("fixes", generation, ".csv")),
                      [&](std::ostream& out) { out << fixes; });
  WriteMapPcd(Join(dir, GenerationName("map", generation, ".pcd")), map.dense);
  if (before_manifest) before_manifest();
  const std::string manifest = ManifestText(map, generation);
  WriteFileAtomically(Join(dir, kMapManifestFile), [&](std::ostream& out) { out << manifest; });
  RemoveOtherGenerations(dir, generation);
}

SessionMap ReadSessionMap(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError("map '" + dir + "': no such folder");
  const Manifest manifest(Join(dir, kMapManifestFile));
  SessionMap map;
  ParseManifest(manifest, &map);
  const std::string keyframes = DataFile(manifest, dir, "keyframes");
  ParseMapKeyframes(ReadBytes(keyframes), keyframes, &map);
  ParseFixes(DataFile(manifest, dir, "fixes"), &map);
  const std::string dense = DataFile(manifest, dir, "dense");
  try {
    map.dense = ReadMapPcd(dense);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  const YAML::Node counts = manifest.At("counts");
  const auto expect = [&](const char* key, size_t n) {
    if (!counts[key] || manifest.As<size_t>(counts[key], std::string("counts.") + key) != n) {
      manifest.Fail(std::string("counts.") + key,
                    "does not match the data files (" + std::to_string(n) + ")");
    }
  };
  expect("sessions", map.sessions.size());
  expect("keyframes", map.keyframes.size());
  expect("edges", map.edges.size());
  expect("fixes", map.fixes.size());
  expect("dense_points", map.dense.points.size());
  CheckConsistent(map, [&](const std::string& problem) { manifest.Fail("", problem); });
  return map;
}

}  // namespace galio
