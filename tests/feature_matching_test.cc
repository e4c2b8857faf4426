// The pieces under ScanToMap: neighbour fits against a general eigensolver, line and plane
// matching with its rejections, the match cache, the degeneracy analysis, and the residuals
// handed to an outside Ceres problem.
#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "common/units.h"
#include "estimator/factors/pose_manifold.h"
#include "estimator/geometry/so3.h"
#include "estimator/registration/degeneracy.h"
#include "estimator/registration/feature_residuals.h"
#include "estimator/registration/gauss_newton.h"
#include "estimator/registration/match_cache.h"
#include "estimator/registration/neighbor_fit.h"

namespace galio {
namespace {

// Five points spread by `spread` along the columns of `axes` (scaled per axis), offset to c.
std::vector<Eigen::Vector3d> Cloud(const Eigen::Vector3d& c, const Eigen::Matrix3d& axes,
                                   const Eigen::Vector3d& spread, std::mt19937_64* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Eigen::Vector3d> points(5);
  for (auto& p : points) {
    p = c +
        axes * Eigen::Vector3d(spread.x() * n(*rng), spread.y() * n(*rng), spread.z() * n(*rng));
  }
  return points;
}

TEST(NeighborFit, AgreesWithAGeneralEigensolver) {
  std::mt19937_64 rng(4);
  int planes = 0, lines = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Matrix3d axes = ExpSO3(Eigen::Vector3d::Random() * 3);
    // Anything from blobs to flat planes and thin lines.
    const Eigen::Vector3d spread(0.3, std::pow(10.0, -2.0 * (trial % 7) / 6.0) * 0.3,
                                 std::pow(10.0, -3.0 * (trial % 5) / 4.0) * 0.1);
    const auto points = Cloud(Eigen::Vector3d(50, -20, 3), axes, spread, &rng);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : points) mean += p / 5.0;
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (const auto& p : points) C += (p - mean) * (p - mean).transpose() / 5.0;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
    const Eigen::Vector3d lambda = eig.eigenvalues();
    const double scale = lambda[2];

    // Power iteration is exact only with separated eigenvalues, which is when the matcher
    // accepts a fit (plane: lambda1 > 10 lambda0, line: lambda2 > 3 lambda1). Otherwise the
    // Rayleigh quotient errs on the safe side: a plane looks less flat, a line less thin.
    const NeighborFit plane = FitPlane(points.data(), 5);
    ASSERT_TRUE(plane.valid);
    EXPECT_LT((plane.centroid - mean).norm(), 1e-12);
    EXPECT_GE(plane.eigenvalues[0], lambda[0] - 1e-12 * scale);
    if (lambda[1] > 10 * lambda[0]) {
      EXPECT_LT((plane.eigenvalues - lambda).cwiseAbs().maxCoeff(), 1e-5 * scale);
      EXPECT_GT(std::abs(plane.direction.dot(eig.eigenvectors().col(0))), 1 - 1e-5);
      ++planes;
    }
    const NeighborFit line = FitLine(points.data(), 5);
    ASSERT_TRUE(line.valid);
    EXPECT_LE(line.eigenvalues[2], lambda[2] + 1e-12 * scale);
    if (lambda[2] > 3 * lambda[1]) {
      EXPECT_LT((line.eigenvalues - lambda).cwiseAbs().maxCoeff(), 1e-5 * scale);
      EXPECT_GT(std::abs(line.direction.dot(eig.eigenvectors().col(2))), 1 - 1e-5);
      ++lines;
    }
  }
  EXPECT_GT(planes, 500);
  EXPECT_GT(lines, 500);
  // Coincident points define nothing.
  const std::vector<Eigen::Vector3d> same(5, Eigen::Vector3d(1, 2, 3));
  EXPECT_FALSE(FitPlane(same.data(), 5).valid);
  EXPECT_FALSE(FitLine(same.data(), 5).valid);
}

// A map with a ground grid (z = 0, 0.25 m spacing), a wall (x = 5) and a vertical edge line
// at (2, 2), plus a surface patch that is only one horizontal row of points.
VoxelMap TestMap() {
  VoxelMapConfig config;
  config.max_merge = 1;
  VoxelMap map(config);
  std::vector<Eigen::Vector3d> ground, surface, edge;
  for (double x = -3; x <= 3; x += 0.25) {
    for (double y = -3; y <= 3; y += 0.25) ground.emplace_back(x, y, 0.0);
  }
  for (double y = -3; y <= 3; y += 0.25) {
    for (double z = 0.5; z <= 3; z += 0.25) surface.emplace_back(5.0, y, z);
  }
  for (double y = 10; y <= 14; y += 0.2) surface.emplace_back(-5.0, y, 1.0);  // a single row
  for (double z = 0.1; z <= 3; z += 0.1) edge.emplace_back(2.0, 2.0, z);
  map.Insert(FeatureClass::kGround, ground);
  map.Insert(FeatureClass::kSurface, surface);
  map.Insert(FeatureClass::kEdge, edge);
  return map;
}

TEST(CorrespondenceFinder, MatchesPlanesAndLinesAndRejectsWhatIsNeither) {
  const VoxelMap map = TestMap();
  const CorrespondenceFinder finder(CorrespondenceConfig{});
  const Eigen::Isometry3d T = Eigen::Isometry3d::Identity();

  const auto ground = finder.MatchPlane(FeatureClass::kGround, {0.4, -0.3, 0.05}, T, map);
  ASSERT_TRUE(ground.has_value());
  EXPECT_GT(std::abs(ground->normal_world.z()), 1 - 1e-12);
  EXPECT_NEAR(ground->normal_world.dot(Eigen::Vector3d(0.4, -0.3, 0.05)) + ground->offset,
              0.05 * ground->normal_world.z(), 1e-12);
  EXPECT_EQ(ground->feature_class, FeatureClass::kGround);
  EXPECT_DOUBLE_EQ(ground->weight, 1.0 / CorrespondenceConfig{}.sigma_ground_m);

  const auto wall = finder.MatchPlane(FeatureClass::kSurface, {4.9, 0.1, 1.3}, T, map);
  ASSERT_TRUE(wall.has_value());
  EXPECT_GT(std::abs(wall->normal_world.x()), 1 - 1e-12);

  // Ground points do not match the surface class, and a row of points is no plane.
  EXPECT_FALSE(finder.MatchPlane(FeatureClass::kSurface, {0.4, -0.3, 0.0}, T, map).has_value());
  EXPECT_FALSE(finder.MatchPlane(FeatureClass::kSurface, {-5.0, 12.0, 1.05}, T, map).has_value());
  // Beyond max_point_distance_m from the wall (but with neighbours within the radius: no).
  EXPECT_FALSE(finder.MatchPlane(FeatureClass::kSurface, {3.95, 0.0, 1.0}, T, map).has_value());

  const auto line = finder.MatchEdge({2.1, 1.9, 1.0}, T, map);
  ASSERT_TRUE(line.has_value());
  EXPECT_GT(std::abs(line->direction_world.z()), 1 - 1e-12);
  EXPECT_LT((line->line_point_world.head<2>() - Eigen::Vector2d(2, 2)).norm(), 1e-12);

  // The pose moves the body point: the same world point matches from a displaced body.
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.translation() << 1, 1, 0;
  EXPECT_TRUE(finder.MatchEdge({1.1, 0.9, 1.0}, moved, map).has_value());
  EXPECT_FALSE(finder.MatchEdge({1.1, 0.9, 1.0}, T, map).has_value());
}

// A mast 60 m away as one ring sees it from a moving car: its sightings lie at about one
// height, scattered across the mast by the firing columns (0.2 deg, 0.2 m there). The edge fit
// runs along that scatter; the pole match is the mast's vertical axis.
TEST(CorrespondenceFinder, MatchesPolesToTheVerticalThroughTheirSightings) {
  VoxelMapConfig config;
  config.max_merge = 1;
  VoxelMap map(config);
  std::vector<Eigen::Vector3d> mast, wide;
  for (int i = 0; i < 5; ++i)
    mast.emplace_back(60.0 + 0.01 * (i % 2), -0.2 + 0.1 * i, 4.0 + 0.01 * i);
  for (int i = 0; i < 6; ++i) wide.emplace_back(-40.0, 0.7 * i, 6.0);  // sightings 0.7 m apart
  map.Insert(FeatureClass::kEdge, mast);
  map.Insert(FeatureClass::kEdge, wide);
  const CorrespondenceFinder finder(CorrespondenceConfig{});
  const Eigen::Isometry3d T = Eigen::Isometry3d::Identity();

  const auto edge = finder.MatchEdge({60.0, 0.05, 4.0}, T, map);
  ASSERT_TRUE(edge.has_value());
  EXPECT_GT(std::abs(edge->direction_world.y()), 0.99);  // across the mast
  const auto pole = finder.MatchPole({60.0, 0.05, 4.0}, T, map);
  ASSERT_TRUE(pole.has_value());
  EXPECT_EQ(pole->direction_world, Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(pole->line_point_world.x(), 60.005, 0.01);
  EXPECT_NEAR(pole->line_point_world.y(), 0.0, 1e-6);  // the map stores floats
  EXPECT_DOUBLE_EQ(pole->weight, 1.0 / CorrespondenceConfig{}.sigma_pole_m);
  // Its residual is horizontal: the same point 1 m higher matches the same axis.
  const auto higher = finder.MatchPole({60.0, 0.05, 4.9}, T, map);
  ASSERT_TRUE(higher.has_value());
  EXPECT_LT((higher->line_point_world - pole->line_point_world).head<2>().norm(), 1e-9);
  // Neighbours spread wider than pole_max_spread_m (0.57 m RMS here) are no pole.
  EXPECT_FALSE(finder.MatchPole({-40.0, 2.1, 6.0}, T, map).has_value());
  // Nothing near: no match.
  EXPECT_FALSE(finder.MatchPole({30.0, 0.0, 4.0}, T, map).has_value());

  FeatureCloud scan;
  scan.poles = {{60.0, 0.05, 4.0}, {30.0, 0.0, 4.0}};
  MatchCache cache(scan);
  EXPECT_EQ(cache.Update(finder, T, map, 0.02), 2);
  const Correspondences c = cache.Collect();
  ASSERT_EQ(c.lines.size(), 1u);
  EXPECT_EQ(c.lines[0].direction_world, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(finder.Find(scan, T, map).lines.size(), 1u);
}

TEST(MatchCache, SearchesAgainOnlyWhatMoved) {
  const VoxelMap map = TestMap();
  const CorrespondenceFinder finder(CorrespondenceConfig{});
  FeatureCloud scan;
  scan.ground = {{0.4, -0.3, 0.0}, {1.0, 1.0, 0.0}, {-1.0, 0.5, 0.0}};
  scan.surfaces = {{4.9, 0.1, 1.3}};
  scan.edges = {{2.0, 2.0, 1.5}};
  MatchCache cache(scan);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  EXPECT_EQ(cache.Update(finder, T, map, 0.02), 5);
  EXPECT_EQ(cache.Collect().Total(), 5);
  T.translation() << 0.01, 0, 0;  // moves every point by 1 cm
  EXPECT_EQ(cache.Update(finder, T, map, 0.02), 0);
  // A turn about the z axis through the origin moves far points more than near ones; distances
  // count from where each point was last matched (the identity: 1 cm was not enough).
  T = Eigen::Isometry3d::Identity();
  T.linear() = ExpSO3(Eigen::Vector3d(0, 0, 0.03 / 4.9));  // 3 cm at the wall, 1.7 cm at the edge
  EXPECT_EQ(cache.Update(finder, T, map, 0.02), 1);
  T.linear() = ExpSO3(Eigen::Vector3d(0, 0, 0.03 / 2.9));  // now 2.9 cm at the edge
  EXPECT_EQ(cache.Update(finder, T, map, 0.02), 2);        // the wall point moved 2 cm again
  const Correspondences c = cache.Collect();
  EXPECT_EQ(c.count[0], 1);
  EXPECT_EQ(c.count[1], 1);
  EXPECT_EQ(c.count[2], 3);
}

// Information of plane residuals of 5 cm sigma for points p with normals n.
Eigen::Matrix<double, 6, 6> PlaneInformation(const std::vector<Eigen::Vector3d>& points,
                                             const std::vector<Eigen::Vector3d>& normals) {
  Correspondences c;
  for (size_t i = 0; i < points.size(); ++i) {
    c.planes.push_back(
        {points[i], normals[i], -normals[i].dot(points[i]), 1.0 / 0.05, FeatureClass::kSurface});
  }
  RobustLossConfig none;
  none.type = RobustLossType::kNone;
  return LinearizeFeatures(c, none, Eigen::Isometry3d::Identity()).information;
}

TEST(Degeneracy, FindsTheDirectionsPlanesLeaveFree) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-20, 20);
  std::vector<Eigen::Vector3d> points, normals;
  // Corridor: walls y = +-3 up to 3 m high and the ground, spread along x (body at 1.8 m).
  for (int i = 0; i < 300; ++i) {
    const double x = u(rng);
    points.emplace_back(x, i % 2 == 0 ? 3.0 : -3.0, -1.8 + 0.075 * (u(rng) + 20));
    normals.emplace_back(0, i % 2 == 0 ? -1.0 : 1.0, 0);
    points.emplace_back(x, 0.15 * u(rng), -1.8);
    normals.emplace_back(0, 0, 1);
  }
  const DegeneracyConfig config;
  const DegeneracyReport corridor = AnalyzeDegeneracy(PlaneInformation(points, normals), config);
  EXPECT_TRUE(corridor.degenerate);
  ASSERT_EQ(corridor.degenerate_translation.size(), 1u);
  EXPECT_GT(std::abs(corridor.degenerate_translation[0].x()), 1 - 1e-9);
  EXPECT_LT(corridor.translation_eigenvalues[0], 1e-6);
  EXPECT_TRUE(corridor.degenerate_rotation.empty()) << corridor.rotation_eigenvalues.transpose();

  // A cross wall x = 10 closes the corridor.
  for (int i = 0; i < 100; ++i) {
    points.emplace_back(10.0, 0.15 * u(rng), -1.8 + 0.075 * (u(rng) + 20));
    normals.emplace_back(-1, 0, 0);
  }
  const DegeneracyReport closed = AnalyzeDegeneracy(PlaneInformation(points, normals), config);
  EXPECT_FALSE(closed.degenerate) << closed.translation_eigenvalues.transpose() << " / "
                                  << closed.rotation_eigenvalues.transpose();

  // One flat floor: x, y and the rotation about z are free.
  std::vector<Eigen::Vector3d> floor_points, floor_normals;
  for (int i = 0; i < 200; ++i) {
    floor_points.emplace_back(u(rng), u(rng), -1.8);
    floor_normals.emplace_back(0, 0, 1);
  }
  const DegeneracyReport floor =
      AnalyzeDegeneracy(PlaneInformation(floor_points, floor_normals), config);
  ASSERT_EQ(floor.degenerate_translation.size(), 2u);
  ASSERT_EQ(floor.degenerate_rotation.size(), 1u);
  EXPECT_GT(std::abs(floor.degenerate_rotation[0].z()), 1 - 1e-9);
  for (const auto& d : floor.degenerate_translation) EXPECT_LT(std::abs(d.z()), 1e-9);
}

TEST(Degeneracy, ACorrectionOnAFlatFloorKeepsOnlyHeightAndTilt) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-20, 20);
  std::vector<Eigen::Vector3d> points, normals;
  for (int i = 0; i < 200; ++i) {
    points.emplace_back(u(rng), u(rng), -1.8);
    normals.emplace_back(0, 0, 1);
  }
  const DegeneracyReport floor =
      AnalyzeDegeneracy(PlaneInformation(points, normals), DegeneracyConfig());
  ASSERT_TRUE(floor.degenerate);
  Eigen::Isometry3d predicted = Eigen::Isometry3d::Identity();
  predicted.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  predicted.translation() = Eigen::Vector3d(10, -4, 1.8);
  // The registration moved the pose 0.3 m across, 0.2 m along, 5 cm up, turned it 2 deg
  // about z and tilted it 0.5 deg about the body's x.
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  step.linear() = (Eigen::AngleAxisd(DegToRad(2.0), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(DegToRad(0.5), Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  Eigen::Isometry3d registered = predicted * step;
  registered.translation() = predicted.translation() + Eigen::Vector3d(0.3, 0.2, 0.05);
  const Eigen::Isometry3d kept = NonDegenerateCorrection(predicted, registered, floor);
  // The floor fixes the height and the tilt; position along it and heading stay predicted.
  EXPECT_NEAR((kept.translation() - predicted.translation()).head<2>().norm(), 0, 1e-9);
  EXPECT_NEAR(kept.translation().z(), registered.translation().z(), 1e-9);
  const Eigen::AngleAxisd turn(predicted.linear().transpose() * kept.linear());
  const Eigen::Vector3d rotvec = turn.angle() * turn.axis();
  EXPECT_NEAR(rotvec.z(), 0, 1e-9);
  EXPECT_NEAR(rotvec.x(), DegToRad(0.5), DegToRad(0.02));
  // A report that finds nothing degenerate keeps the registration as it is.
  EXPECT_TRUE(
      NonDegenerateCorrection(predicted, registered, DegeneracyReport()).isApprox(registered));
}

TEST(FeatureResiduals, AnOutsideCeresProblemAgreesWithTheBuiltInSolver) {
  // Matches of a box-like scene seen from the true pose; both solvers start 5 cm / 0.5 deg off.
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> noise(0, 0.01);
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.linear() = ExpSO3(Eigen::Vector3d(0.02, -0.01, 0.7));
  truth.translation() << 10, -4, 1.8;
  Correspondences matches;
  const Eigen::Vector3d normals[] = {
      {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, Eigen::Vector3d(1, 1, 0).normalized()};
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d n = normals[i % 4];
    const Eigen::Vector3d p_body(15 * u(rng), 15 * u(rng), 2 * u(rng));
    const Eigen::Vector3d w = truth * p_body;
    // The point lies on its plane up to noise; every 20th is an outlier 0.5 m off.
    const double off = i % 20 == 0 ? 0.5 : noise(rng);
    matches.planes.push_back({p_body, n, -n.dot(w) + off, 20.0, FeatureClass::kSurface});
  }
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d p_body(10 * u(rng), 10 * u(rng), 2 * u(rng));
    matches.lines.push_back({p_body, truth * p_body + Eigen::Vector3d(0, 0, 3 * u(rng)),
                             Eigen::Vector3d::UnitZ(), 20.0});
  }
  Eigen::Isometry3d guess = truth;
  guess.translation() += Eigen::Vector3d(0.03, -0.04, 0.01);
  guess.linear() = guess.linear() * ExpSO3(Eigen::Vector3d(0.002, 0.003, -0.008));
  const RobustLossConfig loss;

  Eigen::Isometry3d T_gn = guess;
  const GaussNewtonSummary gn = SolveGaussNewton(matches, loss, 20, 1e-7, 1e-8, &T_gn);
  EXPECT_TRUE(gn.converged);

  double pose[kPoseSize];
  PoseToArray(guess, pose);
  ceres::Problem problem;
  const auto ids = AddFeatureResiduals(matches, loss, pose, &problem);
  EXPECT_EQ(ids.size(), 450u);
  EXPECT_EQ(problem.NumResidualBlocks(), 450);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.function_tolerance = 1e-12;
  options.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  const Eigen::Isometry3d T_ceres = PoseFromArray(pose);
  EXPECT_LT((T_ceres.translation() - T_gn.translation()).norm(), 1e-6);
  EXPECT_LT(Eigen::AngleAxisd(T_ceres.rotation().transpose() * T_gn.rotation()).angle(), 1e-7);
  EXPECT_NEAR(summary.final_cost, gn.final_cost, 1e-6 * gn.final_cost);
  // The outliers did not pull the solution: 1 cm noise on 430 points leaves about 1 mm.
  EXPECT_LT((T_gn.translation() - truth.translation()).norm(), 0.003);

  // The information is Ceres' J^T J at the solution (Cauchy: rho'' < 0, so Ceres scales each
  // residual's Jacobian by sqrt(rho') alone); Problem::Evaluate already gives it in the
  // manifold's tangent space.
  ceres::CRSMatrix J;
  ASSERT_TRUE(problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr, &J));
  ASSERT_EQ(J.num_cols, kPoseTangentSize);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(J.num_rows, J.num_cols);
  for (int r = 0; r < J.num_rows; ++r) {
    for (int k = J.rows[r]; k < J.rows[r + 1]; ++k) dense(r, J.cols[k]) = J.values[k];
  }
  const Eigen::Matrix<double, 6, 6> H_ceres = dense.transpose() * dense;
  const Eigen::Matrix<double, 6, 6> H = LinearizeFeatures(matches, loss, T_ceres).information;
  EXPECT_LT((H - H_ceres).norm(), 1e-9 * H.norm());
}

}  // namespace
}  // namespace galio
