#include "io/edits_json.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "core/errors.h"
#include "tests/support/files.h"

namespace citymorph::io {
namespace {

std::vector<Edit> one_of_each() {
  std::vector<Edit> edits;
  for (EditOp op : kEditOps) {
    Edit e{op};
    if (edit_source_count(op) == 1) e.sources = {"osm:" + std::to_string(edits.size())};
    if (edit_source_count(op) == 2) e.sources = {"osm:1", "osm:2"};
    e.height = 0.1 + 1.0 / 3;  // a double that only the shortest exact form gives back
    e.part = 1;
    e.ring = 2;
    e.vertex = 3;
    e.x = 583012.123456789;
    e.y = 4507000.000000001;
    e.x1 = e.x + 100;
    e.y1 = e.y + 50;
    e.radius = 150.5;
    e.name = "wind-direction";
    e.value = "225";
    edits.push_back(e);
  }
  return edits;
}

// What the file keeps of an edit: the fields of its operation.
void expect_same(const Edit& a, const Edit& b) {
  EXPECT_EQ(a.op, b.op);
  EXPECT_EQ(a.sources, b.sources);
  EXPECT_EQ(edit_json(a), edit_json(b));
}

TEST(EditsJson, EveryOperationRoundTripsExactly) {
  const std::vector<Edit> edits = one_of_each();
  const std::vector<Edit> back = parse_edits(edits_json(edits), "test");
  ASSERT_EQ(back.size(), edits.size());
  for (std::size_t i = 0; i < edits.size(); ++i) expect_same(edits[i], back[i]);
  auto of = [&](EditOp op) { return *std::find_if(back.begin(), back.end(), [&](const Edit& e) { return e.op == op; }); };
  EXPECT_EQ(of(EditOp::set_height).height, 0.1 + 1.0 / 3);
  EXPECT_EQ(of(EditOp::move_vertex).x, 583012.123456789);
  EXPECT_EQ(of(EditOp::domain).y1, 4507000.000000001 + 50);
  EXPECT_EQ(edits_json(back), edits_json(edits));
}

TEST(EditsJson, TheFileIsWrittenWholeAndReadBack) {
  const auto dir = std::filesystem::temp_directory_path() / "citymorph_edits_json_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "edits.json").string();
  write_edits(one_of_each(), path);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  EXPECT_EQ(read_edits(path).size(), one_of_each().size());
  EXPECT_NE(test::read_file(path).find("\"citymorph_edits\": 1"), std::string::npos);
  std::filesystem::remove_all(dir);
}

std::string error_of(const std::string& text) {
  try {
    parse_edits(text, "edits.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(EditsJson, ABadFileIsRefusedNamingTheFileTheEditAndTheReason) {
  EXPECT_NE(error_of("{\"citymorph_edits\": 1, \"edits\": [").find("edits.json: not valid JSON"), std::string::npos);
  EXPECT_NE(error_of("{\"edits\": []}").find("not an edits file"), std::string::npos);
  EXPECT_NE(error_of("{\"citymorph_edits\": 2, \"edits\": []}").find("edits version 2"), std::string::npos);
  EXPECT_NE(error_of("{\"citymorph_edits\": 1}").find("no \"edits\" list"), std::string::npos);
  const std::string head = "{\"citymorph_edits\": 1, \"edits\": [{\"op\": \"delete\", \"source\": \"a:1\"}, ";
  EXPECT_NE(error_of(head + "{\"op\": \"erase\"}]}").find("edit 2: unknown op \"erase\""), std::string::npos);
  EXPECT_NE(error_of(head + "{\"op\": \"height\", \"source\": \"a:1\"}]}").find("edit 2: needs the number \"height\""),
            std::string::npos);
  EXPECT_NE(error_of(head + "{\"op\": \"delete\"}]}").find("edit 2: needs the text \"source\""), std::string::npos);
  EXPECT_NE(error_of(head + "{\"op\": \"merge\", \"sources\": [\"a:1\"]}]}").find("two source ids"), std::string::npos);
  EXPECT_NE(error_of(head + "{\"op\": \"move-vertex\", \"source\": \"a:1\", \"vertex\": -1, \"x\": 0, \"y\": 0}]}")
                .find("\"vertex\" is out of range"),
            std::string::npos);
  EXPECT_NE(error_of(head + "{\"op\": \"region\", \"center\": [0, 0], \"radius\": 0}]}").find("positive radius"),
            std::string::npos);
  EXPECT_NE(error_of(head + "7]}").find("edit 2: is not a JSON object"), std::string::npos);
  EXPECT_NE(error_of(head + "{\"op\": \"domain\", \"box\": [10, 0, 0, 10]}]}").find("x0 < x1"), std::string::npos);
  EXPECT_EQ(error_of(head + "{\"op\": \"param\", \"name\": \"min-area\", \"value\": 20}]}"), "");
}

}  // namespace
}  // namespace citymorph::io
