// OpenStreetMap tags as GDAL's OSM driver gives them: the `other_tags` field holds every tag the layer has no
// column for, as an hstore string ("height"=>"12","building:levels"=>"4"). Heights and levels in OSM are text
// with optional units; they are parsed strictly (anything but a number and a known unit is not a height).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace citymorph::io {

// The tags of an hstore string; nullopt when it is not one (unbalanced quotes, missing =>).
std::optional<std::map<std::string, std::string>> parse_hstore(std::string_view text);

// A length tag in metres: "12", "12 m", "12.5m", "12,5" (decimal comma), "40 ft", "40'", "12'6\"" (feet and
// inches), "12 metres". Nullopt for anything else, and for values that are not finite and positive.
std::optional<double> parse_osm_length(std::string_view text);

// A level count: "4", "4.5", "4,5". Nullopt for anything else, and for values that are not finite and >= 0.
std::optional<double> parse_osm_levels(std::string_view text);

}  // namespace citymorph::io
