#include "coop/trial/stats.hpp"

#include <cmath>

namespace coop::trial {

Stat stat_of(const std::vector<double>& values) {
  std::vector<double> finite;
  for (double v : values)
    if (std::isfinite(v)) finite.push_back(v);
  Stat s;
  s.n = static_cast<int>(finite.size());
  if (s.n == 0) return s;
  double sum = 0.0;
  for (double v : finite) sum += v;
  s.mean = sum / s.n;
  if (s.n < 2) return s;
  double ss = 0.0;
  for (double v : finite) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / (s.n - 1));
  return s;
}

}  // namespace coop::trial
