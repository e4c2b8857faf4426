// ParseMapKeyframes (a saved map's keyframes.gN.bin) on arbitrary bytes. Half the inputs start
// with the file's magic and version and end with the right checksum, so that the fuzzer spends
// its time on the counts and records rather than on the checksum. What is accepted must hold
// what the reader promises: finite poses with unit rotations, finite points, positive sigmas.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "common/input_error.h"
#include "maps/keyframe_file.h"

namespace {

void Check(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "accepted %s\n", what);
  std::abort();
}

uint64_t Fnv1a(const std::string& bytes) {
  uint64_t h = 1469598103934665603ull;
  for (const char c : bytes) {
    h ^= static_cast<uint8_t>(c);
    h *= 1099511628211ull;
  }
  return h;
}

bool Rigid(const Eigen::Isometry3d& T) {
  return T.matrix().allFinite() &&
         (T.rotation().transpose() * T.rotation() - Eigen::Matrix3d::Identity()).norm() < 1e-6;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  if (data[0] % 2 == 1) {
    const uint32_t version = 1;
    std::string framed = "GALIOKF1";
    framed.append(reinterpret_cast<const char*>(&version), 4);
    framed += bytes;
    const uint64_t sum = Fnv1a(framed);
    framed.append(reinterpret_cast<const char*>(&sum), 8);
    bytes = framed;
  }
  galio::SessionMap map;
  try {
    galio::ParseMapKeyframes(bytes, "fuzz.bin", &map);
  } catch (const galio::InputError&) {
    return 0;
  }
  for (const galio::MapKeyframe& k : map.keyframes) {
    Check(std::isfinite(k.t), "a time that is not finite");
    Check(Rigid(k.T_map_imu), "a pose that is not rigid");
    for (const auto* points :
         {&k.features_imu.edges, &k.features_imu.surfaces, &k.features_imu.ground}) {
      for (const Eigen::Vector3d& p : *points) Check(p.allFinite(), "a point that is not finite");
    }
  }
  for (const galio::MapEdge& e : map.edges) {
    Check(Rigid(e.T_a_b), "an edge that is not rigid");
    Check(e.sigma.allFinite() && e.sigma.minCoeff() > 0, "a sigma not > 0");
  }
  return 0;
}
