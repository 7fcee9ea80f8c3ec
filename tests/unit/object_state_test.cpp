// The rigid state of an object (ObjectState): its velocity and acceleration fields are the
// time derivatives of its pose; and the sampled motions of motion.prescribed (TimeSeries).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "../plugins/motions/time_series.hpp"
#include "flumen/error.hpp"
#include "flumen/object_state.hpp"

namespace flumen {
namespace {

// A body turning about a fixed unit axis by theta(t) = 0.3 t^2 + 0.2 t while its origin
// moves along origin0 + (0.1 t, -0.2 t^2, 0.05 t^3).
template <int D>
ObjectState<D> pose_at(double t) {
  ObjectState<D> o;
  o.moving = true;
  Eigen::Vector3d o0(0.4, -0.3, 0.2), path(0.1 * t, -0.2 * t * t, 0.05 * t * t * t),
      rate(0.1, -0.4 * t, 0.15 * t * t), second(0, -0.4, 0.3 * t);
  const Eigen::Vector3d n =
      D == 2 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(1, 2, -0.5).normalized();
  const double theta = 0.3 * t * t + 0.2 * t, w = 0.6 * t + 0.2, alpha = 0.6;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(theta, n).toRotationMatrix();
  for (int k = 0; k < D; ++k) {
    o.origin0[k] = o0[k];
    o.origin[k] = o0[k] + path[k];
    o.velocity[k] = rate[k];
    o.acceleration[k] = second[k];
  }
  o.rotation = R.topLeftCorner<D, D>();
  if constexpr (D == 2) {
    o.angular_velocity[0] = w;
    o.angular_acceleration[0] = alpha;
  } else {
    o.angular_velocity = w * n;
    o.angular_acceleration = alpha * n;
  }
  return o;
}

template <int D>
void expect_rigid_kinematics() {
  // Given material points X of the body, followed through x(t) = to_world(X),
  Vec<D> X;
  for (int k = 0; k < D; ++k) X[k] = 0.7 - 0.45 * k;
  const double t = 0.8, e = 1e-4;
  const ObjectState<D> now = pose_at<D>(t);
  const Vec<D> x = now.to_world(X);
  const Vec<D> before = pose_at<D>(t - e).to_world(X), after = pose_at<D>(t + e).to_world(X);
  // Then the velocity and acceleration fields at x are the central differences of x(t)
  // (truncation error e^2 |x'''| ~ 1e-8), and to_reference inverts to_world.
  EXPECT_LT((now.velocity_at(x) - (after - before) / (2 * e)).norm(), 1e-7);
  EXPECT_LT((now.acceleration_at(x) - (after - 2 * x + before) / (e * e)).norm(), 1e-5);
  EXPECT_LT((now.to_reference(x) - X).norm(), 1e-14);
  EXPECT_LT(std::abs(now.rotate(Vec<D>::UnitX()).norm() - 1), 1e-14);
}

TEST(ObjectState, VelocityAndAccelerationAreTheDerivativesOfThePose2D) {
  expect_rigid_kinematics<2>();
}
TEST(ObjectState, VelocityAndAccelerationAreTheDerivativesOfThePose3D) {
  expect_rigid_kinematics<3>();
}

TEST(ObjectState, AStaticObjectIsExactlyWhereItWasBuilt) {
  ObjectState<3> o = pose_at<3>(1.0);
  o.moving = false;
  const Vec<3> X(1.0 / 3, 2, 3);
  EXPECT_EQ(o.to_world(X), X);
  EXPECT_EQ(o.velocity_at(X), Vec<3>::Zero());
  EXPECT_EQ(o.acceleration_at(X), Vec<3>::Zero());
}

TEST(TimeSeries, ReproducesLinearSamplesExactly) {
  // A natural cubic spline through samples of a straight line is that line.
  motions::TimeSeries s({0, 0.5, 1.5, 2}, {{1, 2, 4, 5}});
  for (double t : {0.1, 0.7, 1.9}) {
    const auto y = s.at(0, t);
    EXPECT_NEAR(y.value, 1 + 2 * t, 1e-12);
    EXPECT_NEAR(y.rate, 2, 1e-12);
    EXPECT_NEAR(y.second_rate, 0, 1e-12);
  }
  // Outside the samples the end values hold, at rest.
  EXPECT_EQ(s.at(0, -1).value, 1);
  EXPECT_EQ(s.at(0, 3).value, 5);
  EXPECT_EQ(s.at(0, 3).rate, 0);
}

TEST(TimeSeries, ConvergesToASampledSineAtFourthOrder) {
  // sin(2 pi t) sampled every dt: away from the natural ends the spline's value error
  // falls as dt^4 and its rate as dt^3 (Numerical Recipes 3.3; the ends are at t = 0
  // and 1, where sin'' = 0, so the natural end condition is exact there).
  auto error = [](int n) {
    std::vector<double> t, y;
    for (int i = 0; i <= n; ++i)
      t.push_back(double(i) / n), y.push_back(std::sin(2 * M_PI * t.back()));
    motions::TimeSeries s(t, {y});
    double ev = 0, er = 0;
    for (double x = 0.013; x < 1; x += 0.01) {
      ev = std::max(ev, std::abs(s.at(0, x).value - std::sin(2 * M_PI * x)));
      er = std::max(er, std::abs(s.at(0, x).rate - 2 * M_PI * std::cos(2 * M_PI * x)));
    }
    return std::pair(ev, er);
  };
  const auto coarse = error(20), fine = error(40);
  EXPECT_LT(coarse.first, 2e-4);
  EXPECT_GT(coarse.first / fine.first, 12);   // 2^4 = 16
  EXPECT_GT(coarse.second / fine.second, 6);  // 2^3 = 8
}

TEST(TimeSeries, ReadsNamedColumnsAndNamesTheBadLine) {
  const auto dir = std::filesystem::temp_directory_path() / "flumen_time_series_test";
  std::filesystem::create_directories(dir);
  const auto good = (dir / "good.csv").string(), bad = (dir / "bad.csv").string();
  std::ofstream(good) << "# a paddle\nt, angle, x\n0, 0, 0\n1, 0.5, 2\n2, 1.0, 4\n";
  const auto s = motions::TimeSeries::read(good, {"x", "angle"});
  EXPECT_EQ(s.columns(), 2);
  EXPECT_NEAR(s.at(0, 0.5).value, 1.0, 1e-12);
  EXPECT_NEAR(s.at(1, 1.5).value, 0.75, 1e-12);
  std::ofstream(bad) << "t,x\n0,0\n1,1\n1,2\n";
  try {
    motions::TimeSeries::read(bad, {"x"});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 4: t = 1 does not increase"), std::string::npos)
        << e.what();
  }
  try {
    motions::TimeSeries::read(good, {"y"});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no column \"y\" (columns: t, angle, x)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace flumen
