#include "clearance/perception/point_cloud.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "clearance/kernels/batch.h"
#include "clearance/kernels/signed_distance.h"

namespace clearance {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::uint32_t kDroppedSlot = std::numeric_limits<std::uint32_t>::max();
/// Added to max_distance where for_each_within screens points with the
/// metrics below (formulas cheaper than the kernels', differing from them by
/// rounding only), so that the screen never drops a point the kernel puts
/// within; the kernel then decides. Kernel rounding stays below ~1e-10 m
/// over the valid range (shapes.h), ten times less than this.
constexpr double kScreenSlack = 1e-9;
/// Traversal stack: a complete tree over at most kMaxPoints points is at most
/// 24 levels deep, and the descent keeps at most one entry per level.
constexpr std::size_t kStackDepth = 64;

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument("PointCloud::build: " + message); }

void require_valid(std::size_t count, const Eigen::Isometry3d* X_WS, double radius) {
  if (count > PointCloud::kMaxPoints) {
    std::ostringstream why;
    why << "point count " << count << " exceeds PointCloud::kMaxPoints (" << PointCloud::kMaxPoints << ")";
    fail(why.str());
  }
  if (!(radius >= 0.0 && radius <= kMaxShapeSize)) {
    std::ostringstream why;
    why << "radius must be finite and in [0, " << kMaxShapeSize << "] m (got " << radius << ")";
    fail(why.str());
  }
  if (X_WS == nullptr) return;
  const Eigen::Matrix4d& X = X_WS->matrix();
  if (!X.allFinite() || X.row(3) != Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0)) {
    fail("X_WS must be finite with last row (0, 0, 0, 1)");
  }
  const Eigen::Matrix3d R = X_WS->linear();
  const double orthogonality = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double determinant = std::abs(R.determinant() - 1.0);
  if (!(orthogonality <= kRigidityTolerance && determinant <= kRigidityTolerance)) {
    std::ostringstream why;
    why << "X_WS rotation must be orthonormal with determinant +1 to " << kRigidityTolerance << " (|RtR - I| "
        << orthogonality << ", |det R - 1| " << determinant << ")";
    fail(why.str());
  }
}

/// Within the shapes' valid coordinate range; false for NaN and infinities.
bool in_range(const Eigen::Vector3d& p) {
  return std::abs(p.x()) <= kMaxCoordinate && std::abs(p.y()) <= kMaxCoordinate && std::abs(p.z()) <= kMaxCoordinate;
}

// Metrics. Each maps a point centre p to a key, increasing with the signed
// distance from the shape to the point sphere, maps a tree node to a lower
// bound on the keys of the centres inside its box, and maps a signed distance
// d of a point sphere of radius r to the key it has. Lower bounds are
// separating-axis gaps: over an orthonormal set of axes, the per-axis gaps
// between the projections combine into a lower bound on the distance
// (|v|^2 = sum (v . e_i)^2 for the closest-point vector v).

/// Squared per-axis gap between the boxes centre ± half and c ± h.
inline double box_gap_squared(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, const Eigen::Vector3d& c,
                              const Eigen::Vector3d& h) {
  return ((centre - c).cwiseAbs() - half - h).cwiseMax(0.0).squaredNorm();
}

/// Key for sphere and capsule: the squared distance from the centre to the
/// shape's core (a point or a segment); the signed distance is
/// sqrt(key) - core radius - r.
inline double key_of_core_distance(double d, double core_radius, double r) {
  const double t = d + core_radius + r;
  return t < 0.0 ? -1.0 : t * t;  // no key is negative: -1 matches nothing
}

struct SphereMetric {
  Eigen::Vector3d c;
  double core_radius;

  explicit SphereMetric(const Sphere& s) : c(s.p_WC), core_radius(s.radius) {}
  double key(const Eigen::Vector3d& p) const { return (p - c).squaredNorm(); }
  double node_lower(const Eigen::Vector3d& centre, const Eigen::Vector3d& half) const {
    return ((c - centre).cwiseAbs() - half).cwiseMax(0.0).squaredNorm();
  }
  double key_of(double d, double r) const { return key_of_core_distance(d, core_radius, r); }
};

struct CapsuleMetric {
  Eigen::Vector3d p;       // core start
  Eigen::Vector3d d;       // core direction q - p
  double inv_dd;           // 1 / (d . d), 0 for a zero-length core
  Eigen::Vector3d centre;  // box of the core
  Eigen::Vector3d half;
  double core_radius;

  explicit CapsuleMetric(const Capsule& s)
      : p(s.p_WP),
        d(s.p_WQ - s.p_WP),
        inv_dd(d.squaredNorm() > 0.0 ? 1.0 / d.squaredNorm() : 0.0),
        centre(0.5 * (s.p_WP + s.p_WQ)),
        half(0.5 * (s.p_WQ - s.p_WP).cwiseAbs()),
        core_radius(s.radius) {}
  /// x minus its closest point on the core (Ericson 5.1.2).
  Eigen::Vector3d from_core(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d a = x - p;
    const double t = std::clamp(a.dot(d) * inv_dd, 0.0, 1.0);
    return a - t * d;
  }
  double key(const Eigen::Vector3d& x) const { return from_core(x).squaredNorm(); }
  /// The larger of the world-axis gap and the gap along w, the direction
  /// from the core's closest point q to the node's centre c: the core lies in
  /// {x : w . (x - q) <= 0} (q is its closest point to c), the node in
  /// {x : w . x >= w . c - sum |w_i| h_i}, so the gap along w / |w| is
  /// (|w|^2 - sum |w_i| h_i) / |w|.
  double node_lower(const Eigen::Vector3d& c, const Eigen::Vector3d& h) const {
    const double axes = box_gap_squared(centre, half, c, h);
    const Eigen::Vector3d w = from_core(c);
    const double w2 = w.squaredNorm();
    const double g = w2 - w.cwiseAbs().dot(h);
    return g > 0.0 ? std::max(axes, g * g / w2) : axes;
  }
  double key_of(double dist, double r) const { return key_of_core_distance(dist, core_radius, r); }
};

struct BoxMetric {
  Eigen::Matrix3d R_WB;
  Eigen::Matrix3d abs_R_BW;  // |R_WB^T|, for a world box's reach along the box axes
  Eigen::Vector3d p_WB;
  Eigen::Vector3d e;         // half extents
  Eigen::Vector3d reach_W;   // the box's world half extents

  explicit BoxMetric(const Box& s)
      : R_WB(s.X_WB.linear()),
        abs_R_BW(R_WB.transpose().cwiseAbs()),
        p_WB(s.X_WB.translation()),
        e(s.half_extents),
        reach_W(R_WB.cwiseAbs() * e) {}
  /// Signed distance from the box to the point x (Ericson 5.1.3 outside, the
  /// nearest face inside).
  double key(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d excess = (R_WB.transpose() * (x - p_WB)).cwiseAbs() - e;
    const double largest = excess.maxCoeff();
    return largest > 0.0 ? excess.cwiseMax(0.0).norm() : largest;
  }
  /// The larger of the gaps over the world axes and over the box's axes; when
  /// both are zero, the least depth any point of the node can have: the
  /// signed distance is at least max_k (|x_k| - e_k) in box coordinates x.
  double node_lower(const Eigen::Vector3d& c, const Eigen::Vector3d& h) const {
    const double axes_W = box_gap_squared(p_WB, reach_W, c, h);
    const Eigen::Vector3d least_B = ((R_WB.transpose() * (c - p_WB)).cwiseAbs() - abs_R_BW * h).cwiseMax(0.0) - e;
    const double axes_B = least_B.cwiseMax(0.0).squaredNorm();
    const double gap2 = std::max(axes_W, axes_B);
    return gap2 > 0.0 ? std::sqrt(gap2) : least_B.maxCoeff();
  }
  double key_of(double d, double r) const { return d + r; }
};

struct HalfspaceMetric {
  Eigen::Vector3d n;
  Eigen::Vector3d abs_n;
  double offset;

  explicit HalfspaceMetric(const Halfspace& s) : n(s.n_W), abs_n(s.n_W.cwiseAbs()), offset(s.offset) {}
  double key(const Eigen::Vector3d& x) const { return n.dot(x) - offset; }
  double node_lower(const Eigen::Vector3d& c, const Eigen::Vector3d& h) const {
    return n.dot(c) - abs_n.dot(h) - offset;
  }
  double key_of(double d, double r) const { return d + r; }
};

inline SphereMetric metric_of(const Sphere& s) { return SphereMetric(s); }
inline CapsuleMetric metric_of(const Capsule& s) { return CapsuleMetric(s); }
inline BoxMetric metric_of(const Box& s) { return BoxMetric(s); }
inline HalfspaceMetric metric_of(const Halfspace& s) { return HalfspaceMetric(s); }

/// signed_distance(shape, Sphere{p, r}) without the constructor's validation
/// (p and r were validated at build).
SignedDistanceResult point_sphere_distance(const Shape& shape_W, const Eigen::Vector3d& p_W, double r) noexcept {
  Sphere point;
  point.p_WC = p_W;
  point.radius = r;
  return std::visit([&](const auto& s) { return signed_distance(s, point); }, shape_W);
}

struct StackItem {
  double lower;
  std::uint32_t node;
  std::uint32_t begin;
  std::uint32_t end;
};

// Depth-first branch and bound over the implicit tree, the child with the
// smaller lower bound first. `threshold()` is read afresh at every test (the
// closest query lowers it as it finds points); `fails(lower, t)` says whether
// a node bound fails t; `scan_leaf(begin, end)` sees each leaf that passes.
template <class Metric, class Tree, class Threshold, class Fails, class ScanLeaf>
void branch_and_bound(const Metric& m, const Tree& tree, Threshold&& threshold, Fails&& fails, ScanLeaf&& scan_leaf) {
  const auto& nodes = tree.nodes;
  const std::size_t first_leaf = tree.leaf_count - 1;
  StackItem stack[kStackDepth];
  std::size_t top = 0;
  const double root_lower = m.node_lower(nodes[0].centre, nodes[0].half);
  if (fails(root_lower, threshold())) return;
  stack[top++] = {root_lower, 0, 0, static_cast<std::uint32_t>(tree.entries.size())};
  while (top > 0) {
    const StackItem item = stack[--top];
    if (fails(item.lower, threshold())) continue;
    if (item.node >= first_leaf) {
      scan_leaf(item.begin, item.end);
      continue;
    }
    const std::uint32_t mid = item.begin + (item.end - item.begin) / 2;
    const std::uint32_t left = 2 * item.node + 1;
    const std::uint32_t right = left + 1;
    const double left_lower = m.node_lower(nodes[left].centre, nodes[left].half);
    const double right_lower = m.node_lower(nodes[right].centre, nodes[right].half);
    const StackItem a{left_lower, left, item.begin, mid};
    const StackItem b{right_lower, right, mid, item.end};
    const bool left_first = left_lower <= right_lower;
    const StackItem& near = left_first ? a : b;
    const StackItem& far = left_first ? b : a;
    if (!fails(far.lower, threshold())) stack[top++] = far;
    if (!fails(near.lower, threshold())) stack[top++] = near;
  }
}

// Calls each(k, d) for every entry k of a leaf [begin, end) with d its
// signed distance to `s` (m) by the batched kernels, or for a half-space
// (no batch) its key, which is that distance plus the radius.
template <class S, class Metric, class Entries, class Each>
void scan_leaf_distances(const S& s, const Metric& m, const SphereColumns& columns, const Entries& entries,
                         double radius, std::uint32_t begin, std::uint32_t end, Each&& each) {
  if constexpr (std::is_same_v<S, Halfspace>) {
    for (std::uint32_t k = begin; k < end; ++k) each(k, m.key(entries[k].p_W) - radius);
  } else {
    double d[PointCloud::kLeafSize];
    batch_distances(s, columns, begin, end, d);
    for (std::uint32_t k = begin; k < end; ++k) each(k, d[k - begin]);
  }
}

}  // namespace

void PointCloud::reserve(std::size_t count) {
  require_valid(count, nullptr, 0.0);
  std::size_t leaves = 1;
  while (leaves * kLeafSize < count) leaves *= 2;
  entries_.reserve(count);
  columns_.reserve(count);
  slot_of_input_.reserve(count);
  nodes_.reserve(2 * leaves - 1);
}

template <class Source>
void PointCloud::build_from(const Source& source, std::size_t count, const Eigen::Isometry3d* X_WS, double radius) {
  entries_.clear();
  slot_of_input_.clear();
  nodes_.clear();
  leaf_count_ = 0;
  dropped_ = 0;
  radius_ = 0.0;
  bounds_ = Aabb{};
  require_valid(count, X_WS, radius);

  slot_of_input_.resize(count, kDroppedSlot);
  entries_.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    Eigen::Vector3d p = source(i);
    if (X_WS != nullptr) p = X_WS->linear() * p + X_WS->translation();
    p = round_tiny_to_zero(p);  // as a Sphere's constructor would (shapes.h)
    if (in_range(p)) entries_.push_back({p, static_cast<std::uint32_t>(i)});
  }
  dropped_ = count - entries_.size();
  columns_.clear();
  radius_ = radius;
  const std::size_t n = entries_.size();
  if (n == 0) return;

  leaf_count_ = 1;
  while (leaf_count_ * kLeafSize < n) leaf_count_ *= 2;
  nodes_.resize(2 * leaf_count_ - 1);
  build_tree(0, 0, n);
  for (const Entry& e : entries_) {
    Sphere point;
    point.p_WC = e.p_W;
    point.radius = radius_;
    columns_.push_back(point);
  }
  for (std::size_t k = 0; k < n; ++k) slot_of_input_[entries_[k].input_index] = static_cast<std::uint32_t>(k);
}

void PointCloud::build_tree(std::size_t node, std::size_t begin, std::size_t end) {
  Eigen::Vector3d lower = Eigen::Vector3d::Constant(kInf);
  Eigen::Vector3d upper = Eigen::Vector3d::Constant(-kInf);
  for (std::size_t k = begin; k < end; ++k) {
    lower = lower.cwiseMin(entries_[k].p_W);
    upper = upper.cwiseMax(entries_[k].p_W);
  }
  nodes_[node] = {0.5 * (lower + upper), 0.5 * (upper - lower)};
  if (node == 0) bounds_ = {lower.array() - radius_, upper.array() + radius_};
  if (node + 1 >= leaf_count_) return;  // the last leaf_count_ nodes are leaves

  int axis = 0;
  (upper - lower).maxCoeff(&axis);
  const std::size_t mid = begin + (end - begin) / 2;
  std::nth_element(entries_.begin() + static_cast<std::ptrdiff_t>(begin),
                   entries_.begin() + static_cast<std::ptrdiff_t>(mid),
                   entries_.begin() + static_cast<std::ptrdiff_t>(end),
                   [axis](const Entry& a, const Entry& b) { return a.p_W[axis] < b.p_W[axis]; });
  build_tree(2 * node + 1, begin, mid);
  build_tree(2 * node + 2, mid, end);
}

void PointCloud::build(const double* xyz_W, std::size_t count, double radius) {
  build_from([xyz_W](std::size_t i) { return Eigen::Vector3d(xyz_W[3 * i], xyz_W[3 * i + 1], xyz_W[3 * i + 2]); },
             count, nullptr, radius);
}
void PointCloud::build(const double* xyz_S, std::size_t count, const Eigen::Isometry3d& X_WS, double radius) {
  build_from([xyz_S](std::size_t i) { return Eigen::Vector3d(xyz_S[3 * i], xyz_S[3 * i + 1], xyz_S[3 * i + 2]); },
             count, &X_WS, radius);
}
void PointCloud::build(const Eigen::Ref<const PointMatrix>& p_W, double radius) {
  build_from([&p_W](std::size_t i) { return Eigen::Vector3d(p_W.row(static_cast<Eigen::Index>(i)).transpose()); },
             static_cast<std::size_t>(p_W.rows()), nullptr, radius);
}
void PointCloud::build(const Eigen::Ref<const PointMatrix>& p_S, const Eigen::Isometry3d& X_WS, double radius) {
  build_from([&p_S](std::size_t i) { return Eigen::Vector3d(p_S.row(static_cast<Eigen::Index>(i)).transpose()); },
             static_cast<std::size_t>(p_S.rows()), &X_WS, radius);
}
void PointCloud::build(const std::vector<Eigen::Vector3d>& p_W, double radius) {
  build_from([&p_W](std::size_t i) { return p_W[i]; }, p_W.size(), nullptr, radius);
}
void PointCloud::build(const std::vector<Eigen::Vector3d>& p_S, const Eigen::Isometry3d& X_WS, double radius) {
  build_from([&p_S](std::size_t i) { return p_S[i]; }, p_S.size(), &X_WS, radius);
}

Eigen::Vector3d PointCloud::point(std::size_t input_index) const noexcept {
  if (input_index >= slot_of_input_.size() || slot_of_input_[input_index] == kDroppedSlot) {
    return Eigen::Vector3d::Constant(kNaN);
  }
  return entries_[slot_of_input_[input_index]].p_W;
}

void PointCloud::swap(PointCloud& other) noexcept {
  entries_.swap(other.entries_);
  columns_.swap(other.columns_);
  slot_of_input_.swap(other.slot_of_input_);
  nodes_.swap(other.nodes_);
  std::swap(leaf_count_, other.leaf_count_);
  std::swap(dropped_, other.dropped_);
  std::swap(radius_, other.radius_);
  std::swap(bounds_, other.bounds_);
}

bool PointCloud::closest(const Shape& shape_W, double bound, PointHit* hit) const noexcept {
  if (entries_.empty()) return false;
  struct TreeView {
    const std::vector<Node>& nodes;
    std::size_t leaf_count;
    const std::vector<Entry>& entries;
  } tree{nodes_, leaf_count_, entries_};
  std::size_t best_slot = entries_.size();
  std::visit(
      [&](const auto& s) {
        const auto m = metric_of(s);
        double best = m.key_of(bound, radius_);
        branch_and_bound(
            m, tree, [&best] { return best; }, [](double value, double t) { return !(value < t); },
            [&](std::uint32_t begin, std::uint32_t end) {
              scan_leaf_distances(s, m, columns_, entries_, radius_, begin, end, [&](std::uint32_t k, double d) {
                const double key = m.key_of(d, radius_);
                if (key < best) {
                  best = key;
                  best_slot = k;
                }
              });
            });
      },
      shape_W);
  if (best_slot == entries_.size()) return false;
  const Entry& e = entries_[best_slot];
  const SignedDistanceResult result = point_sphere_distance(shape_W, e.p_W, radius_);
  // The key and the kernel agree to rounding; the kernel has the last word.
  if (!(result.distance < bound)) return false;
  hit->index = e.input_index;
  hit->result = result;
  return true;
}

void PointCloud::visit_within(const Shape& shape_W, double max_distance, HitCallback f, void* context) const noexcept {
  if (entries_.empty()) return;
  struct TreeView {
    const std::vector<Node>& nodes;
    std::size_t leaf_count;
    const std::vector<Entry>& entries;
  } tree{nodes_, leaf_count_, entries_};
  std::visit(
      [&](const auto& s) {
        const auto m = metric_of(s);
        const double limit = m.key_of(max_distance + kScreenSlack, radius_);
        branch_and_bound(
            m, tree, [limit] { return limit; }, [](double value, double t) { return !(value <= t); },
            [&](std::uint32_t begin, std::uint32_t end) {
              scan_leaf_distances(s, m, columns_, entries_, radius_, begin, end, [&](std::uint32_t k, double d) {
                if (!(d <= max_distance + kScreenSlack)) return;
                PointHit hit;
                hit.index = entries_[k].input_index;
                hit.result = point_sphere_distance(shape_W, entries_[k].p_W, radius_);
                if (hit.result.distance <= max_distance) f(context, hit);
              });
            });
      },
      shape_W);
}

}  // namespace clearance
