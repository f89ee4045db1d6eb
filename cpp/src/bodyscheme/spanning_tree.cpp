#include "myoctl/bodyscheme/spanning_tree.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "myoctl/core/errors.h"
#include "union_find.h"

namespace myoctl::bodyscheme {
namespace {

void check_edges(int n_parts, const std::vector<TreeEdge>& edges, double penalty) {
  check_at_least("n_parts", n_parts, 1);
  check_non_negative("penalty", penalty);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const TreeEdge& e = edges[i];
    const std::string name = "edges[" + std::to_string(i) + "]";
    if (e.a < 0 || e.a >= n_parts || e.b < 0 || e.b >= n_parts) {
      throw_argument_error(name, "part out of range [0, " + std::to_string(n_parts) + "): " + std::to_string(e.a) +
                                     " - " + std::to_string(e.b));
    }
    if (e.a == e.b) throw_argument_error(name, "joins part " + std::to_string(e.a) + " to itself");
    if (e.complexity < 0) throw_argument_error(name, "negative complexity " + std::to_string(e.complexity));
    if (!std::isfinite(e.cost)) throw_argument_error(name, "cost is not finite");
  }
}

// Kruskal over the edges of complexity <= max_complexity (all if negative).
std::optional<std::vector<int>> kruskal(int n_parts, const std::vector<TreeEdge>& edges, double penalty,
                                        int max_complexity) {
  std::vector<int> order;
  for (int i = 0; i < static_cast<int>(edges.size()); ++i) {
    if (max_complexity < 0 || edges[i].complexity <= max_complexity) order.push_back(i);
  }
  const auto weight = [&](int i) { return edges[i].cost + penalty * edges[i].complexity; };
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return weight(x) < weight(y); });
  detail::UnionFind parts(n_parts);
  std::vector<int> tree;
  for (int i : order) {
    if (static_cast<int>(tree.size()) == n_parts - 1) break;
    if (parts.unite(edges[i].a, edges[i].b)) tree.push_back(i);
  }
  if (static_cast<int>(tree.size()) != n_parts - 1) return std::nullopt;
  return tree;
}

}  // namespace

std::optional<std::vector<int>> minimum_spanning_tree(int n_parts, const std::vector<TreeEdge>& edges,
                                                      double penalty) {
  check_edges(n_parts, edges, penalty);
  return kruskal(n_parts, edges, penalty, -1);
}

std::optional<LayeredTree> layered_spanning_tree(int n_parts, const std::vector<TreeEdge>& edges, double penalty) {
  check_edges(n_parts, edges, penalty);
  int top = 0;
  for (const TreeEdge& e : edges) top = std::max(top, e.complexity);
  for (int layer = 0; layer <= top; ++layer) {
    if (auto tree = kruskal(n_parts, edges, penalty, layer)) return LayeredTree{std::move(*tree), layer};
  }
  return std::nullopt;
}

}  // namespace myoctl::bodyscheme
