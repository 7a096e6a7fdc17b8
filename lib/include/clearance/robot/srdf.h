#pragma once
// Self-collision pairs from an SRDF (MoveIt's semantic robot description,
// read with tinyxml2). Only <disable_collisions link1 link2 reason> under the
// <robot> root is read; groups, states and end effectors are ignored.
//
// A link pair is checked for self-collision when both links carry collision
// geometry, they are not adjacent (RobotModel::adjacent_pairs: same rigid
// body, joined by a joint, or joined through links without geometry), and no
// SRDF pair (or other extra pair given to the model) disables it.

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "clearance/robot/robot_model.h"

namespace clearance {

/// Any failure to read an SRDF or to apply it to a model; the message names
/// the file, the line and element, and the culprit (attribute or link).
class SrdfError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// One `<disable_collisions>` element, as written in the file.
struct DisabledCollision {
  std::string link1;
  std::string link2;
  std::string reason;  ///< "Adjacent", "Never", "Default", ... or empty
  std::string file;    ///< the SRDF it came from, for error messages
  int line = 0;        ///< line of the element in `file`
};

/// Reads every `<disable_collisions>` of the SRDF at `path`, in file order.
/// @throws SrdfError naming the file: cannot open, malformed XML (with
///         tinyxml2's message and line), root not `<robot>`, an element without
///         link1 or link2 or with an empty one, or with link1 == link2.
std::vector<DisabledCollision> read_srdf_disabled_collisions(const std::string& path);

struct SrdfOptions {
  /// Refuse a pair naming a link the model lacks. Off: such pairs are
  /// skipped and listed (published SRDFs often cover variants of a robot;
  /// MoveIt warns and skips them too).
  bool strict = false;
};

/// A copy of `model` whose extra disabled pairs are its own plus `pairs`.
/// Pairs naming a link the model lacks are skipped and, when `skipped` is
/// given, listed there (it is cleared first).
/// @throws SrdfError naming the file, line and the link when options.strict
///         and a pair names a link the model does not have.
RobotModel with_disabled_collisions(const RobotModel& model, const std::vector<DisabledCollision>& pairs,
                                    const SrdfOptions& options = {}, std::vector<DisabledCollision>* skipped = nullptr);

/// read_srdf_disabled_collisions then with_disabled_collisions.
RobotModel apply_srdf(const RobotModel& model, const std::string& srdf_path, const SrdfOptions& options = {},
                      std::vector<DisabledCollision>* skipped = nullptr);

/// One line per skipped pair, for warnings:
/// `FILE:LINE: <disable_collisions link1=.. link2=..> names a link the robot lacks`.
std::string describe_skipped(const std::vector<DisabledCollision>& skipped);

/// Link pairs (i < j, sorted) checked for self-collision: both links have at
/// least one collision element and model.is_disabled(i, j) is false.
std::vector<std::pair<int, int>> self_collision_pairs(const RobotModel& model);

}  // namespace clearance
