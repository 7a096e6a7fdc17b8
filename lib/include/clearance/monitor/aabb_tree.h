#pragma once
// Dynamic bounding-volume hierarchy of axis-aligned boxes, the monitor's
// broad phase over obstacles (the structure of Box2D's b2DynamicTree and
// FCL's DynamicAABBTreeCollisionManager).
//
// Leaves are inserted by the surface-area heuristic and removed by promoting
// their sibling. Each leaf holds its box grown by a margin (a "fat" box): a
// move whose new box still fits inside the fat one changes nothing, so small
// motions cost O(1); a larger move is a remove and a re-insert. After every
// insert and remove, AVL rotations on the path to the root keep the two
// subtrees of every node within one level of each other, so the height stays
// below 1.45 log2(n + 2) and every edit costs O(log n): no edit ever rebuilds
// the tree, and a traversal stack of kMaxDepth entries always suffices.
// Leaf ids stay valid until the leaf is removed.
//
// Allocation: insert() may grow the node pool; remove(), move() and every
// traversal allocate nothing once the pool holds as many nodes as the tree
// ever had (reserve() sets that up front).
//
// Layout: traversals read only one 64-byte record per internal node, its
// children's boxes (bounds rounded outward to float, so that a record is one
// cache line) with their ids and payloads; the full nodes, touched by edits,
// live apart. With 10^4 obstacles the nodes no longer fit the core's cache,
// and reading a node and both children cost three lines a step.

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "clearance/geometry/aabb.h"

namespace clearance {

class AabbTree {
 public:
  static constexpr int kNone = -1;
  static constexpr int kMaxDepth = 128;

  /// `margin` (m, >= 0, finite): how far each leaf's box is grown.
  explicit AabbTree(double margin = 0.0);

  /// Room for `leaves` leaves without growing the pools.
  void reserve(int leaves);
  /// Adds a leaf holding `box` (grown by the margin) and `payload`;
  /// returns its id.
  int insert(const Aabb& box, int payload);
  /// Removes the leaf `leaf`.
  void remove(int leaf) noexcept;
  /// Gives the leaf a new box. Returns false when the leaf's fat box still
  /// holds `box` and is not too loose for it (grown by at most four margins
  /// on any side), and nothing changed; true when the leaf was re-inserted.
  bool move(int leaf, const Aabb& box) noexcept;
  void set_payload(int leaf, int payload) noexcept;
  /// Rebuilds the whole tree top-down by the surface-area heuristic, as
  /// balanced as the edits keep it (O(n log n), allocation-free: a tighter
  /// tree after many edits); leaf ids are kept.
  void rebuild() noexcept;
  /// Replaces the tree by one leaf per box (payload i for boxes[i]), built
  /// top-down in
  /// O(n log n) without the insertions' rotations. Allocates only when the
  /// pools are smaller than `count` leaves.
  void assign(const Aabb* boxes, int count);
  void clear() noexcept;

  int size() const noexcept { return leaf_count_; }
  /// Longest root-to-leaf path in edges; 0 for a single leaf, -1 when empty.
  int height() const noexcept { return root_ == kNone ? -1 : node(root_).height; }
  double margin() const noexcept { return margin_; }
  /// The leaf's fat box: its last inserted box grown by the margin.
  const Aabb& box(int leaf) const noexcept { return node(leaf).box; }
  /// Checks the structure (links, boxes holding their children, heights,
  /// balance); for tests.
  bool is_consistent() const noexcept;
  int payload(int leaf) const noexcept { return node(leaf).payload; }

  /// Branch and bound. `key(box)` is a lower bound on what a node's leaves
  /// can give (a squared gap, say), computed once per node from a box that
  /// holds the node's (its bounds rounded outward to float; a key must not
  /// grow when the box does); a node is
  /// pruned when `prune(key)` holds at the time it is popped, so a visitor
  /// that tightens its bound prunes what is still queued. Of two children
  /// the one with the smaller key is visited first; `visit_leaf(payload)`
  /// runs for every leaf not pruned.
  template <typename Key, typename Prune, typename VisitLeaf>
  void branch_and_bound(Key&& key, Prune&& prune, VisitLeaf&& visit_leaf) const noexcept;

  /// Calls `visit_leaf(payload)` for every leaf whose box passes `accept`,
  /// pruning internal nodes that fail it. `accept` sees boxes that hold the
  /// nodes' (rounded outward to float, as above), so the visitor tests the
  /// leaf's own box if it needs the exact answer.
  template <typename Accept, typename VisitLeaf>
  void query(Accept&& accept, VisitLeaf&& visit_leaf) const noexcept;

 private:
  struct Node {
    Aabb box;
    int parent = kNone;  // next free node while on the free list
    int left = kNone;    // kNone for a leaf
    int right = kNone;
    int height = 0;
    int payload = kNone;
    bool is_leaf() const noexcept { return left == kNone; }
  };

  /// What a traversal reads of an internal node: for child k, its box's
  /// bounds rounded outward to float, `ref` (the child's id, or ~id for a
  /// leaf) and its payload.
  struct alignas(64) Children {
    float lower[2][3];
    float upper[2][3];
    int ref[2];
    int payload[2];
    Aabb box(int k) const noexcept {
      return {Eigen::Vector3d(lower[k][0], lower[k][1], lower[k][2]),
              Eigen::Vector3d(upper[k][0], upper[k][1], upper[k][2])};
    }
  };
  static_assert(sizeof(Children) == 64, "one cache line a record");

  const Node& node(int id) const noexcept { return nodes_[static_cast<std::size_t>(id)]; }
  Node& node(int id) noexcept { return nodes_[static_cast<std::size_t>(id)]; }
  void grow_pool();
  int allocate_node();
  int allocate_reserved_node() noexcept;
  void free_node(int id) noexcept;
  void insert_leaf(int leaf) noexcept;
  void remove_leaf(int leaf) noexcept;
  void refit_upwards(int id) noexcept;
  int balance(int id) noexcept;
  void replace_child(int parent, int old_child, int new_child) noexcept;
  void update_from_children(int id) noexcept;
  Aabb fattened(const Aabb& box) const noexcept;
  int build(int begin, int end) noexcept;
  void sync_children(int id) noexcept;
  int ref_of(int id) const noexcept { return node(id).is_leaf() ? ~id : id; }

  std::vector<Node> nodes_;
  std::vector<Children> children_;  // by node id, valid for internal nodes
  std::vector<int> leaves_scratch_;  // rebuild()'s working list, sized with the pool
  int root_ = kNone;
  int free_list_ = kNone;
  int free_count_ = 0;
  int leaf_count_ = 0;
  double margin_ = 0.0;
};

template <typename Key, typename Prune, typename VisitLeaf>
void AabbTree::branch_and_bound(Key&& key, Prune&& prune, VisitLeaf&& visit_leaf) const noexcept {
  if (root_ == kNone) return;
  struct Entry {
    int ref;  // node id, or ~id for a leaf
    int payload;
    double key;
  };
  std::array<Entry, kMaxDepth> stack;
  int top = 0;
  stack[top++] = {ref_of(root_), node(root_).payload, key(node(root_).box)};
  while (top > 0) {
    const Entry entry = stack[--top];
    if (prune(entry.key)) continue;
    if (entry.ref < 0) {
      visit_leaf(entry.payload);
      continue;
    }
    const Children& c = children_[static_cast<std::size_t>(entry.ref)];
    Entry near{c.ref[0], c.payload[0], key(c.box(0))};
    Entry far{c.ref[1], c.payload[1], key(c.box(1))};
    if (far.key < near.key) std::swap(near, far);
    // Pushed last is popped first: the nearer child.
    if (!prune(far.key)) stack[top++] = far;
    if (!prune(near.key)) stack[top++] = near;
  }
}

template <typename Accept, typename VisitLeaf>
void AabbTree::query(Accept&& accept, VisitLeaf&& visit_leaf) const noexcept {
  if (root_ == kNone) return;
  if (!accept(node(root_).box)) return;
  if (node(root_).is_leaf()) {
    visit_leaf(node(root_).payload);
    return;
  }
  std::array<int, kMaxDepth> stack;
  int top = 0;
  stack[top++] = root_;
  while (top > 0) {
    const Children& c = children_[static_cast<std::size_t>(stack[--top])];
    for (int k = 0; k < 2; ++k) {
      if (!accept(c.box(k))) continue;
      if (c.ref[k] < 0) {
        visit_leaf(c.payload[k]);
      } else {
        stack[top++] = c.ref[k];
      }
    }
  }
}

}  // namespace clearance
