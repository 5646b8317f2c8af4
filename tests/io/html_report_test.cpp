// The HTML report: its data accounts for every source and building, and the page works in a real browser
// (headless Chromium: no console message, the page says it is ready, the screenshot is not blank).
#include <gdal_priv.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <map>
#include <set>
#include <sstream>

#include "io/html_report.h"
#include "io/read_stage.h"
#include "tests/support/pipeline_check.h"
#include "tests/support/test_support.h"

namespace citymorph::io {
namespace {

namespace fs = std::filesystem;

// The JSON the page embeds, read back out of the file.
nlohmann::json page_data(const fs::path& html) {
  std::ifstream in(html);
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string open = "<script type=\"application/json\" id=\"data\">";
  const std::size_t a = page.find(open), b = page.find("</script>", a);
  EXPECT_NE(a, std::string::npos);
  std::string data = page.substr(a + open.size(), b - a - open.size());
  return nlohmann::json::parse(data);
}

// labels: slow
TEST(HtmlReport, TheDataHoldsEverySourceBuildingAndFinding) {
  Params p;
  Report report;
  CityModel input, output;
  {
    test::Converted c = test::convert({CITYMORPH_SAMPLE}, p);
    report = c.report;
    output = c.model;
  }
  {  // the model as read: the read stage alone
    Report r;
    Pipeline read(p);
    read.add(std::make_unique<ReadStage>(std::vector<std::string>{CITYMORPH_SAMPLE}, p));
    read.run(input, r);
  }
  // A source id that would close the <script> element if it were not escaped.
  report.add_source("x</script><b>", "f", 0);
  const fs::path path = test::scratch_dir() / "r.html";
  write_html_report(report, {"convert", 1, 2}, input, output, path.string());
  const nlohmann::json d = page_data(path);
  EXPECT_EQ(d["sources"].size(), report.sources().size());
  EXPECT_EQ(d["sources"].back()[0], "x</script><b>");
  EXPECT_EQ(d["input"].size(), input.buildings.size());
  EXPECT_EQ(d["output"].size(), output.buildings.size());
  EXPECT_EQ(d["findings"].size(), report.findings.size());
  EXPECT_EQ(d["stages"].size(), report.stages.size());
  // Every output building names its sources, and its outer ring comes back to the centimetre.
  for (std::size_t i = 0; i < output.buildings.size(); ++i) {
    const Building& b = output.buildings[i];
    const nlohmann::json& j = d["output"][i];
    EXPECT_EQ(j[0], b.id);
    EXPECT_EQ(j[2].size(), b.sources.size());
    const auto& ring = j[4][0];
    ASSERT_EQ(ring.size(), 2 * b.footprint.outer_boundary().size());
    long long x = 0, y = 0;
    for (std::size_t k = 0; k < ring.size(); k += 2) {
      x += ring[k].get<long long>();
      y += ring[k + 1].get<long long>();
      EXPECT_NEAR(x / 100.0, CGAL::to_double(b.footprint.outer_boundary()[k / 2].x()), 0.006);
      EXPECT_NEAR(y / 100.0, CGAL::to_double(b.footprint.outer_boundary()[k / 2].y()), 0.006);
    }
  }
  // Input fates: the sample's suppressed sheds are there as 's', its merged terraces as 'm'.
  std::set<std::string> fates;
  for (const auto& b : d["input"]) fates.insert(b[3].get<std::string>());
  EXPECT_TRUE(fates.count("s"));
  EXPECT_TRUE(fates.count("m"));
  // Edge histograms count every edge.
  std::size_t in_edges = 0, out_edges = 0;
  for (const auto& n : d["hist"]["input"]) in_edges += n.get<std::size_t>();
  for (const auto& n : d["hist"]["output"]) out_edges += n.get<std::size_t>();
  EXPECT_EQ(in_edges, model_stats(input).edges);
  EXPECT_EQ(out_edges, model_stats(output).edges);
}

// Distinct colours in the PNG (read with GDAL), at most `cap` counted.
std::size_t distinct_colours(const fs::path& png, std::size_t cap = 1000) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(png.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds || ds->GetRasterCount() < 3) return 0;
  const int w = ds->GetRasterXSize(), h = ds->GetRasterYSize();
  std::vector<unsigned char> rgb(static_cast<std::size_t>(w) * h * 3);
  int bands[] = {1, 2, 3};
  if (ds->RasterIO(GF_Read, 0, 0, w, h, rgb.data(), w, h, GDT_Byte, 3, bands, 3, 3L * w, 1, nullptr) != CE_None)
    return 0;
  std::set<unsigned> colours;
  for (std::size_t i = 0; i + 2 < rgb.size() && colours.size() < cap; i += 3)
    colours.insert(rgb[i] << 16 | rgb[i + 1] << 8 | rgb[i + 2]);
  return colours.size();
}

// Opens the report in headless Chromium: no console message at all, the page ready, a screenshot with content.
// Returns the page as drawn.
std::string expect_page_works(const fs::path& html) {
  const fs::path dir = html.parent_path();
  const std::string chromium = "chromium --headless --no-sandbox --disable-gpu --enable-logging=stderr --v=0 "
                               "--user-data-dir=" + (dir / "profile").string() + " ";
  const auto dom = test::run_shell(chromium + "--dump-dom file://" + html.string());
  EXPECT_EQ(dom.exit_code, 0) << dom.output.substr(0, 2000);
  if (dom.exit_code != 0) return dom.output;
  EXPECT_NE(dom.output.find("data-status=\"ready\""), std::string::npos) << "the page did not finish drawing";
  EXPECT_EQ(dom.output.find("data-errors="), std::string::npos);
  EXPECT_EQ(dom.output.find(":CONSOLE"), std::string::npos) << "console messages:\n" << [&] {
    std::string lines;
    std::istringstream in(dom.output);
    for (std::string l; std::getline(in, l);)
      if (l.find(":CONSOLE") != std::string::npos) lines += l + "\n";
    return lines;
  }();
  const std::size_t at = dom.output.find("data-draw-ms=\"");
  if (at != std::string::npos)
    std::printf("%s: drawn in %s ms\n", html.filename().c_str(), dom.output.substr(at + 14, 8).c_str());
  const fs::path png = dir / "shot.png";
  const auto shot =
      test::run_shell(chromium + "--window-size=1280,1000 --screenshot=" + png.string() + " file://" + html.string());
  EXPECT_EQ(shot.exit_code, 0) << shot.output.substr(0, 2000);
  if (shot.exit_code == 0) {
    EXPECT_GT(distinct_colours(png), 50u) << "the screenshot is (nearly) blank";
  }
  return dom.output;
}

// labels: external
TEST(HtmlReport, TheSamplePageWorksInChromium) {
  const fs::path dir = test::scratch_dir();
  const auto r = test::run_citymorph(std::string("convert ") + CITYMORPH_SAMPLE + " -o " + (dir / "d.step").string() +
                                     " --report " + (dir / "r.html").string() + " --report " +
                                     (dir / "r.json").string() + " --no-progress");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string page = expect_page_works(dir / "r.html");
  // The summary says how the CAD files' coordinates go back to the CRS: the report's origin offset.
  std::ifstream in(dir / "r.json");
  const auto offset = nlohmann::json::parse(in)["frame"]["origin_offset"];
  char expected[96];
  std::snprintf(expected, sizeof expected, "projected = local + (%.3f, %.3f) m", offset[0].get<double>(),
                offset[1].get<double>());
  EXPECT_NE(page.find(expected), std::string::npos) << expected;
}

// labels: external
TEST(HtmlReport, TheNycOsmPageWorksInChromium) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  const fs::path dir = test::scratch_dir();
  const std::string in = test::shared_data("nyc-osm-valhalla/derived/nyc_osm_buildings.shp");
  const auto r = test::run_citymorph("convert " + in + " --height-field height_m -o " + (dir / "n.geojson").string() +
                                     " --report " + (dir / "r.html").string() + " --report " +
                                     (dir / "r.json").string() + " --no-progress");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "r.json"));
  const nlohmann::json d = page_data(dir / "r.html");
  EXPECT_EQ(d["sources"].size(), 1520u);
  std::printf("nyc-osm report: %ju kB\n", static_cast<std::uintmax_t>(fs::file_size(dir / "r.html") / 1024));
  expect_page_works(dir / "r.html");
}

// With an elevation survey the page draws the heights by source, and each source part says where its height came
// from.
// labels: external
TEST(HtmlReport, TheSurveyPageShowsHeightsBySource) {
  CITYMORPH_NEEDS_DATA({"nyc-osm-valhalla/derived/nyc_osm_buildings.shp", "nyc-osm-elevation/dsm.tif",
                        "nyc-osm-elevation/dtm.tif"});
  const fs::path dir = test::scratch_dir();
  const auto r = test::run_citymorph(
      "convert " + test::shared_data("nyc-osm-valhalla/derived/nyc_osm_buildings.shp") + " --height-field height_m" +
      " --dsm " + test::shared_data("nyc-osm-elevation/dsm.tif") + " --dtm " +
      test::shared_data("nyc-osm-elevation/dtm.tif") + " -o " + (dir / "n.geojson").string() + " --report " +
      (dir / "r.html").string() + " --no-progress");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json d = page_data(dir / "r.html");
  std::map<std::string, int> by_source;
  for (const auto& s : d["sources"])
    for (const auto& part : s[2])
      if (part.size() > 4 && part[4].is_array()) ++by_source[part[4][0].get<std::string>()];
  EXPECT_EQ(by_source["attribute"], 1509);
  EXPECT_GT(by_source["elevation"], 0);  // the footprints without a height attribute
  const std::string page = expect_page_works(dir / "r.html");
  EXPECT_NE(page.find("<section id=\"heights-section\">"), std::string::npos) << "the heights are hidden";
}

}  // namespace
}  // namespace citymorph::io
