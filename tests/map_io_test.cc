// Saved maps: map.pcd + origin.yaml round trip, PCL reads map.pcd as x y z intensity with an
// identity viewpoint, every missing or corrupt file is an error naming it, and writes are
// atomic (a failed write leaves the previous file and no temporary one).
#include "drivers/files/map_io.h"

#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/files/atomic_file.h"

namespace galio {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test, removed afterwards.
class MapIo : public ::testing::Test {
 protected:
  void SetUp() override {
    // Named by process and test: several people may run the tests on one machine.
    dir_ = fs::temp_directory_path() /
           ("galio_map_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::string dir() const { return dir_.string(); }

  // Only the files named; no temporary left behind.
  std::vector<std::string> Files() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  fs::path dir_;
};

MapCloud MakeMap() {
  MapCloud map;
  for (int i = 0; i < 2000; ++i) {
    map.points.push_back({-800.0f + 0.731f * i, 1200.25f - 0.113f * i, -3.5f + 0.004f * i,
                          static_cast<float>(i % 256) + 0.5f});
  }
  return map;
}

// Runs f, which must throw std::runtime_error with a message containing every needle.
template <class F>
void ExpectErrorMentioning(F f, const std::vector<std::string>& needles) {
  try {
    f();
    ADD_FAILURE() << "expected an error";
  } catch (const std::runtime_error& e) {
    for (const std::string& n : needles) {
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos)
          << "'" << e.what() << "' does not mention '" << n << "'";
    }
  }
}

TEST_F(MapIo, RoundTrip) {
  const MapCloud map = MakeMap();
  const MapOrigin origin{53.5461234567, 9.9661234567, 41.2345};
  WriteMap(dir(), map, origin);
  EXPECT_EQ(Files(), (std::vector<std::string>{"map.pcd", "origin.yaml"}));
  const SavedMap back = ReadMap(dir());
  ASSERT_EQ(back.cloud.points.size(), map.points.size());
  for (size_t i = 0; i < map.points.size(); ++i) {
    EXPECT_EQ(back.cloud.points[i].x, map.points[i].x);
    EXPECT_EQ(back.cloud.points[i].y, map.points[i].y);
    EXPECT_EQ(back.cloud.points[i].z, map.points[i].z);
    EXPECT_EQ(back.cloud.points[i].intensity, map.points[i].intensity);
  }
  // 1e-10 deg is 0.01 mm: the text keeps the origin to far better than any use needs.
  EXPECT_NEAR(back.origin.latitude_deg, origin.latitude_deg, 1e-10);
  EXPECT_NEAR(back.origin.longitude_deg, origin.longitude_deg, 1e-10);
  EXPECT_NEAR(back.origin.altitude_m, origin.altitude_m, 1e-4);
  // An empty map is a valid map.
  WriteMapPcd(Path("empty.pcd"), MapCloud());
  EXPECT_TRUE(ReadMapPcd(Path("empty.pcd")).points.empty());
}

TEST_F(MapIo, PclReadsTheMapWithIdentityViewpoint) {
  const MapCloud map = MakeMap();
  WriteMapPcd(Path("map.pcd"), map);
  pcl::PCLPointCloud2 cloud;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  ASSERT_EQ(pcl::io::loadPCDFile(Path("map.pcd"), cloud, origin, orientation), 0);
  ASSERT_EQ(cloud.width * cloud.height, map.points.size());
  ASSERT_EQ(cloud.fields.size(), 4u);
  const char* names[] = {"x", "y", "z", "intensity"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(cloud.fields[i].name, names[i]);
    EXPECT_EQ(cloud.fields[i].datatype, pcl::PCLPointField::FLOAT32);
  }
  EXPECT_EQ(origin, Eigen::Vector4f::Zero());
  EXPECT_TRUE(orientation.isApprox(Eigen::Quaternionf::Identity()));
  for (size_t i = 0; i < map.points.size(); i += 131) {
    float xyzi[4];
    std::memcpy(xyzi, cloud.data.data() + i * cloud.point_step, sizeof(xyzi));
    EXPECT_EQ(xyzi[0], map.points[i].x);
    EXPECT_EQ(xyzi[2], map.points[i].z);
    EXPECT_EQ(xyzi[3], map.points[i].intensity);
  }
}

TEST_F(MapIo, PclReadsTheExportedPly) {
  const MapCloud map = MakeMap();
  WriteMapPly(Path("map.ply"), map);
  pcl::PCLPointCloud2 cloud;
  ASSERT_EQ(pcl::io::loadPLYFile(Path("map.ply"), cloud), 0);
  ASSERT_EQ(cloud.width * cloud.height, map.points.size());
  ASSERT_GE(cloud.fields.size(), 4u);
  EXPECT_EQ(cloud.fields[0].name, "x");
  EXPECT_EQ(cloud.fields[3].name, "intensity");
  for (size_t i = 0; i < map.points.size(); i += 131) {
    float xyzi[4];
    std::memcpy(xyzi, cloud.data.data() + i * cloud.point_step, sizeof(xyzi));
    EXPECT_EQ(xyzi[0], map.points[i].x);
    EXPECT_EQ(xyzi[1], map.points[i].y);
    EXPECT_EQ(xyzi[3], map.points[i].intensity);
  }
}

TEST_F(MapIo, OriginYamlIsReadableAndChecked) {
  WriteOriginYaml(Path("origin.yaml"), -33.9, 151.2, 12.5);
  std::ifstream in(Path("origin.yaml"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("frame: ENU"), std::string::npos);
  EXPECT_NE(text.find("latitude: -33.9"), std::string::npos);
  EXPECT_THROW(WriteOriginYaml(Path("bad.yaml"), 91, 0, 0), std::invalid_argument);
  EXPECT_THROW(WriteOriginYaml(Path("bad.yaml"), 0, 0, std::nan("")), std::invalid_argument);
  EXPECT_FALSE(fs::exists(Path("bad.yaml")));

  const std::string path = Path("o.yaml");
  const std::pair<std::string, std::string> cases[] = {
      {"latitude: 1\nlongitude: 2\nframe: ENU\n", "'altitude'"},
      {"latitude: north\nlongitude: 2\naltitude: 3\nframe: ENU\n", "'latitude' is not a number"},
      {"latitude: 95\nlongitude: 2\naltitude: 3\nframe: ENU\n", "out of range"},
      {"latitude: 1\nlongitude: 2\naltitude: 3\nframe: NED\n", "ENU"},
      {"latitude: 1\nlongitude: 2\naltitude: 3\n", "ENU"},
      {"latitude: [1\n", "not valid YAML"},
      {"- 1\n- 2\n", "expected keys"},
  };
  for (const auto& [content, problem] : cases) {
    std::ofstream(path) << content;
    ExpectErrorMentioning([&] { ReadOriginYaml(path); }, {path, problem});
  }
}

TEST_F(MapIo, MissingOrCorruptFilesAreErrorsNamingThem) {
  WriteMap(dir(), MakeMap(), MapOrigin{10, 20, 30});
  const std::string pcd = Path("map.pcd"), yaml = Path("origin.yaml");

  fs::remove(yaml);
  ExpectErrorMentioning([&] { ReadMap(dir()); }, {yaml, "cannot open"});
  WriteOriginYaml(yaml, 10, 20, 30);

  fs::resize_file(pcd, fs::file_size(pcd) - 7);
  ExpectErrorMentioning([&] { ReadMap(dir()); }, {pcd, "truncated"});

  // A corrupt POINTS count is caught before anything is allocated for it (WIDTH agrees with
  // it, or the header's contradiction would be the error).
  std::ofstream(pcd, std::ios::binary)
      << "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
         "WIDTH 999999999999\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 999999999999\n"
         "DATA binary\n"
      << std::string(16, '\0');
  ExpectErrorMentioning([&] { ReadMap(dir()); }, {pcd, "truncated"});

  std::ofstream(pcd, std::ios::binary) << "this is not a point cloud\n";
  ExpectErrorMentioning([&] { ReadMap(dir()); }, {pcd});

  MapCloud bad;
  bad.points.push_back({1, 2, std::nanf(""), 0});
  WriteMapPcd(pcd, bad);
  ExpectErrorMentioning([&] { ReadMap(dir()); }, {pcd, "not finite"});

  fs::remove(pcd);
  ExpectErrorMentioning([&] { ReadMap(dir()); }, {pcd, "cannot open"});
}

TEST_F(MapIo, WritesAreAtomic) {
  const MapCloud map = MakeMap();
  WriteMapPcd(Path("map.pcd"), map);
  const auto size = fs::file_size(Path("map.pcd"));
  // A writer that fails midway leaves the previous file as it was and no temporary file.
  EXPECT_THROW(WriteFileAtomically(Path("map.pcd"),
                                   [](std::ostream& out) {
                                     out << "partial";
                                     throw std::runtime_error("interrupted");
                                   }),
               std::runtime_error);
  EXPECT_EQ(fs::file_size(Path("map.pcd")), size);
  EXPECT_EQ(ReadMapPcd(Path("map.pcd")).points.size(), map.points.size());
  EXPECT_EQ(Files(), std::vector<std::string>{"map.pcd"});
  // An unwritable place is an error naming the file.
  const std::string nowhere = Path("no/such/folder/map.pcd");
  ExpectErrorMentioning([&] { WriteMapPcd(nowhere, map); }, {nowhere});
}

}  // namespace
}  // namespace galio
