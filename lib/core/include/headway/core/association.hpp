#pragma once
// Timestamp association as TUM's associate.py does it.

#include <utility>
#include <vector>

namespace headway::core {

// All pairs with |t_a - (t_b + offset)| < max_difference (seconds), taken smallest difference
// first (ties by t_a, then t_b), each stamp used at most once; returned as index pairs (into a,
// into b) in increasing order of a's stamps.
std::vector<std::pair<std::size_t, std::size_t>> AssociateStamps(const std::vector<double>& a,
                                                                 const std::vector<double>& b,
                                                                 double offset,
                                                                 double max_difference);

}  // namespace headway::core
