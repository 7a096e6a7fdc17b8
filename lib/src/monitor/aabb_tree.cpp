#include "clearance/monitor/aabb_tree.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace clearance {

AabbTree::AabbTree(double margin) : margin_(margin) {
  if (!(margin >= 0.0) || !std::isfinite(margin)) {
    throw std::invalid_argument("AabbTree: margin must be finite and >= 0, got " + std::to_string(margin));
  }
}

Aabb AabbTree::fattened(const Aabb& box) const noexcept {
  return {box.lower.array() - margin_, box.upper.array() + margin_};
}

void AabbTree::reserve(int leaves) {
  const std::size_t nodes = 2 * static_cast<std::size_t>(std::max(leaves, 1));
  if (nodes_.size() >= nodes) return;
  nodes_.reserve(nodes);
  children_.reserve(nodes);
  leaves_scratch_.reserve(static_cast<std::size_t>(leaves));
  // Pre-build the free nodes so that later inserts take them without growing.
  while (nodes_.size() < nodes) grow_pool();
}

void AabbTree::grow_pool() {
  children_.emplace_back();  // first: a throw leaves both pools as they were
  try {
    nodes_.emplace_back();
  } catch (...) {
    children_.pop_back();
    throw;
  }
  free_node(static_cast<int>(nodes_.size()) - 1);
}

int AabbTree::allocate_node() {
  if (free_list_ == kNone) grow_pool();
  return allocate_reserved_node();
}

int AabbTree::allocate_reserved_node() noexcept {
  const int id = free_list_;
  free_list_ = node(id).parent;
  --free_count_;
  node(id) = Node{};
  return id;
}

void AabbTree::free_node(int id) noexcept {
  node(id).parent = free_list_;
  node(id).height = -1;
  free_list_ = id;
  ++free_count_;
}

int AabbTree::insert(const Aabb& box, int payload) {
  // Two nodes per leaf (the leaf and its new parent): take both now so that
  // insert_leaf cannot fail half-way.
  const int leaf = allocate_node();
  if (free_list_ == kNone) grow_pool();
  if (leaves_scratch_.capacity() < static_cast<std::size_t>(leaf_count_ + 1)) {
    leaves_scratch_.reserve(2 * static_cast<std::size_t>(leaf_count_ + 1));
  }
  node(leaf).box = fattened(box);
  node(leaf).payload = payload;
  insert_leaf(leaf);
  ++leaf_count_;
  return leaf;
}

void AabbTree::remove(int leaf) noexcept {
  remove_leaf(leaf);
  free_node(leaf);
  --leaf_count_;
}

bool AabbTree::move(int leaf, const Aabb& box) noexcept {
  const Aabb& fat = node(leaf).box;
  // A box that shrank (or a fast mover's) would keep a loose fat box: bound
  // the looseness to four margins a side.
  const double loose = 4.0 * margin_;
  const bool fits = fat.contains(box) && ((box.lower - fat.lower).array() <= loose).all() &&
                    ((fat.upper - box.upper).array() <= loose).all();
  if (fits) return false;
  remove_leaf(leaf);
  node(leaf).box = fattened(box);
  insert_leaf(leaf);
  return true;
}

void AabbTree::clear() noexcept {
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].height >= 0) free_node(static_cast<int>(i));
  }
  root_ = kNone;
  leaf_count_ = 0;
}

// Descends to the sibling whose enlargement costs least (Catto's b2DynamicTree
// insertion, surface-area heuristic), then splices a new parent above it.
// Only above a node of height <= 1: above a taller one the new parent's
// subtrees would differ by two levels or more, which one rotation per
// ancestor cannot mend (a box far from the rest, which the heuristic puts
// beside the root, broke the balance this way).
void AabbTree::insert_leaf(int leaf) noexcept {
  node(leaf).parent = kNone;
  node(leaf).left = node(leaf).right = kNone;
  node(leaf).height = 0;
  if (root_ == kNone) {
    root_ = leaf;
    return;
  }
  const Aabb& box = node(leaf).box;
  int sibling = root_;
  while (!node(sibling).is_leaf()) {
    const Node& s = node(sibling);
    const double area = s.box.half_area();
    const double combined = s.box.merged(box).half_area();
    // Making a new parent here costs `combined`; pushing the leaf further
    // down enlarges this node by (combined - area) in any case.
    const double cost_here = 2.0 * combined;
    const double inherited = 2.0 * (combined - area);
    auto descend_cost = [&](int child) {
      const Node& c = node(child);
      const double merged = c.box.merged(box).half_area();
      return (c.is_leaf() ? merged : merged - c.box.half_area()) + inherited;
    };
    const double cost_left = descend_cost(s.left);
    const double cost_right = descend_cost(s.right);
    if (s.height <= 1 && cost_here < cost_left && cost_here < cost_right) break;
    sibling = cost_left <= cost_right ? s.left : s.right;
  }
  const int old_parent = node(sibling).parent;
  const int parent = allocate_reserved_node();
  node(parent).parent = old_parent;
  node(parent).left = sibling;
  node(parent).right = leaf;
  replace_child(old_parent, sibling, parent);
  node(sibling).parent = parent;
  node(leaf).parent = parent;
  refit_upwards(parent);
}

void AabbTree::remove_leaf(int leaf) noexcept {
  if (leaf == root_) {
    root_ = kNone;
    return;
  }
  const int parent = node(leaf).parent;
  const int grandparent = node(parent).parent;
  const int sibling = node(parent).left == leaf ? node(parent).right : node(parent).left;
  replace_child(grandparent, parent, sibling);
  node(sibling).parent = grandparent;
  free_node(parent);
  refit_upwards(grandparent);
}

void AabbTree::update_from_children(int id) noexcept {
  Node& n = node(id);
  const Node& l = node(n.left);
  const Node& r = node(n.right);
  n.box = l.box.merged(r.box);
  n.height = 1 + std::max(l.height, r.height);
  sync_children(id);
}

namespace {

// Float bounds that hold the double ones (a double beyond float's range
// would be undefined to convert).
float float_at_most(double x) noexcept {
  constexpr double kMax = std::numeric_limits<float>::max();
  if (x > kMax) return std::numeric_limits<float>::max();
  if (x < -kMax) return -std::numeric_limits<float>::infinity();
  const float f = static_cast<float>(x);
  return static_cast<double>(f) > x ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}

float float_at_least(double x) noexcept { return -float_at_most(-x); }

}  // namespace

void AabbTree::sync_children(int id) noexcept {
  const Node& n = node(id);
  Children& c = children_[static_cast<std::size_t>(id)];
  const int kids[2] = {n.left, n.right};
  for (int k = 0; k < 2; ++k) {
    const Node& kid = node(kids[k]);
    for (int i = 0; i < 3; ++i) {
      c.lower[k][i] = float_at_most(kid.box.lower[i]);
      c.upper[k][i] = float_at_least(kid.box.upper[i]);
    }
    c.ref[k] = ref_of(kids[k]);
    c.payload[k] = kid.payload;
  }
}

void AabbTree::set_payload(int leaf, int payload) noexcept {
  node(leaf).payload = payload;
  const int parent = node(leaf).parent;
  if (parent != kNone) sync_children(parent);
}

void AabbTree::refit_upwards(int id) noexcept {
  while (id != kNone) {
    id = balance(id);
    update_from_children(id);
    id = node(id).parent;
  }
}

void AabbTree::replace_child(int parent, int old_child, int new_child) noexcept {
  if (parent == kNone) {
    root_ = new_child;
  } else if (node(parent).left == old_child) {
    node(parent).left = new_child;
  } else {
    node(parent).right = new_child;
  }
}

// One AVL rotation at `a` when its subtrees' heights differ by two (an edit
// changes a subtree's height by at most one, so never more). The taller
// child c takes a's place; of c's children, the taller stays with c and the
// shorter moves to a. Children are unordered, so this single rotation does
// what an ordered AVL tree needs a double rotation for, and both a and c end
// balanced. Returns the node now at a's place.
int AabbTree::balance(int a) noexcept {
  Node& na = node(a);
  if (na.is_leaf()) return a;
  const int skew = node(na.right).height - node(na.left).height;
  if (skew >= -1 && skew <= 1) return a;
  const bool right_taller = skew > 1;
  const int c = right_taller ? na.right : na.left;
  Node& nc = node(c);
  const int f = nc.left;
  const int g = nc.right;
  const int taller = node(f).height >= node(g).height ? f : g;
  const int shorter = taller == f ? g : f;
  // c replaces a under a's parent; a becomes c's child in place of `shorter`.
  nc.parent = na.parent;
  replace_child(na.parent, a, c);
  na.parent = c;
  nc.left = a;
  nc.right = taller;
  if (right_taller) {
    na.right = shorter;
  } else {
    na.left = shorter;
  }
  node(shorter).parent = a;
  update_from_children(a);
  update_from_children(c);
  return c;
}

bool AabbTree::is_consistent() const noexcept {
  if (root_ == kNone) return leaf_count_ == 0;
  if (node(root_).parent != kNone) return false;
  int leaves = 0;
  std::array<int, kMaxDepth + 1> stack;
  int top = 0;
  stack[top++] = root_;
  while (top > 0) {
    const int id = stack[--top];
    const Node& n = node(id);
    if (n.is_leaf()) {
      if (n.height != 0 || n.right != kNone) return false;
      ++leaves;
      continue;
    }
    const Node& l = node(n.left);
    const Node& r = node(n.right);
    if (l.parent != id || r.parent != id) return false;
    if (n.height != 1 + std::max(l.height, r.height) || std::abs(l.height - r.height) > 1) return false;
    if (!n.box.contains(l.box) || !n.box.contains(r.box)) return false;
    const Children& c = children_[static_cast<std::size_t>(id)];
    for (int k = 0; k < 2; ++k) {
      const int kid = k == 0 ? n.left : n.right;
      if (c.ref[k] != ref_of(kid) || c.payload[k] != node(kid).payload || !c.box(k).contains(node(kid).box)) {
        return false;
      }
    }
    if (top + 2 > kMaxDepth + 1) return false;
    stack[top++] = n.left;
    stack[top++] = n.right;
  }
  return leaves == leaf_count_;
}

void AabbTree::rebuild() noexcept {
  if (root_ == kNone) return;
  leaves_scratch_.clear();  // capacity >= leaf_count_, kept by insert()
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    Node& n = nodes_[i];
    if (n.height < 0) continue;
    if (n.is_leaf()) {
      leaves_scratch_.push_back(static_cast<int>(i));
    } else {
      free_node(static_cast<int>(i));
    }
  }
  root_ = build(0, static_cast<int>(leaves_scratch_.size()));
  node(root_).parent = kNone;
}

void AabbTree::assign(const Aabb* boxes, int count) {
  clear();
  if (count <= 0) return;
  reserve(count);
  leaves_scratch_.clear();
  leaves_scratch_.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const int leaf = allocate_reserved_node();
    Node& n = node(leaf);
    n.box = fattened(boxes[i]);
    n.payload = i;
    n.left = n.right = kNone;
    n.height = 0;
    leaves_scratch_.push_back(leaf);
  }
  leaf_count_ = count;
  root_ = build(0, count);
  node(root_).parent = kNone;
}

namespace {

/// ceil(log2(n)) for n >= 1: the height of a subtree of n leaves built by
/// balanced splits.
int ceil_log2(int n) noexcept {
  int h = 0;
  while ((1 << h) < n) ++h;
  return h;
}

constexpr int kSahBins = 16;

}  // namespace

// Top-down by the surface-area heuristic over kSahBins bins of the centres
// along their longest axis: the split minimising area x leaves summed over
// both sides. (Binning all three axes, measured in monitor_bench: octomap
// queries 1-7% faster, MonitorLoop/clearance/10000 6% slower, builds 20-28%
// slower.) The split counts are held to those that keep every node's
// subtrees within one level: both sides at most 2^(h-1) leaves and more than
// 2^(h-3), for h = ceil(log2 n), so that every subtree's height is ceil(log2)
// of its leaves, as balanced as the edits keep it. When no bin boundary
// qualifies (or all centres coincide), the median is taken.
int AabbTree::build(int begin, int end) noexcept {
  const int n = end - begin;
  if (n == 1) {
    const int leaf = leaves_scratch_[static_cast<std::size_t>(begin)];
    node(leaf).height = 0;
    return leaf;
  }
  Aabb centres;  // of twice the centres
  for (int i = begin; i < end; ++i) {
    const Aabb& b = node(leaves_scratch_[static_cast<std::size_t>(i)]).box;
    const Eigen::Vector3d c = b.lower + b.upper;
    centres = centres.merged({c, c});
  }
  int axis = 0;
  (centres.upper - centres.lower).maxCoeff(&axis);
  const double lo = centres.lower[axis];
  const double extent = centres.upper[axis] - lo;
  const double scale = extent > 0.0 ? kSahBins / extent : 0.0;
  const auto twice_centre = [&](int id) { return node(id).box.lower[axis] + node(id).box.upper[axis]; };
  const auto bin_of = [&](int id) { return std::min(kSahBins - 1, static_cast<int>((twice_centre(id) - lo) * scale)); };

  const int h = ceil_log2(n);
  const int most = 1 << (h - 1);
  const int min_side = h >= 3 ? (1 << (h - 3)) + 1 : 1;
  const int fewest = std::max(n - most, min_side);
  const int largest = std::min(most, n - min_side);
  int best_bin = -1;
  if (extent > 0.0) {
    std::array<Aabb, kSahBins> bins;
    std::array<int, kSahBins> counts{};
    for (int i = begin; i < end; ++i) {
      const int id = leaves_scratch_[static_cast<std::size_t>(i)];
      const auto bin = static_cast<std::size_t>(bin_of(id));
      bins[bin] = bins[bin].merged(node(id).box);
      ++counts[bin];
    }
    // Right-hand areas, then a sweep from the left: split after bin b.
    std::array<double, kSahBins> right_area{};
    Aabb right;
    for (int b = kSahBins - 1; b > 0; --b) {
      right = right.merged(bins[static_cast<std::size_t>(b)]);
      right_area[static_cast<std::size_t>(b)] = right.half_area();
    }
    Aabb left;
    int left_count = 0;
    double best_cost = std::numeric_limits<double>::infinity();
    for (int b = 0; b + 1 < kSahBins; ++b) {
      left = left.merged(bins[static_cast<std::size_t>(b)]);
      left_count += counts[static_cast<std::size_t>(b)];
      if (left_count < fewest || left_count > largest) continue;
      const double cost =
          left.half_area() * left_count + right_area[static_cast<std::size_t>(b) + 1] * (n - left_count);
      if (cost < best_cost) {
        best_cost = cost;
        best_bin = b;
      }
    }
  }
  auto first = leaves_scratch_.begin() + begin;
  auto last = leaves_scratch_.begin() + end;
  int middle = begin + n / 2;
  if (best_bin >= 0) {
    middle =
        begin + static_cast<int>(std::partition(first, last, [&](int id) { return bin_of(id) <= best_bin; }) - first);
  } else {
    std::nth_element(first, leaves_scratch_.begin() + middle, last,
                     [&](int a, int b) { return twice_centre(a) < twice_centre(b); });
  }
  const int left = build(begin, middle);
  const int right = build(middle, end);
  const int parent = allocate_reserved_node();
  Node& p = node(parent);
  p.left = left;
  p.right = right;
  node(left).parent = parent;
  node(right).parent = parent;
  update_from_children(parent);
  return parent;
}

}  // namespace clearance
