#pragma once
// The Pareto front of a set of (cost, error) points: the configurations that no other one beats
// on both at once.

#include <cstddef>
#include <vector>

namespace slosh::bench {

/// One configuration on a speed-against-accuracy chart.
struct CostError {
  double cost = 0.0;   // s of wall time (any positive cost)
  double error = 0.0;  // any non-negative error figure
};

/// Indices of the non-dominated points, sorted by increasing cost (and so decreasing error).
/// A point is dominated when another has cost <= and error <= with at least one strictly less;
/// of exact duplicates the first is kept. Points with a non-finite cost or error are ignored.
std::vector<std::size_t> pareto_front(const std::vector<CostError>& points);

}  // namespace slosh::bench
