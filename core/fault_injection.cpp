#include "core/fault_injection.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <stdexcept>
#include <string>

namespace citymorph::fault_injection {
namespace {

constexpr int kOff = 0;  // building ids start at 1
std::array<std::atomic<int>, 3> armed{};  // per site: the building id, or kOff

std::atomic<int>& slot(Site site) { return armed[static_cast<std::size_t>(site)]; }

}  // namespace

void arm_for_tests(Site site, int building_id) { slot(site) = building_id; }

void disarm_for_tests() {
  for (std::atomic<int>& a : armed) a = kOff;
}

void check(Site site, std::span<const int> building_ids) {
  const int id = slot(site).load(std::memory_order_relaxed);
  if (id == kOff || std::find(building_ids.begin(), building_ids.end(), id) == building_ids.end()) return;
  throw std::runtime_error("injected fault (building " + std::to_string(id) + ")");
}

}  // namespace citymorph::fault_injection
