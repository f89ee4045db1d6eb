// The structure of a body scheme: the minimal spanning tree over the valid
// local models between body parts (Sturm et al., §IV-C).
//
// Each candidate edge is one local model between body parts a and b with a
// complexity (the number of action signals it depends on, |A_ab|) and a cost
// (its prediction error on the test window; lower is better). The quality of
// a tree (Eq. 4) is the data fit minus a complexity penalty, so the tree to
// find minimises
//   Σ_e cost_e + penalty · Σ_e complexity_e
// over the spanning trees built from the candidates, which Kruskal's
// algorithm finds exactly for these additive weights.
//
// layered_spanning_tree searches the paper's way: layer c holds the edges of
// complexity <= c, and the first layer whose edges span every body part gives
// the answer. That is the same optimum as Kruskal over all the candidates
// whenever penalty exceeds the spread of the costs (max - min over the
// candidates): an optimal tree then never uses an edge of a higher layer than
// it must (the bottleneck property of minimum spanning trees). Its use is
// that the local models of higher layers need never be sampled and trained
// while a lower layer already spans.
//
// Pure functions: thread-safe, allocate their results.
#pragma once

#include <optional>
#include <vector>

namespace myoctl::bodyscheme {

struct TreeEdge {
  int a = 0, b = 0;     // body parts, 0 <= a, b < n_parts, a != b
  int complexity = 0;   // >= 0
  double cost = 0.0;    // finite
};

// Indices into `edges` of a spanning tree of minimal total weight
// cost + penalty * complexity (ties broken by edge index, so the result is
// deterministic), in increasing weight; nullopt if the edges do not connect
// all n_parts parts. n_parts >= 1 (one part: the empty tree). Throws
// std::invalid_argument naming the edge for a part out of range, a self
// edge, a negative complexity or a non-finite cost, and for a negative or
// non-finite penalty.
std::optional<std::vector<int>> minimum_spanning_tree(int n_parts, const std::vector<TreeEdge>& edges,
                                                      double penalty);

// The layered search: for c = 0, 1, ..., max complexity, the minimum spanning
// tree over the edges of complexity <= c; the first that spans is returned,
// with the layer it was found in. Same checks as minimum_spanning_tree.
struct LayeredTree {
  std::vector<int> edges;  // indices into the candidates
  int layer = 0;           // the highest complexity it needed
};
std::optional<LayeredTree> layered_spanning_tree(int n_parts, const std::vector<TreeEdge>& edges, double penalty);

}  // namespace myoctl::bodyscheme
