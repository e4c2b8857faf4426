// Loading the world: the generated MJCF and scenes/vehicle.xml go through MuJoCo's virtual file
// system, so nothing is written to disk; the height field is filled from the terrain afterwards.
#include "sim/mujoco_world.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "sim/hfield_contact.h"

namespace galio {
namespace {

constexpr char kWorldFile[] = "world.xml";

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read vehicle model " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void AddToVfs(mjVFS* vfs, const char* name, const std::string& text) {
  if (mj_makeEmptyFileVFS(vfs, name, static_cast<int>(text.size())) != 0) {
    throw std::runtime_error(std::string("MuJoCo VFS: cannot add ") + name);
  }
  const int i = mj_findFileVFS(vfs, name);
  std::memcpy(vfs->filedata[i], text.data(), text.size());
}

}  // namespace

HfieldGrid MakeHfieldGrid(const Scene& scene, int max_samples) {
  const Eigen::Vector2d extent = scene.max_xy - scene.min_xy;
  if (!(extent.x() > 0 && extent.y() > 0)) throw std::runtime_error("scene has an empty extent");
  if (!(scene.terrain.cell_m > 0)) throw std::runtime_error("terrain.cell_m must be > 0");
  HfieldGrid g;
  g.min_xy = scene.min_xy;
  auto samples = [&](double len) {
    const double n = std::ceil(len / scene.terrain.cell_m) + 1;
    return static_cast<int>(std::clamp(n, 2.0, static_cast<double>(max_samples)));
  };
  g.ncol = samples(extent.x());
  g.nrow = samples(extent.y());
  g.step_x = extent.x() / (g.ncol - 1);
  g.step_y = extent.y() / (g.nrow - 1);
  g.z_min = 1e300;
  g.z_max = -1e300;
  for (int r = 0; r < g.nrow; ++r) {
    for (int c = 0; c < g.ncol; ++c) {
      const double z =
          scene.terrain.Height(g.min_xy.x() + c * g.step_x, g.min_xy.y() + r * g.step_y);
      g.z_min = std::min(g.z_min, z);
      g.z_max = std::max(g.z_max, z);
    }
  }
  return g;
}

MujocoWorld::MujocoWorld(const Scene& scene, const MujocoWorldOptions& options)
    : terrain_(scene.terrain),
      movers_(options.scenery ? scene.movers : std::vector<MovingVehicle>{}) {
  InstallSmoothHfieldContact();  // the wheels roll on a C1 surface, not on triangle prisms
  grid_ = MakeHfieldGrid(scene, options.max_hfield_samples);
  xml_ = WorldXml(scene, grid_, options);
  const std::string vehicle_path =
      options.vehicle_xml.empty() ? ScenesDirectory() + "/" + kVehicleXmlFile : options.vehicle_xml;

  // mjVFS holds fixed arrays of 2000 file names: too large for the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  char error[1000] = "";
  try {
    AddToVfs(vfs.get(), kWorldFile, xml_);
    AddToVfs(vfs.get(), kVehicleXmlFile, ReadFile(vehicle_path));
    model_ = mj_loadXML(kWorldFile, vfs.get(), error, sizeof(error));
  } catch (...) {
    mj_deleteVFS(vfs.get());
    throw;
  }
  mj_deleteVFS(vfs.get());
  if (!model_)
    throw std::runtime_error("MuJoCo cannot load the world model: " + std::string(error));
  FillHfield();
  data_ = mj_makeData(model_);
  for (size_t i = 0; i < movers_.size(); ++i) {
    const int body = Id(mjOBJ_BODY, "mover" + std::to_string(i));
    mover_mocap_.push_back(model_->body_mocapid[body]);
  }
  PlaceMovers(0.0);
  mj_forward(model_, data_);
}

MujocoWorld::~MujocoWorld() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

int MujocoWorld::Id(mjtObj type, const std::string& name) const {
  const int id = mj_name2id(model_, type, name.c_str());
  if (id < 0) throw std::runtime_error("MuJoCo model has no object named " + name);
  return id;
}

void MujocoWorld::FillHfield() {
  // Row r holds y = min_y + r * step_y, column c holds x = min_x + c * step_x; MuJoCo maps the
  // normalised samples [0, 1] to [pos.z, pos.z + elevation].
  const int id = Id(mjOBJ_HFIELD, "terrain");
  float* data = model_->hfield_data + model_->hfield_adr[id];
  const double range = std::max(grid_.z_max - grid_.z_min, 1e-3);
  for (int r = 0; r < grid_.nrow; ++r) {
    for (int c = 0; c < grid_.ncol; ++c) {
      const double z =
          terrain_.Height(grid_.min_xy.x() + c * grid_.step_x, grid_.min_xy.y() + r * grid_.step_y);
      data[r * grid_.ncol + c] = static_cast<float>((z - grid_.z_min) / range);
    }
  }
}

void MujocoWorld::PlaceMovers(double t) {
  for (size_t i = 0; i < movers_.size(); ++i) {
    const MoverPose p = MoverPoseAt(movers_[i], t);
    mjtNum* pos = data_->mocap_pos + 3 * mover_mocap_[i];
    mjtNum* quat = data_->mocap_quat + 4 * mover_mocap_[i];
    pos[0] = p.xy.x();
    pos[1] = p.xy.y();
    pos[2] = terrain_.Height(p.xy.x(), p.xy.y());
    quat[0] = std::cos(0.5 * p.yaw_rad);
    quat[1] = quat[2] = 0;
    quat[3] = std::sin(0.5 * p.yaw_rad);
  }
}

void MujocoWorld::PlaceCar(const Eigen::Vector2d& xy, double yaw_rad, double clearance_m) {
  const int joint = Id(mjOBJ_JOINT, "chassis");
  const double radius = model_->geom_size[3 * Id(mjOBJ_GEOM, "rl_tyre")];
  const mjtNum* front = model_->body_pos + 3 * Id(mjOBJ_BODY, "fl_corner");
  const mjtNum* rear = model_->body_pos + 3 * Id(mjOBJ_BODY, "rl_corner");
  const Eigen::Vector2d fwd(std::cos(yaw_rad), std::sin(yaw_rad)), left(-fwd.y(), fwd.x());
  auto ground = [&](double dx, double dy) {
    const Eigen::Vector2d p = xy + dx * fwd + dy * left;
    return terrain_.Height(p.x(), p.y());
  };
  // Pitch and roll of the plane through the four wheel contacts, so settling is short.
  const double hfl = ground(front[0], front[1]), hfr = ground(front[0], -front[1]);
  const double hrl = ground(rear[0], rear[1]), hrr = ground(rear[0], -rear[1]);
  const double pitch = std::atan2(0.5 * (hrl + hrr - hfl - hfr), front[0] - rear[0]);
  const double roll = std::atan2(0.5 * (hfl + hrl - hfr - hrr), 2.0 * front[1]);
  const double z = std::max({hfl, hfr, hrl, hrr}) + radius + clearance_m;
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  mj_resetData(model_, data_);
  mjtNum* qpos = data_->qpos + model_->jnt_qposadr[joint];
  qpos[0] = xy.x();
  qpos[1] = xy.y();
  qpos[2] = z;
  qpos[3] = q.w();
  qpos[4] = q.x();
  qpos[5] = q.y();
  qpos[6] = q.z();
  PlaceMovers(0.0);
  mj_forward(model_, data_);
}

}  // namespace galio
