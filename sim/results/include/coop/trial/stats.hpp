// Summary statistics of one metric over trials.
#pragma once

#include <vector>

#include "coop/trial/summary.hpp"

namespace coop::trial {

/// Mean and sample SD of the finite values (NaN entries, i.e. metrics not available, are skipped).
Stat stat_of(const std::vector<double>& values);

}  // namespace coop::trial
