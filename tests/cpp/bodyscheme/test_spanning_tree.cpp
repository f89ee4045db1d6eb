// The structure search: Kruskal against brute force over every edge subset,
// the layered search against the global optimum when the penalty exceeds the
// spread of the costs (and a case where it does not), a hand-built body
// graph, disconnected graphs and argument checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "myoctl/bodyscheme/spanning_tree.h"
#include "myoctl/core/rng.h"

namespace myoctl::bodyscheme {
namespace {

double weight(const std::vector<TreeEdge>& edges, const std::vector<int>& tree, double penalty) {
  double w = 0;
  for (int i : tree) w += edges[i].cost + penalty * edges[i].complexity;
  return w;
}

bool spans(int n, const std::vector<TreeEdge>& edges, const std::vector<int>& tree) {
  std::vector<int> comp(n);
  std::iota(comp.begin(), comp.end(), 0);
  for (int i : tree) {
    const int from = comp[edges[i].a], to = comp[edges[i].b];
    if (from == to) return false;  // a cycle
    for (int& c : comp) {
      if (c == from) c = to;
    }
  }
  return std::all_of(comp.begin(), comp.end(), [&](int c) { return c == comp[0]; });
}

// The least weight over every subset of n - 1 edges that spans; inf if none.
double brute_force(int n, const std::vector<TreeEdge>& edges, double penalty) {
  const int m = static_cast<int>(edges.size());
  double best = std::numeric_limits<double>::infinity();
  for (unsigned mask = 0; mask < (1u << m); ++mask) {
    if (__builtin_popcount(mask) != n - 1) continue;
    std::vector<int> tree;
    for (int i = 0; i < m; ++i) {
      if (mask & (1u << i)) tree.push_back(i);
    }
    if (spans(n, edges, tree)) best = std::min(best, weight(edges, tree, penalty));
  }
  return best;
}

std::vector<TreeEdge> random_graph(Rng& rng, int n, int m) {
  std::vector<TreeEdge> edges;
  while (static_cast<int>(edges.size()) < m) {
    const int a = static_cast<int>(rng.uniform(0, n)), b = static_cast<int>(rng.uniform(0, n));
    if (a == b) continue;
    edges.push_back({a, b, static_cast<int>(rng.uniform(0, 3)), rng.uniform(0.0, 2.0)});
  }
  return edges;
}

TEST(SpanningTree, KruskalMatchesBruteForceOnRandomGraphs) {
  Rng rng(3);
  int connected = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 5;
    const auto edges = random_graph(rng, n, 4 + trial % 9);
    const double penalty = rng.uniform(0.0, 3.0);
    const double best = brute_force(n, edges, penalty);
    const auto tree = minimum_spanning_tree(n, edges, penalty);
    ASSERT_EQ(tree.has_value(), std::isfinite(best)) << "trial " << trial;
    if (!tree) continue;
    ++connected;
    EXPECT_TRUE(spans(n, edges, *tree));
    EXPECT_NEAR(weight(edges, *tree, penalty), best, 1e-12) << "trial " << trial;
  }
  EXPECT_GT(connected, 150);
}

TEST(SpanningTree, LayeredSearchIsOptimalWhenThePenaltyExceedsTheCostSpread) {
  Rng rng(5);
  int higher_layers = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 5;
    const auto edges = random_graph(rng, n, 4 + trial % 9);
    const double penalty = 2.0 + rng.uniform(0.0, 1.0);  // costs lie in [0, 2)
    const auto global = minimum_spanning_tree(n, edges, penalty);
    const auto layered = layered_spanning_tree(n, edges, penalty);
    ASSERT_EQ(global.has_value(), layered.has_value());
    if (!global) continue;
    EXPECT_NEAR(weight(edges, layered->edges, penalty), weight(edges, *global, penalty), 1e-12);
    int top = 0;
    for (int i : layered->edges) top = std::max(top, edges[i].complexity);
    EXPECT_EQ(layered->layer, top);
    // No lower layer spans on its own.
    for (int layer = 0; layer < layered->layer; ++layer) {
      std::vector<TreeEdge> low;
      for (const TreeEdge& e : edges) {
        if (e.complexity <= layer) low.push_back(e);
      }
      EXPECT_FALSE(minimum_spanning_tree(n, low, penalty).has_value());
    }
    higher_layers += layered->layer > 0;
  }
  EXPECT_GT(higher_layers, 50);
}

TEST(SpanningTree, LayeredSearchCanMissTheOptimumWithASmallPenalty) {
  // Parts 0-1-2: a layer-0 tree exists but costs 1.9 + 1.9; with penalty 0.1
  // the complexity-1 edges (cost 0.1 each) are better overall.
  const std::vector<TreeEdge> edges{{0, 1, 0, 1.9}, {1, 2, 0, 1.9}, {0, 1, 1, 0.1}, {1, 2, 1, 0.1}};
  const auto global = minimum_spanning_tree(3, edges, 0.1);
  const auto layered = layered_spanning_tree(3, edges, 0.1);
  ASSERT_TRUE(global && layered);
  EXPECT_EQ(layered->layer, 0);
  EXPECT_LT(weight(edges, *global, 0.1), weight(edges, layered->edges, 0.1));
}

TEST(SpanningTree, FindsTheKinematicChainOfAHandBuiltBodyGraph) {
  // Four markers on a chain base-1-2-3 driven by actions 0, 1, 2. Valid
  // models: the true links (complexity 1), skip links that need more
  // actions, and the true links again on a spurious extra action.
  const std::vector<TreeEdge> edges{
      {0, 1, 1, 0.3}, {1, 2, 1, 0.4}, {2, 3, 1, 0.2},   // the chain
      {0, 2, 2, 0.5}, {1, 3, 2, 0.5}, {0, 3, 3, 0.9},   // skip links: more actions
      {0, 1, 2, 0.1}, {1, 2, 2, 0.2},                   // the chain's links on a spurious extra action
  };
  const auto tree = layered_spanning_tree(4, edges, 2.5);
  ASSERT_TRUE(tree);
  std::vector<int> got = tree->edges;
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(tree->layer, 1);
}

TEST(SpanningTree, DisconnectedAndTrivialGraphs) {
  EXPECT_FALSE(minimum_spanning_tree(3, {{0, 1, 0, 0.1}}, 1.0));
  EXPECT_FALSE(layered_spanning_tree(3, {{0, 1, 0, 0.1}, {0, 1, 1, 0.1}}, 1.0));
  const auto single = minimum_spanning_tree(1, {}, 1.0);
  ASSERT_TRUE(single);
  EXPECT_TRUE(single->empty());
}

TEST(SpanningTree, RejectsBadEdgesByName) {
  const auto message = [](const std::vector<TreeEdge>& edges, double penalty) {
    try {
      minimum_spanning_tree(3, edges, penalty);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{0, 1, 0, 0.1}, {0, 3, 0, 0.1}}, 1).find("edges[1]"), std::string::npos);
  EXPECT_NE(message({{2, 2, 0, 0.1}}, 1).find("itself"), std::string::npos);
  EXPECT_NE(message({{0, 1, -1, 0.1}}, 1).find("complexity"), std::string::npos);
  EXPECT_NE(message({{0, 1, 0, std::nan("")}}, 1).find("cost"), std::string::npos);
  EXPECT_NE(message({{0, 1, 0, 0.1}}, -1).find("penalty"), std::string::npos);
  EXPECT_THROW(minimum_spanning_tree(0, {}, 1), std::invalid_argument);
}

}  // namespace
}  // namespace myoctl::bodyscheme
