// The validator's verdict against the JTS/GEOS isValid suites in ../shared/data/validity.
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/wkt.h"
#include "repair/validate/footprint.h"
#include "repair/validate/partition.h"
#include "tests/support/test_support.h"

namespace citymorph::validate {
namespace {

// OGC validity of a polygon or multipolygon by our rules: every polygon valid but for rings that touch at a point
// (205, ours alone: OGC allows it, a solid does not); elements of a multipolygon may touch at points but not overlap
// or share a segment.
bool our_verdict(const std::vector<Footprint>& polygons) {
  for (const Footprint& f : polygons) {
    std::vector<Problem> problems = validate_footprint(f);
    std::erase_if(problems, [](const Problem& p) { return p.code == Code::polygon_rings_touch; });
    if (!is_valid(problems)) return false;
  }
  std::vector<Footprint> clean = polygons;
  for (Footprint& f : clean) remove_repeated_vertices(f);
  for (std::size_t i = 0; i < clean.size(); ++i)
    for (std::size_t j = i + 1; j < clean.size(); ++j) {
      const PairContact c = pair_contact(clean[i], clean[j], 0.0);
      if (c.overlap || c.shared_length > 0) return false;
    }
  return true;
}

TEST(ValidatorSuite, AgreesWithJtsAndGeosOnPolygons) {
  CITYMORPH_NEEDS_DATA({"validity/isvalid_cases.jsonl"});
  std::ifstream in(test::shared_data("validity/isvalid_cases.jsonl"));
  ASSERT_TRUE(in);
  int total = 0, agree = 0, unparsed = 0;
  std::string line;
  while (std::getline(in, line)) {
    const auto row = nlohmann::json::parse(line);
    const std::string type = row["type"];
    if (type != "POLYGON" && type != "MULTIPOLYGON") continue;
    std::vector<Footprint> polygons;
    try {
      polygons = io::polygons_from_wkt(row["wkt"]);
    } catch (const std::exception&) {
      ++unparsed;  // OGR refuses the text (e.g. unclosed rings): counted, not judged
      continue;
    }
    ++total;
    const bool expected = row["expected_valid"];
    const bool ours = our_verdict(polygons);
    if (ours == expected) {
      ++agree;
    } else {
      std::printf("disagree: %s #%d %s (expected %s): %s\n", std::string(row["file"]).c_str(),
                  row["case"].get<int>(), std::string(row["desc"]).c_str(), expected ? "valid" : "invalid",
                  std::string(row["wkt"]).substr(0, 160).c_str());
    }
  }
  std::printf("validator agrees with JTS/GEOS on %d of %d polygon cases (%d not parsed by OGR)\n", agree, total,
              unparsed);
  EXPECT_GT(total, 350);
  EXPECT_EQ(agree, total);
}

}  // namespace
}  // namespace citymorph::validate
