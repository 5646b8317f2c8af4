#include "raster/merge.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

namespace citymorph::raster {
namespace {

std::vector<MergeItem> items_of_heights(const std::vector<double>& heights) {
  std::vector<MergeItem> items;
  for (std::size_t i = 0; i < heights.size(); ++i) items.push_back({static_cast<int>(i) + 1, 100, heights[i]});
  return items;
}

std::vector<std::vector<int>> members_of(const std::vector<MergeGroup>& groups) {
  std::vector<std::vector<int>> out;
  for (const MergeGroup& g : groups) out.push_back(g.members);
  return out;
}

TEST(MergeByHeight, SmallestDifferenceFirstAndNoGroupSpanningMoreThanTheTolerance) {
  // A row 10 - 15 - 21 m: 10 and 15 differ least and merge; 21 would make the group span 11 m.
  const auto groups = merge_by_height(items_of_heights({10, 15, 21}), {{1, 2, 10}, {2, 3, 10}}, 10);
  EXPECT_EQ(members_of(groups), (std::vector<std::vector<int>>{{0, 1}, {2}}));
  EXPECT_DOUBLE_EQ(groups[0].height, 12.5);
}

TEST(MergeByHeight, BuildingsKeptApartNeverEndInOneGroup) {
  // 10 - 11 - 12 m in a row: all three merge; kept apart, 10 and 12 cannot share a group, and 11 joins 10 (the
  // smaller difference, then the smaller id).
  const std::vector<Contact> row{{1, 2, 10}, {2, 3, 10}};
  EXPECT_EQ(members_of(merge_by_height(items_of_heights({10, 11, 12}), row, 10)),
            (std::vector<std::vector<int>>{{0, 1, 2}}));
  EXPECT_EQ(members_of(merge_by_height(items_of_heights({10, 11, 12}), row, 10, MergeLimit::span, {{2, 0}})),
            (std::vector<std::vector<int>>{{0, 1}, {2}}));
  EXPECT_EQ(members_of(merge_by_height(items_of_heights({10, 11, 12}), row, 10, MergeLimit::span, {{0, 1}, {1, 2}})),
            (std::vector<std::vector<int>>{{0}, {1}, {2}}));
}

TEST(MergeByHeight, TheChangeLimitLetsAGroupSpanMoreThanTheToleranceButMovesNoHeightFurther) {
  // The same row: 10 and 15 merge (12.5 m), then 21 joins, as no height moves by more than 10 m (15.33 m: 10 m
  // up 5.33, 21 m down 5.67), though the group spans 11 m.
  const auto together = merge_by_height(items_of_heights({10, 15, 21}), {{1, 2, 10}, {2, 3, 10}}, 10,
                                        MergeLimit::change);
  EXPECT_EQ(members_of(together), (std::vector<std::vector<int>>{{0, 1, 2}}));
  EXPECT_DOUBLE_EQ(together[0].height, 46.0 / 3);
  // A chain that drifts: a small 5 m shed beside a 12 m house beside a 20 m tower (areas 20, 100, 400 m2). The shed
  // and the house differ least and merge (10.8 m); the tower is within 10 m of that, but would take the group to
  // 17.9 m, 12.9 m above the shed, so it stays apart.
  std::vector<MergeItem> row = items_of_heights({5, 12, 20});
  row[0].area = 20, row[2].area = 400;
  const auto apart = merge_by_height(row, {{1, 2, 4}, {2, 3, 10}}, 10, MergeLimit::change);
  EXPECT_EQ(members_of(apart), (std::vector<std::vector<int>>{{0, 1}, {2}}));
}

// Random contact graphs: every building in exactly one group, every group one piece within the limit (span: its
// heights differ by at most the tolerance; change: each lies within the tolerance of the group's height) with its
// area-weighted height, and no two touching groups left that could merge.
void expect_random_contacts_end_in_connected_groups_within(MergeLimit limit) {
  std::mt19937 random(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + static_cast<int>(random() % 40);
    std::vector<double> heights;
    for (int i = 0; i < n; ++i) heights.push_back(5 + static_cast<double>(random() % 400) / 10);
    std::vector<Contact> contacts;
    std::set<std::pair<int, int>> seen;
    for (int k = 0; k < 2 * n; ++k) {
      int a = 1 + static_cast<int>(random() % n), b = 1 + static_cast<int>(random() % n);
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      if (seen.insert({a, b}).second) contacts.push_back({a, b, 1 + static_cast<int>(random() % 30)});
    }
    const double tolerance = 10;
    auto items = items_of_heights(heights);
    for (MergeItem& item : items) item.area = 20 + static_cast<double>(random() % 500);
    const auto groups = merge_by_height(items, contacts, tolerance, limit);

    std::vector<int> group_of(n, -1);
    for (std::size_t g = 0; g < groups.size(); ++g)
      for (int i : groups[g].members) {
        ASSERT_EQ(group_of[i], -1) << "trial " << trial;
        group_of[i] = static_cast<int>(g);
      }
    ASSERT_EQ(std::count(group_of.begin(), group_of.end(), -1), 0) << "trial " << trial;
    std::vector<std::vector<std::pair<int, int>>> walls(n);
    for (const Contact& c : contacts) {
      walls[c.a - 1].emplace_back(c.b - 1, c.length);
      walls[c.b - 1].emplace_back(c.a - 1, c.length);
    }
    auto connected = [&](const std::vector<int>& members) {
      std::set<int> reached = {members.front()};
      std::vector<int> stack = {members.front()};
      while (!stack.empty()) {
        const int i = stack.back();
        stack.pop_back();
        for (const auto& [j, length] : walls[i])
          if (group_of[j] == group_of[i] && reached.insert(j).second) stack.push_back(j);
      }
      return reached.size() == members.size();
    };
    // Whether a group of these heights, at this area-weighted height, is within the limit.
    auto within = [&](double lo, double hi, double height) {
      return limit == MergeLimit::span ? hi - lo <= tolerance : hi - height <= tolerance && height - lo <= tolerance;
    };
    for (const MergeGroup& g : groups) {
      const auto [lo, hi] = std::minmax_element(g.members.begin(), g.members.end(),
                                                [&](int a, int b) { return heights[a] < heights[b]; });
      EXPECT_TRUE(within(heights[*lo], heights[*hi], g.height)) << "trial " << trial;
      EXPECT_TRUE(connected(g.members)) << "trial " << trial;
    }
    // No two touching groups left that could merge.
    for (const Contact& c : contacts) {
      const int ga = group_of[c.a - 1], gb = group_of[c.b - 1];
      if (ga == gb) continue;
      double lo = 1e9, hi = -1e9, area = 0, area_height = 0;
      for (int g : {ga, gb})
        for (int j : groups[g].members) {
          lo = std::min(lo, heights[j]), hi = std::max(hi, heights[j]);
          area += items[j].area, area_height += items[j].area * heights[j];
        }
      const double diff = std::abs(groups[ga].height - groups[gb].height);
      EXPECT_TRUE(!within(lo, hi, area_height / area) || diff > tolerance)
          << "trial " << trial << ": groups " << ga << ", " << gb;
    }
    // Heights area-weighted.
    for (const MergeGroup& g : groups) {
      double area = 0, area_height = 0;
      for (int j : g.members) area += items[j].area, area_height += items[j].area * heights[j];
      EXPECT_NEAR(g.height, area_height / area, 1e-9) << "trial " << trial;
    }
  }
}

TEST(MergeByHeight, RandomContactsEndInConnectedGroupsWithinTheSpanLimit) {
  expect_random_contacts_end_in_connected_groups_within(MergeLimit::span);
}

TEST(MergeByHeight, RandomContactsEndInConnectedGroupsWithinTheChangeLimit) {
  expect_random_contacts_end_in_connected_groups_within(MergeLimit::change);
}

}  // namespace
}  // namespace citymorph::raster
