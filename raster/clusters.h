// Clusters of reach: buildings whose boxes come within `reach` of each other, transitively. Each cluster is
// rasterized on its own, so memory follows the built area and not the extent of the map.
#pragma once

#include <cstddef>
#include <vector>

#include "core/city_model.h"

namespace citymorph::raster {

// Indices into `buildings`, each cluster sorted, clusters ordered by their first index.
std::vector<std::vector<std::size_t>> reach_clusters(const std::vector<Building>& buildings, double reach);

}  // namespace citymorph::raster
