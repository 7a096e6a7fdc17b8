#include "clearance/monitor/shape_set.h"

#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

#include "clearance/kernels/signed_distance.h"

namespace clearance {
namespace {

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument("ShapeSet::build: " + message); }

void require_count(std::size_t count) {
  if (count > ShapeSet::kMaxShapes) {
    fail("shape count " + std::to_string(count) + " exceeds ShapeSet::kMaxShapes (" +
         std::to_string(ShapeSet::kMaxShapes) + ")");
  }
}

}  // namespace

void ShapeSet::reserve(std::size_t count) {
  require_count(count);
  shapes_.reserve(count);
  boxes_.reserve(count);
  halfspaces_.reserve(count);
  bounded_.reserve(count);
  bounded_boxes_.reserve(count);
  tree_.reserve(static_cast<int>(count));
}

void ShapeSet::build(const std::vector<Shape>& shapes_W) {
  shapes_.clear();
  boxes_.clear();
  halfspaces_.clear();
  bounded_.clear();
  bounded_boxes_.clear();
  tree_.clear();
  bounds_ = Aabb{};
  require_count(shapes_W.size());
  for (std::size_t i = 0; i < shapes_W.size(); ++i) {
    try {
      validate(shapes_W[i]);
    } catch (const std::invalid_argument& e) {
      fail("shape " + std::to_string(i) + ": " + e.what());
    }
  }
  shapes_ = shapes_W;
  boxes_.resize(shapes_.size());
  for (std::size_t i = 0; i < shapes_.size(); ++i) {
    if (std::holds_alternative<Halfspace>(shapes_[i])) {
      halfspaces_.push_back(static_cast<int>(i));
      continue;
    }
    boxes_[i] = aabb_of(shapes_[i]);
    bounds_ = bounds_.merged(boxes_[i]);
  }
  // Half-spaces keep their (empty) box in boxes_ and are skipped by the
  // tree: bounded_ lists the others' indices, the tree's payloads point
  // into it.
  bounded_.clear();
  bounded_boxes_.clear();
  for (std::size_t i = 0; i < shapes_.size(); ++i) {
    if (std::holds_alternative<Halfspace>(shapes_[i])) continue;
    bounded_.push_back(static_cast<int>(i));
    bounded_boxes_.push_back(boxes_[i]);
  }
  tree_.assign(bounded_boxes_.data(), static_cast<int>(bounded_boxes_.size()));
}

bool ShapeSet::closest(const Shape& shape_W, double bound, ShapeHit* hit) const noexcept {
  const Aabb box = aabb_of(shape_W);
  double best = bound;
  std::size_t best_index = shapes_.size();
  SignedDistanceResult best_result;
  auto consider = [&](int i) {
    const std::size_t s = static_cast<std::size_t>(i);
    if (!std::holds_alternative<Halfspace>(shapes_[s]) && !may_be_closer_than(box, boxes_[s], best)) return;
    const SignedDistanceResult r = signed_distance(shape_W, shapes_[s]);
    if (r.distance < best) {
      best = r.distance;
      best_index = s;
      best_result = r;
    }
  };
  for (int i : halfspaces_) consider(i);
  tree_.branch_and_bound([&](const Aabb& node) { return gap_squared(box, node); },
                         [&](double g2) { return !gap_may_be_closer_than(g2, best); },
                         [&](int k) { consider(bounded_[static_cast<std::size_t>(k)]); });
  if (best_index == shapes_.size()) return false;
  hit->index = best_index;
  hit->result = best_result;
  return true;
}

void ShapeSet::visit_within(const Shape& shape_W, double max_distance, HitCallback f, void* context) const noexcept {
  const Aabb box = aabb_of(shape_W);
  auto consider = [&](int i) {
    const std::size_t s = static_cast<std::size_t>(i);
    if (!std::holds_alternative<Halfspace>(shapes_[s]) && !may_be_within(box, boxes_[s], max_distance)) return;
    ShapeHit hit;
    hit.index = s;
    hit.result = signed_distance(shape_W, shapes_[s]);
    if (hit.result.distance <= max_distance) f(context, hit);
  };
  for (int i : halfspaces_) consider(i);
  tree_.query([&](const Aabb& node) { return may_be_within(box, node, max_distance); },
              [&](int k) { consider(bounded_[static_cast<std::size_t>(k)]); });
}

void ShapeSet::swap(ShapeSet& other) noexcept {
  shapes_.swap(other.shapes_);
  boxes_.swap(other.boxes_);
  halfspaces_.swap(other.halfspaces_);
  bounded_.swap(other.bounded_);
  bounded_boxes_.swap(other.bounded_boxes_);
  std::swap(tree_, other.tree_);
  std::swap(bounds_, other.bounds_);
}

}  // namespace clearance
