#include "tools/edit/edit_server.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <random>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "io/edits_json.h"
#include "tests/support/test_support.h"

namespace citymorph {
namespace {

namespace fs = std::filesystem;

// A session on the sample served on a free port of 127.0.0.1, stopped at the end.
class Served : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::scratch_dir();
    session_ = std::make_unique<EditSession>(SessionOptions{{CITYMORPH_SAMPLE}, Params{}, (dir_ / "out").string()});
    server_ = std::make_unique<EditServer>(*session_, token_);
    port_ = server_->bind(0);
    thread_ = std::thread([this] { server_->serve(); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_read_timeout(60, 0);
    while (!client_->Get("/api/state", headers()))  // until it listens
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  void TearDown() override {
    server_->stop();
    thread_.join();
  }
  httplib::Headers headers() const { return {{"X-Citymorph-Token", token_}}; }
  int post(const std::string& path, const std::string& body, const httplib::Headers& h) {
    const httplib::Result r = client_->Post(path.c_str(), h, body, "application/json");
    return r ? r->status : -1;
  }
  int post(const std::string& path, const std::string& body) { return post(path, body, headers()); }

  std::string token_ = new_token();
  fs::path dir_;
  std::unique_ptr<EditSession> session_;
  std::unique_ptr<EditServer> server_;
  int port_ = 0;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;
};

const std::string kHeight = R"({"op": "height", "source": "district:1", "height": 44})";

TEST_F(Served, ARequestWithoutTheTokenIsRefused) {
  EXPECT_EQ(client_->Get("/")->status, 403);
  EXPECT_EQ(client_->Get("/api/state")->status, 403);
  EXPECT_EQ(post("/api/edit", kHeight, {}), 403);
  EXPECT_EQ(post("/api/edit", kHeight, {{"X-Citymorph-Token", std::string(32, '0')}}), 403);
  EXPECT_EQ(client_->Get(("/?token=" + token_).c_str())->status, 200);
  EXPECT_EQ(token_.size(), 32u);
  EXPECT_NE(new_token(), token_);
  EXPECT_TRUE(session_->edits().empty());
}

TEST_F(Served, BadRequestsGetA4xxAndTheSessionGoesOn) {
  EXPECT_EQ(post("/api/export", R"({"outputs": ["../outside.step"]})"), 400);
  EXPECT_EQ(post("/api/export", R"({"outputs": ["/tmp/outside.step"]})"), 400);
  EXPECT_FALSE(fs::exists(dir_ / "outside.step"));
  EXPECT_EQ(post("/api/edit", std::string(10 << 20, ' ')), 413);
  EXPECT_EQ(post("/api/edit", "{\"op\": \"height\", "), 400);
  EXPECT_EQ(post("/api/edit", R"({"op": "height", "source": "district:1", "height": "tall"})"), 400);
  EXPECT_EQ(post("/api/undo", ""), 409);
  EXPECT_EQ(client_->Get("/api/nothing", headers())->status, 404);
  EXPECT_TRUE(session_->edits().empty());
  // Then a valid edit still works, and answers the page's new data.
  const httplib::Result r = client_->Post("/api/edit", headers(), kHeight, "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const auto data = nlohmann::json::parse(r->body);
  EXPECT_EQ(data["editor"]["edits"].size(), 1u);
  EXPECT_EQ(io::read_edits(session_->edits_path()).size(), 1u);
  EXPECT_EQ(post("/api/export", R"({"outputs": ["model.step"]})"), 200);
  EXPECT_TRUE(fs::exists(dir_ / "out/model.step"));
}

// A bounded loop of bad requests of every kind, in a fixed random order, between valid edits: the server stays up
// and the edits file holds exactly the valid ones.
TEST_F(Served, AThousandBadRequestsLeaveTheServerUpAndTheEditsFileValid) {
  std::mt19937 random(test::random_seed());
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"/api/edit", "{"},
      {"/api/edit", "[]"},
      {"/api/edit", "null"},
      {"/api/edit", R"({"op": "erase", "source": "district:1"})"},
      {"/api/edit", R"({"op": "merge", "sources": ["district:1"]})"},
      {"/api/edit", R"({"op": "move-vertex", "source": "district:1", "vertex": 1e9, "x": 0, "y": 0})"},
      {"/api/edit", R"({"op": "param", "name": "pixel-size", "value": "-1"})"},
      {"/api/edit", R"({"op": "param", "name": "edits", "value": "/etc/passwd"})"},
      {"/api/edit", R"({"op": "region", "center": [0], "radius": 5})"},
      {"/api/export", R"({"outputs": ["../../x.step"]})"},
      {"/api/export", R"({"outputs": [7]})"},
      {"/api/export", R"({"outputs": ["x.exe"]})"},
      {"/api/export", "not json"},
      {"/api/nowhere", "{}"},
      {"/api/edit", std::string("\xff\xfe\x00\x01", 4)},
  };
  std::size_t valid = 0, refused = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::uint32_t pick = random();
    if (pick % 100 == 0) {  // about one in a hundred is a valid edit
      ASSERT_EQ(post("/api/edit", R"({"op": "height", "source": "district:2", "height": )" +
                                      std::to_string(10 + valid) + "}"),
                200);
      ++valid;
      continue;
    }
    const auto& [path, body] = bad[pick % bad.size()];
    const bool no_token = (pick >> 8) % 7 == 0;
    const int status = post(path, body, no_token ? httplib::Headers{} : headers());
    EXPECT_TRUE(status >= 400 && status < 500) << path << " " << body << ": " << status;
    refused += status >= 400 && status < 500;
  }
  EXPECT_EQ(refused, 1000 - valid);
  ASSERT_EQ(client_->Get("/api/state", headers())->status, 200);
  EXPECT_EQ(io::read_edits(session_->edits_path()).size(), valid);
  EXPECT_EQ(post("/api/edit", kHeight), 200);
}

// Two tabs editing at once: the session takes one request at a time, and the file holds every edit.
TEST_F(Served, TwoClientsAtOnceDoNotCorruptTheEditsFile) {
  auto tab = [this](int first) {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(60, 0);
    for (int i = 0; i < 15; ++i) {
      const std::string body = R"({"op": "height", "source": "district:3", "height": )" + std::to_string(first + i) + "}";
      const httplib::Result r = c.Post("/api/edit", headers(), body, "application/json");
      EXPECT_TRUE(r && r->status == 200);
    }
  };
  std::thread a(tab, 10), b(tab, 40);
  a.join();
  b.join();
  EXPECT_EQ(io::read_edits(session_->edits_path()).size(), 30u);
  EXPECT_EQ(session_->edits().size(), 30u);
}

}  // namespace
}  // namespace citymorph
