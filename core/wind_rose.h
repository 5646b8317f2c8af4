// A wind-rose study: several wind directions over one mesh. The domain is round (a many-sided prism) or a polygon
// (one flat face per sector) around the buildings, its lateral boundary split into sectors; each direction makes the
// upwind sectors inlets and the others outlets.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/kernel.h"
#include "core/params.h"

namespace citymorph {

// --wind-directions: "A,B,C" or "START:STOP:STEP" (STOP excluded; a step that does not divide the range ends at the
// last direction below STOP). Degrees clockwise from north, where the wind comes from, each in [0, 360). Throws
// ParamError for an empty or malformed list, a repeated direction (also 0 and 360) or a step that is not positive.
std::vector<double> parse_wind_directions(const std::string& text);

// The form of --wind-directions for the parameter table: nullopt when parse_wind_directions takes it.
std::optional<std::string> check_wind_directions(std::string_view text);

// The fewest sectors a round or polygonal domain may have: with 8, each spans 45 degrees, so a sector that is an
// inlet faces the flow within 90 + 22.5 degrees.
inline constexpr int kMinSectors = 8;

// Sector k (0-based, of n) is centred on the bearing 360 k / n degrees clockwise from north: its outward normal in
// the local frame (east, north).
Point sector_normal(int k, int n);

// Sector k's patch name: sector_00, sector_01, ...
std::string sector_name(int k);

// The sector of side `side` of a round or polygonal domain's lateral boundary (`sectors` x `facets` sides): the side
// from corner `side` to the next of Rose::corners, which run counter-clockwise while sectors are numbered clockwise.
int side_sector(std::size_t side, int sectors, int facets);

// Whether sector k is an inlet for wind from `direction` (degrees, where it comes from): the flow enters through it,
// its outward normal against the flow (n . u < 0). A sector along the flow (n . u = 0) and the downwind ones are
// outlets; the outlets' inletOutlet conditions let no flow back in.
bool sector_is_inlet(int k, int n, double direction);

// The radius of the round domain, or the apothem of the polygon (its inscribed circle): the farthest footprint
// corner from the centre plus the larger of the inlet and outlet distances, so that in every direction the inlet
// is at least that far upwind of every building and the outlet that far downwind.
double rose_radius(double farthest_corner, double inlet, double outlet);

}  // namespace citymorph
