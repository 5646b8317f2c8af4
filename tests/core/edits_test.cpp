#include "core/edits.h"

#include <gtest/gtest.h>

namespace citymorph {
namespace {

TEST(Edits, EveryOperationHasANameThatReadsBack) {
  for (EditOp op : kEditOps) {
    const std::optional<EditOp> back = edit_op_named(edit_op_name(op));
    ASSERT_TRUE(back.has_value()) << edit_op_name(op);
    EXPECT_EQ(*back, op);
  }
  EXPECT_FALSE(edit_op_named("erase").has_value());
  EXPECT_EQ(edit_source_count(EditOp::merge), 2u);
  EXPECT_EQ(edit_source_count(EditOp::param), 0u);
  EXPECT_EQ(edit_source_count(EditOp::move_vertex), 1u);
}

Edit param(std::string name, std::string value) {
  Edit e{EditOp::param};
  e.name = std::move(name);
  e.value = std::move(value);
  return e;
}

TEST(Edits, ParameterAndRegionEditsSetTheParametersInOrder) {
  Params p;
  const Edit gap = param("cluster-gap", "3"), again = param("cluster-gap", "4.5");
  Edit region{EditOp::region};
  region.x = 583000.5;
  region.y = 4507000.25;
  region.radius = 150;
  Edit domain{EditOp::domain};
  domain.x = 582000;
  domain.y = 4506000;
  domain.x1 = 584000.5;
  domain.y1 = 4508000;
  apply_edit_params(p, {gap, region, again, domain});
  EXPECT_EQ(p.domain, "582000,4506000,584000.5,4508000");
  EXPECT_EQ(p.cluster_gap, 4.5);  // the later edit wins
  EXPECT_EQ(p.region_center, "583000.5,4507000.25");
  ASSERT_TRUE(p.region_radius.has_value());
  EXPECT_EQ(*p.region_radius, 150);
}

TEST(Edits, ABadParameterEditIsRefusedNamingTheEdit) {
  Params p;
  const Edit unknown = param("no-such-flag", "1"), negative = param("min-area", "-5"),
             edits_file = param("edits", "other.json"), ok = param("min-area", "20");
  try {
    apply_edit_params(p, {ok, unknown});
    FAIL() << "an unknown parameter was taken";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("edit 2 (param no-such-flag = 1)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(apply_edit_params(p, {negative}), ParamError);
  EXPECT_THROW(apply_edit_params(p, {edits_file}), ParamError);
}

TEST(Edits, DescribeNamesTheOperationItsSourcesAndValues) {
  Edit h{EditOp::set_height, {"osm:12"}};
  h.height = 24.5;
  EXPECT_EQ(describe(h), "height osm:12 = 24.5 m");
  Edit m{EditOp::merge, {"osm:1", "osm:2"}};
  EXPECT_EQ(describe(m), "merge osm:1 osm:2");
  Edit v{EditOp::delete_vertex, {"osm:3"}};
  v.vertex = 4;
  EXPECT_EQ(describe(v), "delete-vertex osm:3 part 0 ring 0 vertex 4");
}

}  // namespace
}  // namespace citymorph
