#pragma once
// Summary statistics of a list of errors, as numpy computes them in TUM's tools.

#include <cstddef>
#include <vector>

namespace headway::eval {

struct ErrorStats {
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;  // population standard deviation (numpy.std)
  double min = 0.0;
  double max = 0.0;
  std::size_t count = 0;
};

// Statistics of `values`; all zero when empty.
ErrorStats ComputeStats(std::vector<double> values);

}  // namespace headway::eval
