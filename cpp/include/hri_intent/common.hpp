// Shared value types, error types and the BODY_25 joint order.
#pragma once

#include <Eigen/Core>

#include <stdexcept>
#include <string>

namespace hri_intent {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
// numpy arrays are row-major; every matrix that crosses the bindings is this type.
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Bad argument (shape, range, non-finite value). Maps to Python ValueError.
class InvalidArgument : public std::invalid_argument {
 public:
  explicit InvalidArgument(const std::string& what) : std::invalid_argument(what) {}
};

/// OpenPose BODY_25 joint indices. "Right" is the subject's right (image left).
namespace body25 {
constexpr int kNose = 0, kNeck = 1, kRShoulder = 2, kRElbow = 3, kRWrist = 4, kLShoulder = 5, kLElbow = 6, kLWrist = 7,
              kMidHip = 8, kRHip = 9, kLHip = 12, kREye = 15, kLEye = 16, kREar = 17, kLEar = 18;
constexpr int kNumJoints = 25;
}  // namespace body25

constexpr double kPi = 3.14159265358979323846;

}  // namespace hri_intent
