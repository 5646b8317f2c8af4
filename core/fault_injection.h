// Tests only: makes one part of the work fail on purpose, to prove that a failing part falls back and the rest of
// the run goes on (issue 15). Not reachable from the command line or a config file; off unless a test arms it.
#pragma once

#include <span>

namespace citymorph::fault_injection {

// The parts of the work that fall back on their own when they fail.
enum class Site {
  simplify_cluster,  // raster: one cluster
  repair_group,      // repair: one group of touching buildings
  solid,             // solids: one building's solid
};

// From now on, `check(site, ids)` throws whenever `ids` holds `building_id`.
void arm_for_tests(Site site, int building_id);
void disarm_for_tests();

// Throws std::runtime_error ("injected fault") when the site is armed for one of these buildings; otherwise nothing.
void check(Site site, std::span<const int> building_ids);

}  // namespace citymorph::fault_injection
