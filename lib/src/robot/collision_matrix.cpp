#include "clearance/robot/collision_matrix.h"

#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "clearance/kernels/signed_distance.h"
#include "clearance/robot/kinematics.h"
#include "clearance/robot/srdf.h"

namespace clearance {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Uniform in [lo, hi) from 53 random bits: the same numbers on every
// standard library (std::uniform_real_distribution is not specified bit for bit).
double uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * u;
}

struct PlacedElement {
  int link;
  Shape shape_W;
};

}  // namespace

const char* disable_reason_name(DisableReason reason) noexcept {
  switch (reason) {
    case DisableReason::kAdjacent:
      return "Adjacent";
    case DisableReason::kDefault:
      return "Default";
    case DisableReason::kAlways:
      return "Always";
    case DisableReason::kNever:
      return "Never";
  }
  return "unknown";
}

int CollisionMatrix::count(DisableReason reason) const noexcept {
  return static_cast<int>(
      std::count_if(pairs.begin(), pairs.end(), [&](const auto& p) { return p.disabled && p.reason == reason; }));
}

int CollisionMatrix::enabled() const noexcept {
  return static_cast<int>(std::count_if(pairs.begin(), pairs.end(), [](const auto& p) { return !p.disabled; }));
}

CollisionMatrix compute_collision_matrix(const RobotModel& model, const CollisionMatrixOptions& options) {
  if (options.samples < 1) throw std::invalid_argument("collision matrix: samples must be at least 1");
  if (!(options.always_fraction > 0.0 && options.always_fraction <= 1.0)) {
    throw std::invalid_argument("collision matrix: always_fraction must lie in (0, 1]");
  }
  if (!(std::isfinite(options.never_margin) && options.never_margin >= 0.0)) {
    throw std::invalid_argument("collision matrix: never_margin must be finite and not negative (m)");
  }

  CollisionMatrix matrix;
  matrix.samples = options.samples;
  const std::vector<Link>& links = model.links();
  for (int a = 0; a < model.num_links(); ++a) {
    if (links[static_cast<std::size_t>(a)].collisions.empty()) continue;
    for (int b = a + 1; b < model.num_links(); ++b) {
      if (links[static_cast<std::size_t>(b)].collisions.empty() || model.is_extra_disabled(a, b)) continue;
      LinkPairStatistics p;
      p.link_a = a;
      p.link_b = b;
      p.min_distance = std::numeric_limits<double>::infinity();
      if (model.is_adjacent(a, b)) {
        p.disabled = true;
        p.reason = DisableReason::kAdjacent;
      }
      matrix.pairs.push_back(p);
    }
  }

  // Element ranges per link, placed anew for each configuration.
  std::vector<PlacedElement> elements;
  std::vector<int> first(static_cast<std::size_t>(model.num_links()) + 1, 0);
  for (int l = 0; l < model.num_links(); ++l) {
    first[static_cast<std::size_t>(l)] = static_cast<int>(elements.size());
    for (const CollisionElement& c : links[static_cast<std::size_t>(l)].collisions) elements.push_back({l, c.shape_L});
  }
  first[static_cast<std::size_t>(model.num_links())] = static_cast<int>(elements.size());
  RobotState state(model);
  auto pair_distance = [&](const LinkPairStatistics& p) {
    double d = std::numeric_limits<double>::infinity();
    for (int i = first[static_cast<std::size_t>(p.link_a)]; i < first[static_cast<std::size_t>(p.link_a) + 1]; ++i) {
      for (int j = first[static_cast<std::size_t>(p.link_b)]; j < first[static_cast<std::size_t>(p.link_b) + 1]; ++j) {
        d = std::min(d, signed_distance(elements[static_cast<std::size_t>(i)].shape_W,
                                        elements[static_cast<std::size_t>(j)].shape_W)
                            .distance);
      }
    }
    return d;
  };
  auto place = [&](const Eigen::VectorXd& q) {
    forward_kinematics_checked(model, state, q);
    for (int l = 0; l < model.num_links(); ++l) {
      for (int e = first[static_cast<std::size_t>(l)]; e < first[static_cast<std::size_t>(l) + 1]; ++e) {
        const CollisionElement& c =
            links[static_cast<std::size_t>(l)].collisions[static_cast<std::size_t>(e - first[static_cast<std::size_t>(l)])];
        elements[static_cast<std::size_t>(e)].shape_W = transformed(state.X_WL[static_cast<std::size_t>(l)], c.shape_L);
      }
    }
  };

  place(model.home_configuration());
  for (LinkPairStatistics& p : matrix.pairs) {
    if (!p.disabled && pair_distance(p) < 0.0) {
      p.disabled = true;
      p.reason = DisableReason::kDefault;
    }
  }

  std::mt19937_64 rng(options.seed);
  Eigen::VectorXd q(model.num_positions());
  const int report_every = std::max(1, options.samples / 100);
  for (int s = 0; s < options.samples; ++s) {
    for (int i = 0; i < model.num_positions(); ++i) {
      const Joint& joint = model.joints()[static_cast<std::size_t>(model.joint_of_position(i))];
      q[i] = joint.type == JointType::kContinuous ? uniform(rng, -kPi, kPi)
                                                  : uniform(rng, joint.limits.lower, joint.limits.upper);
    }
    place(q);
    for (LinkPairStatistics& p : matrix.pairs) {
      if (p.disabled) continue;
      const double d = pair_distance(p);
      p.min_distance = std::min(p.min_distance, d);
      if (d < 0.0) ++p.colliding_samples;
    }
    if (options.progress != nullptr && ((s + 1) % report_every == 0 || s + 1 == options.samples)) {
      options.progress(s + 1, options.samples, options.progress_context);
    }
  }
  for (LinkPairStatistics& p : matrix.pairs) {
    if (p.disabled) continue;
    if (p.colliding_samples >= options.always_fraction * options.samples) {
      p.disabled = true;
      p.reason = DisableReason::kAlways;
    } else if (p.min_distance >= options.never_margin) {
      p.disabled = true;
      p.reason = DisableReason::kNever;
    }
  }
  return matrix;
}

void write_collision_matrix_srdf(const std::string& out_path, const RobotModel& model, const CollisionMatrix& matrix,
                                 const std::string& merge_with) {
  tinyxml2::XMLDocument doc;
  tinyxml2::XMLElement* root = nullptr;
  if (!merge_with.empty()) {
    // Read through our own reader first: its errors name the file and line.
    read_srdf_disabled_collisions(merge_with);
    if (doc.LoadFile(merge_with.c_str()) != tinyxml2::XML_SUCCESS) {
      throw SrdfError("write_collision_matrix_srdf: " + merge_with + ": cannot read (tinyxml2: " + doc.ErrorStr() +
                      ")");
    }
    root = doc.RootElement();
  } else {
    doc.InsertEndChild(doc.NewDeclaration());
    root = doc.NewElement("robot");
    root->SetAttribute("name", model.name().c_str());
    doc.InsertEndChild(root);
  }
  root->InsertEndChild(doc.NewComment(
      (" Generated by clearance collision-matrix: " + std::to_string(matrix.samples) + " samples ").c_str()));
  for (const LinkPairStatistics& p : matrix.pairs) {
    if (!p.disabled) continue;
    tinyxml2::XMLElement* e = doc.NewElement("disable_collisions");
    e->SetAttribute("link1", model.links()[static_cast<std::size_t>(p.link_a)].name.c_str());
    e->SetAttribute("link2", model.links()[static_cast<std::size_t>(p.link_b)].name.c_str());
    e->SetAttribute("reason", disable_reason_name(p.reason));
    root->InsertEndChild(e);
  }
  if (doc.SaveFile(out_path.c_str()) != tinyxml2::XML_SUCCESS) {
    throw SrdfError("write_collision_matrix_srdf: " + out_path + ": cannot write (tinyxml2: " + doc.ErrorStr() + ")");
  }
}

}  // namespace clearance
