#include "clearance/robot/robot_state.h"

namespace clearance {

RobotState::RobotState(const RobotModel& model)
    : X_WL(static_cast<std::size_t>(model.num_links()), Eigen::Isometry3d::Identity()) {}

}  // namespace clearance
