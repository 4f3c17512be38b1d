#include "robopack/robot/kinematics.hpp"

namespace robopack::robot {

Pose joint_motion(const Joint& joint, double q) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(q, joint.axis).toRotationMatrix();
  return X;
}

const Pose& forward_kinematics(const Model& model, Data& data, const VecX& q) {
  data.X_base_link[0].setIdentity();
  for (int k = 0; k < model.nq(); ++k) {
    const Joint& j = model.joints[k];
    data.X_base_joint[k] = data.X_base_link[k] * j.X_parent_joint;
    data.X_base_link[k + 1] = data.X_base_joint[k] * joint_motion(j, q(k));
  }
  data.X_base_tip = data.X_base_link.back() * model.X_last_tip;
  return data.X_base_tip;
}

void compute_jacobian(const Model& model, Data& data) {
  const Vec3 p_tip = data.X_base_tip.translation();
  for (int k = 0; k < model.nq(); ++k) {
    const Vec3 axis = data.X_base_joint[k].linear() * model.joints[k].axis;
    const Vec3 p = data.X_base_joint[k].translation();
    data.J.block<3, 1>(0, k) = axis.cross(p_tip - p);
    data.J.block<3, 1>(3, k) = axis;
  }
}

Eigen::Matrix<double, 6, 1> pose_error(const Pose& X_current, const Pose& X_target) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = X_target.translation() - X_current.translation();
  const Eigen::AngleAxisd aa(X_target.linear() * X_current.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

}  // namespace robopack::robot
