#include "repair/validate/check_stage.h"
#include "tests/support/geometry.h"

#include <gtest/gtest.h>

namespace citymorph::validate {
namespace {

using test::ring;

std::vector<Code> codes(const Footprint& f) {
  std::vector<Code> out;
  for (const Problem& p : validate_footprint(f)) out.push_back(p.code);
  return out;
}

TEST(CheckFootprint, ValidSquareAndCourtyard) {
  Footprint sq(ring({{0, 0}, {10, 0}, {10, 10}, {0, 10}}));
  EXPECT_TRUE(codes(sq).empty());
  sq.add_hole(ring({{2, 2}, {2, 8}, {8, 8}, {8, 2}}));
  EXPECT_TRUE(codes(sq).empty());
}

TEST(CheckFootprint, RingLevelCodes) {
  EXPECT_EQ(codes(Footprint(ring({{0, 0}, {10, 0}}))), std::vector<Code>{Code::ring_too_few_points});
  EXPECT_EQ(codes(Footprint(ring({{0, 0}, {5, 0}, {10, 0}}))), std::vector<Code>{Code::ring_zero_area});
  const auto bowtie = validate_footprint(Footprint(ring({{0, 0}, {10, 10}, {10, 0}, {0, 10}})));
  ASSERT_EQ(bowtie.size(), 1u);
  EXPECT_EQ(bowtie[0].code, Code::ring_self_intersection);
  ASSERT_TRUE(bowtie[0].location);
  EXPECT_EQ(*bowtie[0].location, Point(5, 5));
  // Touching itself at a vertex is not simple either.
  EXPECT_EQ(codes(Footprint(ring({{0, 0}, {10, 0}, {5, 5}, {10, 10}, {0, 10}, {5, 5}}))),
            std::vector<Code>{Code::ring_self_intersection});
}

TEST(CheckFootprint, PolygonChecksRunOnlyOnValidRings) {
  Footprint f(ring({{0, 0}, {10, 0}, {10, 10}, {0, 10}}));
  f.add_hole(ring({{20, 20}, {20, 25}, {25, 25}, {25, 20}}));
  EXPECT_EQ(codes(f), std::vector<Code>{Code::polygon_hole_outside});
  Footprint g(ring({{0, 0}, {10, 10}, {10, 0}, {0, 10}}));
  g.add_hole(ring({{20, 20}, {20, 25}, {25, 25}, {25, 20}}));
  EXPECT_EQ(codes(g), std::vector<Code>{Code::ring_self_intersection});  // bottom-up: stops at the ring
}

TEST(CheckFootprint, SpikeAndRepeatedVertices) {
  const auto spike = validate_footprint(Footprint(ring({{0, 0}, {10, 0}, {10, 10}, {10, 14}, {10, 10}, {0, 10}})));
  ASSERT_EQ(spike.size(), 1u);
  EXPECT_EQ(spike[0].code, Code::ring_spike);
  EXPECT_EQ(*spike[0].location, Point(10, 14));
  EXPECT_DOUBLE_EQ(*spike[0].measured, 4.0);
  const auto repeated = validate_footprint(Footprint(ring({{0, 0}, {10, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 0}})));
  ASSERT_EQ(repeated.size(), 1u);
  EXPECT_EQ(repeated[0].code, Code::ring_repeated_vertex);
  EXPECT_TRUE(is_valid(repeated));
}

TEST(CheckFootprint, HoleRules) {
  const Ring shell = ring({{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  auto with = [&](std::vector<Ring> holes) {
    Footprint f(shell);
    for (Ring& h : holes) f.add_hole(h);
    return codes(f);
  };
  // A hole touching the shell at one point is valid for OGC, but not for a solid (205); at two points it cuts the
  // interior apart.
  EXPECT_EQ(with({ring({{0, 5}, {5, 8}, {5, 2}})}), std::vector<Code>{Code::polygon_rings_touch});
  EXPECT_EQ(with({ring({{0, 5}, {5, 10}, {5, 2}})}), std::vector<Code>{Code::polygon_disconnected_interior});
  // Crossing the shell, sharing its edge, nesting, overlapping holes.
  EXPECT_EQ(with({ring({{5, 5}, {15, 5}, {15, 6}, {5, 6}})}), std::vector<Code>{Code::polygon_rings_cross});
  EXPECT_EQ(with({ring({{0, 0}, {5, 0}, {5, 5}})}), std::vector<Code>{Code::polygon_rings_cross});
  EXPECT_EQ(with({ring({{1, 1}, {1, 9}, {9, 9}, {9, 1}}), ring({{3, 3}, {3, 4}, {4, 4}})}),
            std::vector<Code>{Code::polygon_nested_holes});
  EXPECT_EQ(with({ring({{1, 1}, {1, 3}, {3, 3}, {3, 1}}), ring({{2, 2}, {2, 4}, {4, 4}, {4, 2}})}),
            std::vector<Code>{Code::polygon_rings_cross});
  // Two holes touching each other once are 205 too; touching in two points cut out a piece.
  EXPECT_EQ(with({ring({{1, 1}, {1, 3}, {3, 3}}), ring({{3, 3}, {5, 3}, {5, 5}})}),
            std::vector<Code>{Code::polygon_rings_touch});
  EXPECT_EQ(with({ring({{1, 1}, {3, 1}, {3, 3}, {1, 3}}), ring({{3, 1}, {5, 2}, {3, 3}, {4, 2}})}),
            std::vector<Code>{Code::polygon_disconnected_interior});
}

TEST(CheckFootprints, RemovesRepeatedVerticesAndReportsInvalidWithoutDropping) {
  CityModel m;
  Report r;
  Building ok;
  ok.id = 1;
  ok.sources = {{"s:0", 0}};
  ok.footprint = Footprint(ring({{0, 0}, {10, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 0}}));
  Building bad = ok;
  bad.id = 2;
  bad.sources = {{"s:1", 0}};
  bad.footprint = Footprint(ring({{0, 0}, {10, 10}, {10, 0}, {0, 10}}));
  m.buildings = {ok, bad};
  check_footprints(m, r);
  ASSERT_EQ(m.buildings.size(), 2u);
  EXPECT_EQ(m.buildings[0].footprint.outer_boundary().size(), 4u);
  ASSERT_EQ(r.findings.size(), 2u);
  EXPECT_EQ(r.findings[0].code, Code::ring_repeated_vertex);
  EXPECT_EQ(*r.findings[0].measured, 2.0);
  EXPECT_EQ(r.findings[1].code, Code::ring_self_intersection);
  EXPECT_EQ(r.findings[1].sources, std::vector<std::string>{"s:1"});
}

}  // namespace
}  // namespace citymorph::validate
