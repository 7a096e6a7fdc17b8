// The dynamic AABB tree against a flat list: every traversal visits exactly
// the leaves a brute-force scan accepts, through inserts, moves and removes.

#include "clearance/monitor/aabb_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

namespace clearance {
namespace {

Aabb random_box(std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> pos(-spread, spread);
  std::uniform_real_distribution<double> size(0.0, 0.3);
  const Eigen::Vector3d c(pos(rng), pos(rng), pos(rng));
  const Eigen::Vector3d h(size(rng), size(rng), size(rng));
  return {c - h, c + h};
}

// Height of a balanced tree with n leaves plus the slack the tree allows.
int height_bound(int n) { return static_cast<int>(std::ceil(std::log2(std::max(n, 2)))) + AabbTree::kHeightSlack; }

TEST(AabbTree, QueriesMatchBruteForceThroughEdits) {
  std::mt19937_64 rng(3);
  AabbTree tree;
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
      }
      ++it;
    }
    ASSERT_EQ(tree.size(), static_cast<int>(live.size()));
    EXPECT_LE(tree.height(), height_bound(tree.size()));

    const Aabb probe = random_box(rng, 2.0);
    for (double range : {0.0, 0.1, 0.5}) {
      std::set<int> want;
      for (const auto& [payload, box] : live) {
        if (may_be_within(probe, box, range)) want.insert(payload);
      }
      std::set<int> got;
      tree.query([&](const Aabb& node) { return may_be_within(probe, node, range); },
                 [&](int payload) { got.insert(payload); });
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

TEST(AabbTree, SortedInsertionStaysShallow) {
  // Boxes along a line, inserted in order: the worst case for insertion
  // without rebalancing; the rebuild keeps the height bounded.
  AabbTree tree;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d c(0.01 * i, 0, 0);
    tree.insert({c.array() - 0.004, c.array() + 0.004}, i);
    ASSERT_LE(tree.height(), height_bound(tree.size())) << i;
  }
  tree.clear();
  EXPECT_EQ(tree.size(), 0);
  EXPECT_EQ(tree.height(), -1);
}

}  // namespace
}  // namespace clearance
