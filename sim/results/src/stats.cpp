#include "coop/trial/stats.hpp"

#include "coop/observer/metrics.hpp"

namespace coop::trial {

Stat stat_of(const std::vector<double>& values) {
  const observer::MeanSd m = observer::mean_sd(values);
  Stat s;
  s.n = static_cast<int>(m.n);
  if (s.n == 0) return s;
  s.mean = m.mean;
  if (s.n >= 2) s.sd = m.sd;  // one trial has no spread: shown as "–", not 0
  return s;
}

}  // namespace coop::trial
