#include "coop/observer/board.hpp"

#include <utility>

namespace coop::observer {

void ObserverBoard::publish(const ObserverPoints& points) {
  ObserverPoints copy = points;  // allocate outside the lock
  std::lock_guard<std::mutex> lock(mutex_);
  if (copy.seq == 0) copy.seq = points_.seq + 1;
  points_ = std::move(copy);
  ++publications_;
}

ObserverPoints ObserverBoard::latest() {
  std::lock_guard<std::mutex> lock(mutex_);
  return points_;
}

std::uint32_t ObserverBoard::seq() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return points_.seq;
}

std::uint64_t ObserverBoard::publications() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return publications_;
}

}  // namespace coop::observer
