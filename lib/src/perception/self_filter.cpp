#include "clearance/perception/self_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <variant>

#include "clearance/kernels/signed_distance.h"

namespace clearance {
namespace {

constexpr std::size_t kBitsPerWord = 64;

/// Each grown box is grown by this fraction of its scale (its largest
/// |coordinate| plus the padding) beyond the padding: the kernels' distances
/// carry rounding of ~1e-15 of the scale, so no point the kernel puts within
/// the padding lies outside the box by rounding.
constexpr double kGrowSlackRelative = 1e-12;

std::size_t words_for(std::size_t shapes) { return (shapes + kBitsPerWord - 1) / kBitsPerWord; }

}  // namespace

void SelfFilter::reserve(std::size_t shape_count) {
  shapes_.reserve(shape_count);
  halfspaces_.reserve(shape_count);
  grown_.reserve(shape_count);
  bits_.reserve(kMaxCells * words_for(shape_count));
}

void SelfFilter::set_shapes(const Shape* shapes_W, std::size_t count, double padding) {
  shapes_.clear();
  halfspaces_.clear();
  grown_.clear();
  bits_.clear();
  padding_ = 0.0;
  bounds_ = Aabb{};
  dims_.setZero();
  cell_ = 0.0;
  inverse_cell_ = 0.0;
  words_ = 0;
  if (!(padding >= 0.0 && padding <= kMaxShapeSize)) {
    std::ostringstream why;
    why << "SelfFilter::set_shapes: padding must be finite and in [0, " << kMaxShapeSize << "] m (got " << padding
        << ")";
    throw std::invalid_argument(why.str());
  }
  if (count > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("SelfFilter::set_shapes: shape count above 2^32 - 1");
  }
  for (std::size_t i = 0; i < count; ++i) {
    try {
      validate(shapes_W[i]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("SelfFilter::set_shapes: shape " + std::to_string(i) + ": " + e.what());
    }
  }
  shapes_.assign(shapes_W, shapes_W + count);
  padding_ = padding;

  for (std::size_t i = 0; i < count; ++i) {
    if (std::holds_alternative<Halfspace>(shapes_[i])) {
      halfspaces_.push_back(static_cast<std::uint32_t>(i));
      grown_.emplace_back();
      continue;
    }
    const Aabb box = aabb_of(shapes_[i]);
    const double scale = std::max(box.lower.cwiseAbs().maxCoeff(), box.upper.cwiseAbs().maxCoeff()) + padding;
    const double grow = padding + kGrowSlackRelative * scale;
    grown_.push_back({box.lower.array() - grow, box.upper.array() + grow});
    bounds_ = bounds_.merged(grown_.back());
  }
  if (halfspaces_.size() == count) return;  // nothing bounded: no grid

  // Cubic cells, at most kMaxCells of them: start from the edge that would
  // fill the union box's volume exactly, and widen it until the rounded-up
  // counts fit (a flat or thin union box has axes of one cell).
  const Eigen::Vector3d extent = bounds_.upper - bounds_.lower;
  const double longest = extent.maxCoeff();
  double cell =
      std::max(std::cbrt(extent.prod() / static_cast<double>(kMaxCells)), longest / static_cast<double>(kMaxCells));
  if (!(cell > 0.0)) cell = 1.0;  // a single point: one cell
  Eigen::Vector3i dims;
  for (;;) {
    std::size_t cells = 1;
    for (int a = 0; a < 3; ++a) {
      dims[a] = std::max(1, static_cast<int>(std::ceil(extent[a] / cell)));
      cells *= static_cast<std::size_t>(dims[a]);
    }
    if (cells <= kMaxCells) break;
    cell *= 1.05;
  }
  dims_ = dims;
  cell_ = cell;
  inverse_cell_ = 1.0 / cell;
  words_ = words_for(count);
  bits_.assign(static_cast<std::size_t>(dims.prod()) * words_, 0);

  for (std::size_t i = 0; i < count; ++i) {
    if (std::holds_alternative<Halfspace>(shapes_[i])) continue;
    Eigen::Vector3i lo;
    Eigen::Vector3i hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::clamp(static_cast<int>(std::floor((grown_[i].lower[a] - bounds_.lower[a]) * inverse_cell_)), 0,
                         dims_[a] - 1);
      hi[a] = std::clamp(static_cast<int>(std::floor((grown_[i].upper[a] - bounds_.lower[a]) * inverse_cell_)), 0,
                         dims_[a] - 1);
    }
    const std::uint64_t bit = std::uint64_t{1} << (i % kBitsPerWord);
    const std::size_t word = i / kBitsPerWord;
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        const std::size_t row = (static_cast<std::size_t>(z) * dims_.y() + y) * dims_.x();
        for (int x = lo.x(); x <= hi.x(); ++x) bits_[(row + x) * words_ + word] |= bit;
      }
    }
  }
}

bool SelfFilter::near_shape(std::size_t shape, const Eigen::Vector3d& p_W) const noexcept {
  Sphere point;
  point.p_WC = round_tiny_to_zero(p_W);  // as the constructor would (shapes.h)
  return std::visit([&](const auto& s) { return signed_distance(point, s).distance <= padding_; }, shapes_[shape]);
}

bool SelfFilter::is_near(const Eigen::Vector3d& p_W) const noexcept {
  if (!p_W.allFinite()) return false;
  // Inside the union box (false for NaN): the shapes of the point's cell.
  if ((p_W.array() >= bounds_.lower.array()).all() && (p_W.array() <= bounds_.upper.array()).all()) {
    std::size_t index = 0;
    for (int a = 2; a >= 0; --a) {
      const int i = std::min(static_cast<int>((p_W[a] - bounds_.lower[a]) * inverse_cell_), dims_[a] - 1);
      index = index * static_cast<std::size_t>(dims_[a]) + static_cast<std::size_t>(i);
    }
    const std::uint64_t* words = bits_.data() + index * words_;
    for (std::size_t w = 0; w < words_; ++w) {
      for (std::uint64_t bits = words[w]; bits != 0; bits &= bits - 1) {
        const auto b = static_cast<std::size_t>(__builtin_ctzll(bits));
        if (near_shape(w * kBitsPerWord + b, p_W)) return true;
      }
    }
  }
  for (std::uint32_t h : halfspaces_) {
    if (near_shape(h, p_W)) return true;
  }
  return false;
}

std::size_t SelfFilter::mask(const Eigen::Vector3d* p_W, std::size_t count, std::uint8_t* near) const noexcept {
  std::size_t n = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const bool is = is_near(p_W[i]);
    near[i] = is ? 1 : 0;
    n += is ? 1 : 0;
  }
  return n;
}

std::size_t SelfFilter::remove_near(std::vector<Eigen::Vector3d>* p_W) const noexcept {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < p_W->size(); ++i) {
    if (!is_near((*p_W)[i])) (*p_W)[kept++] = (*p_W)[i];
  }
  const std::size_t removed = p_W->size() - kept;
  p_W->resize(kept);
  return removed;
}

std::size_t filter_points_near_shapes(const std::vector<Shape>& shapes_W, double padding,
                                      std::vector<Eigen::Vector3d>* p_W) {
  SelfFilter filter;
  filter.set_shapes(shapes_W, padding);
  return filter.remove_near(p_W);
}

}  // namespace clearance
