// The dynamic AABB tree against a flat list: every traversal visits exactly
// the leaves a brute-force scan accepts, through inserts, moves and removes.

#include "clearance/monitor/aabb_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <limits>
#include <set>
#include <stdexcept>
#include <vector>

namespace clearance {
namespace {

Aabb random_box(std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> pos(-spread, spread);
  std::uniform_real_distribution<double> size(0.0, 0.3);
  const Eigen::Vector3d c(pos(rng), pos(rng), pos(rng));
  const Eigen::Vector3d h(size(rng), size(rng), size(rng));
  return {c - h, c + h};
}

// The height bound of an AVL tree with n leaves (Knuth, TAOCP 6.2.3):
// h < 1.4405 log2(n + 2) - 0.3277.
int height_bound(int n) { return static_cast<int>(std::floor(1.4405 * std::log2(n + 2.0) - 0.3277)); }

class AabbTreeEdits : public ::testing::TestWithParam<double> {};

// With a margin the tree holds fat boxes; the visitor then tests the tight
// box, as the monitor does, and must find the same leaves.
TEST_P(AabbTreeEdits, QueriesMatchBruteForceThroughEdits) {
  const double margin = GetParam();
  std::mt19937_64 rng(3);
  AabbTree tree(margin);
  std::map<int, Aabb> live;  // payload -> box
  std::map<int, int> leaf_of;
  int next_payload = 0;
  for (int round = 0; round < 60; ++round) {
    for (int i = 0; i < 50; ++i) {
      const Aabb box = random_box(rng, 2.0);
      leaf_of[next_payload] = tree.insert(box, next_payload);
      live[next_payload++] = box;
    }
    // Move some, remove some.
    for (auto it = live.begin(); it != live.end();) {
      const int r = std::uniform_int_distribution<int>(0, 9)(rng);
      if (r == 0) {
        tree.remove(leaf_of[it->first]);
        leaf_of.erase(it->first);
        it = live.erase(it);
        continue;
      }
      if (r <= 2) {
        it->second = random_box(rng, 2.0);
        tree.move(leaf_of[it->first], it->second);
      } else if (r <= 5) {
        // A small motion: with a margin, mostly inside the fat box.
        std::uniform_real_distribution<double> jitter(-0.01, 0.01);
        const Eigen::Vector3d step(jitter(rng), jitter(rng), jitter(rng));
        it->second = {it->second.lower + step, it->second.upper + step};
        tree.move(leaf_of[it->first], it->second);
      }
      ++it;
    }
    // A rebuild now and then: the edits after it must keep it balanced.
    if (round % 10 == 9) tree.rebuild();
    ASSERT_EQ(tree.size(), static_cast<int>(live.size()));
    ASSERT_TRUE(tree.is_consistent()) << "round " << round;
    EXPECT_LE(tree.height(), height_bound(tree.size()));
    for (const auto& [payload, box] : live) ASSERT_TRUE(tree.box(leaf_of[payload]).contains(box)) << payload;

    const Aabb probe = random_box(rng, 2.0);
    for (double range : {0.0, 0.1, 0.5}) {
      std::set<int> want;
      for (const auto& [payload, box] : live) {
        if (may_be_within(probe, box, range)) want.insert(payload);
      }
      std::set<int> got;
      tree.query([&](const Aabb& node) { return may_be_within(probe, node, range); },
                 [&](int payload) {
                   if (may_be_within(probe, live.at(payload), range)) got.insert(payload);
                 });
      EXPECT_EQ(got, want) << "round " << round << " range " << range;
    }
    // Nearest box by gap: branch and bound visits a leaf with the least gap.
    double want_best = std::numeric_limits<double>::infinity();
    for (const auto& [payload, box] : live) want_best = std::min(want_best, std::sqrt(gap_squared(probe, box)));
    double best = std::numeric_limits<double>::infinity();
    int visited = 0;
    tree.branch_and_bound([&](const Aabb& node) { return std::sqrt(gap_squared(probe, node)); },
                          [&](double gap) { return gap >= best; },
                          [&](int payload) {
                            ++visited;
                            best = std::min(best, std::sqrt(gap_squared(probe, live.at(payload))));
                          });
    EXPECT_LT(visited, static_cast<int>(live.size()));  // it prunes
    EXPECT_EQ(best, want_best) << "round " << round;
  }
}

INSTANTIATE_TEST_SUITE_P(Margins, AabbTreeEdits, ::testing::Values(0.0, 0.05));

// The top-down build splits so that every subtree of m leaves has height
// ceil(log2 m), whatever the boxes: spread, all at one place, or half of
// them at one place; queries then match a flat scan.
TEST(AabbTree, RebuildIsBalancedForAnyBoxes) {
  std::mt19937_64 rng(11);
  for (int n : {1, 2, 3, 5, 17, 100, 1000, 4097}) {
    for (int layout = 0; layout < 3; ++layout) {
      AabbTree tree(0.01);
      std::vector<Aabb> boxes;
      for (int i = 0; i < n; ++i) {
        const bool stacked = layout == 1 || (layout == 2 && i % 2 == 0);
        boxes.push_back(stacked ? Aabb{Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 3)} : random_box(rng, 5.0));
        tree.insert(boxes.back(), i);
      }
      tree.rebuild();
      ASSERT_TRUE(tree.is_consistent()) << n << " layout " << layout;
      int ceil_log2 = 0;
      while ((1 << ceil_log2) < n) ++ceil_log2;
      EXPECT_EQ(tree.height(), ceil_log2) << n << " layout " << layout;
      const Aabb probe = random_box(rng, 5.0);
      std::set<int> want;
      std::set<int> got;
      for (int i = 0; i < n; ++i) {
        if (may_be_within(probe, boxes[static_cast<std::size_t>(i)], 1.0)) want.insert(i);
      }
      tree.query([&](const Aabb& node) { return may_be_within(probe, node, 1.0); },
                 [&](int payload) {
                   if (may_be_within(probe, boxes[static_cast<std::size_t>(payload)], 1.0)) got.insert(payload);
                 });
      EXPECT_EQ(got, want) << n << " layout " << layout;
      for (int i = 0; i < 50; ++i) tree.insert(random_box(rng, 5.0), n + i);
      EXPECT_TRUE(tree.is_consistent()) << n << " layout " << layout;
      EXPECT_LE(tree.height(), height_bound(tree.size()));
    }
  }
}

// A box far from all the others is cheapest, by the surface-area heuristic,
// beside the root; splicing it there would leave the root's subtrees
// levels apart. Clustered boxes, then far ones, one at a time.
TEST(AabbTree, FarBoxesKeepTheBalance) {
  std::mt19937_64 rng(5);
  AabbTree tree;
  for (int i = 0; i < 64; ++i) tree.insert(random_box(rng, 0.5), i);
  for (int i = 0; i < 64; ++i) {
    const Eigen::Vector3d c(10.0 * (i + 1), 0, 0);
    tree.insert({c.array() - 0.1, c.array() + 0.1}, 64 + i);
    ASSERT_TRUE(tree.is_consistent()) << i;
    ASSERT_LE(tree.height(), height_bound(tree.size())) << i;
  }
}

TEST(AabbTree, SortedInsertionStaysShallow) {
  // Boxes along a line, inserted in order, then removed from one end: the
  // worst cases for insertion and removal without rebalancing.
  AabbTree tree;
  std::vector<int> leaves;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d c(0.01 * i, 0, 0);
    leaves.push_back(tree.insert({c.array() - 0.004, c.array() + 0.004}, i));
    ASSERT_LE(tree.height(), height_bound(tree.size())) << i;
  }
  ASSERT_TRUE(tree.is_consistent());
  for (int i = 0; i < 4000; ++i) {
    tree.remove(leaves[static_cast<std::size_t>(i)]);
    ASSERT_LE(tree.height(), height_bound(tree.size())) << i;
  }
  ASSERT_TRUE(tree.is_consistent());
  tree.clear();
  EXPECT_EQ(tree.size(), 0);
  EXPECT_EQ(tree.height(), -1);
}

// A move inside the fat box leaves the tree alone; one beyond it, or one that
// leaves the fat box more than four margins too loose, re-inserts the leaf.
TEST(AabbTree, FatBoxesAbsorbSmallMoves) {
  AabbTree tree(0.1);
  const Aabb box{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)};
  const int leaf = tree.insert(box, 7);
  tree.insert({Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(4, 1, 1)}, 8);
  EXPECT_TRUE(tree.box(leaf).lower.isApprox(Eigen::Vector3d::Constant(-0.1)));
  EXPECT_TRUE(tree.box(leaf).upper.isApprox(Eigen::Vector3d::Constant(1.1)));
  const Eigen::Vector3d small(0.05, -0.05, 0.09);
  EXPECT_FALSE(tree.move(leaf, {box.lower + small, box.upper + small}));
  EXPECT_TRUE(tree.box(leaf).lower.isApprox(Eigen::Vector3d::Constant(-0.1)));
  const Eigen::Vector3d large(0.11, 0, 0);
  EXPECT_TRUE(tree.move(leaf, {box.lower + large, box.upper + large}));
  EXPECT_NEAR(tree.box(leaf).lower.x(), 0.01, 1e-15);
  // Shrunk to a point in the middle: more than 0.4 m of slack on each side.
  const Eigen::Vector3d middle(0.61, 0.5, 0.5);
  EXPECT_TRUE(tree.move(leaf, {middle, middle}));
  EXPECT_TRUE(tree.is_consistent());
  EXPECT_EQ(tree.payload(leaf), 7);
  EXPECT_THROW(AabbTree(-1.0), std::invalid_argument);
  EXPECT_THROW(AabbTree(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

}  // namespace
}  // namespace clearance
