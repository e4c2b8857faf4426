#include "maps/keyframe_file.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "common/input_error.h"

namespace galio {
namespace {

constexpr char kMagic[8] = {'G', 'A', 'L', 'I', 'O', 'K', 'F', '1'};

// FNV-1a over the bytes: a truncated or altered file fails it (not a defence against forgery).
uint64_t Checksum(const std::string& bytes) {
  uint64_t h = 1469598103934665603ull;
  for (const char c : bytes) {
    h ^= static_cast<uint8_t>(c);
    h *= 1099511628211ull;
  }
  return h;
}

// ---- binary writing and reading ----

class ByteWriter {
 public:
  template <class T>
  void Put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void PutPose(const Eigen::Isometry3d& T) {
    const Eigen::Quaterniond q(T.rotation());
    for (int i = 0; i < 3; ++i) Put(T.translation()[i]);
    Put(q.x()), Put(q.y()), Put(q.z()), Put(q.w());
  }
  void PutPoints(const std::vector<Eigen::Vector3d>& points) {
    for (const Eigen::Vector3d& p : points) {
      for (int i = 0; i < 3; ++i) Put(static_cast<float>(p[i]));
    }
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  ByteReader(const std::string& bytes, std::string path) : bytes_(bytes), path_(std::move(path)) {}
  template <class T>
  T Get(const char* what) {
    if (at_ + sizeof(T) > bytes_.size()) Fail(std::string("truncated in ") + what);
    T v;
    std::memcpy(&v, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  Eigen::Isometry3d GetPose(const std::string& what) {
    double v[7];
    for (double& x : v) x = Get<double>(what.c_str());
    for (double x : v) {
      if (!std::isfinite(x)) Fail(what + ": a pose that is not finite");
    }
    Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (std::abs(q.norm() - 1.0) > 1e-6) Fail(what + ": a rotation that is not a unit quaternion");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    return T;
  }
  std::vector<Eigen::Vector3d> GetPoints(uint32_t n, const std::string& what) {
    if (at_ + static_cast<size_t>(n) * 12 > bytes_.size()) Fail("truncated in " + what);
    std::vector<Eigen::Vector3d> out(n);
    for (uint32_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) out[i][k] = Get<float>(what.c_str());
      if (!out[i].allFinite()) Fail(what + ": a point that is not finite");
    }
    return out;
  }
  size_t at() const { return at_; }
  [[noreturn]] void Fail(const std::string& problem) const {
    throw InputError("map file '" + path_ + "': " + problem);
  }

 private:
  const std::string& bytes_;
  std::string path_;
  size_t at_ = 0;
};

}  // namespace

std::string MapKeyframesBytes(const SessionMap& map) {
  ByteWriter w;
  w.bytes().append(kMagic, sizeof(kMagic));
  w.Put(static_cast<uint32_t>(kMapFormatVersion));
  w.Put(static_cast<uint32_t>(map.keyframes.size()));
  w.Put(static_cast<uint32_t>(map.edges.size()));
  for (const MapKeyframe& k : map.keyframes) {
    w.Put(static_cast<int32_t>(k.id));
    w.Put(static_cast<int32_t>(k.session));
    w.Put(k.t);
    w.PutPose(k.T_map_imu);
    const FeatureCloud& f = k.features_imu;
    for (const auto* points : {&f.edges, &f.surfaces, &f.ground}) {
      w.Put(static_cast<uint32_t>(points->size()));
    }
    for (const auto* points : {&f.edges, &f.surfaces, &f.ground}) w.PutPoints(*points);
  }
  for (const MapEdge& e : map.edges) {
    w.Put(static_cast<int32_t>(e.kind));
    w.Put(static_cast<int32_t>(e.a));
    w.Put(static_cast<int32_t>(e.b));
    w.PutPose(e.T_a_b);
    for (int i = 0; i < 6; ++i) w.Put(e.sigma[i]);
  }
  w.Put(Checksum(w.bytes()));
  return w.bytes();
}

void ParseMapKeyframes(const std::string& bytes, const std::string& path, SessionMap* map) {
  ByteReader r(bytes, path);
  if (bytes.size() < sizeof(kMagic) + 8 || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    r.Fail("not a galio keyframe file (bad magic)");
  }
  uint64_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
  if (Checksum(bytes.substr(0, bytes.size() - 8)) != stored) {
    r.Fail("checksum mismatch: the file is truncated or damaged");
  }
  for (size_t i = 0; i < sizeof(kMagic); ++i) r.Get<char>("the header");
  const uint32_t version = r.Get<uint32_t>("the header");
  if (version != static_cast<uint32_t>(kMapFormatVersion)) {
    r.Fail("version " + std::to_string(version) + ", this galio reads version " +
           std::to_string(kMapFormatVersion));
  }
  const uint32_t keyframes = r.Get<uint32_t>("the header"), edges = r.Get<uint32_t>("the header");
  // Each keyframe takes at least 80 bytes, each edge 116: counts beyond the size are damage.
  if (static_cast<uint64_t>(keyframes) * 80 + static_cast<uint64_t>(edges) * 116 > bytes.size()) {
    r.Fail("counts larger than the file (" + std::to_string(keyframes) + " keyframes, " +
           std::to_string(edges) + " edges)");
  }
  map->keyframes.resize(keyframes);
  for (uint32_t i = 0; i < keyframes; ++i) {
    const std::string what = "keyframe " + std::to_string(i);
    MapKeyframe& k = map->keyframes[i];
    k.id = r.Get<int32_t>(what.c_str());
    k.session = r.Get<int32_t>(what.c_str());
    k.t = r.Get<double>(what.c_str());
    if (!std::isfinite(k.t)) r.Fail(what + ": a time that is not finite");
    k.T_map_imu = r.GetPose(what);
    uint32_t n[3];
    for (uint32_t& c : n) c = r.Get<uint32_t>(what.c_str());
    k.features_imu.edges = r.GetPoints(n[0], what);
    k.features_imu.surfaces = r.GetPoints(n[1], what);
    k.features_imu.ground = r.GetPoints(n[2], what);
  }
  map->edges.resize(edges);
  for (uint32_t i = 0; i < edges; ++i) {
    const std::string what = "edge " + std::to_string(i);
    MapEdge& e = map->edges[i];
    const int32_t kind = r.Get<int32_t>(what.c_str());
    if (kind < 0 || kind > static_cast<int32_t>(MapEdge::Kind::kInterSession)) {
      r.Fail(what + ": unknown kind " + std::to_string(kind));
    }
    e.kind = static_cast<MapEdge::Kind>(kind);
    e.a = r.Get<int32_t>(what.c_str());
    e.b = r.Get<int32_t>(what.c_str());
    e.T_a_b = r.GetPose(what);
    for (int k = 0; k < 6; ++k) e.sigma[k] = r.Get<double>(what.c_str());
    if (!(e.sigma.minCoeff() > 0) || !e.sigma.allFinite()) r.Fail(what + ": a sigma not > 0");
  }
  if (r.at() + 8 != bytes.size()) r.Fail("bytes left over after the last edge");
}

}  // namespace galio
