#include "tools/edit/edit_server.h"

#include <random>
#include <sstream>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "io/edits_json.h"
#include "io/html_report.h"

namespace citymorph {
namespace {

using Json = nlohmann::ordered_json;

// A body sent as it is: the library would compress text for a browser (brotli at its best quality takes half a second
// for nyc-osm's page data), which on 127.0.0.1 costs time and saves nothing; a sized content provider is sent as is.
void send(httplib::Response& res, std::string body, const char* type) {
  auto data = std::make_shared<std::string>(std::move(body));
  res.set_content_provider(data->size(), type, [data](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
    sink.write(data->data() + offset, length);
    return true;
  });
}

void reply(httplib::Response& res, int status, const Json& body) {
  res.status = status;
  // A message may quote the request's bytes, which need not be UTF-8.
  send(res, body.dump(-1, ' ', false, Json::error_handler_t::replace), "application/json");
}

void refuse(httplib::Response& res, int status, const std::string& why) { reply(res, status, Json{{"error", why}}); }

}  // namespace

std::string new_token() {
  std::random_device random;
  std::ostringstream os;
  os << std::hex;
  for (int i = 0; i < 4; ++i) {
    os.width(8);
    os.fill('0');
    os << static_cast<std::uint32_t>(random());
  }
  return os.str();
}

class EditServer::Impl {
 public:
  Impl(EditSession& session, std::string token, std::size_t max_body) : session_(session), token_(std::move(token)) {
    server_.set_payload_max_length(max_body);
    server_.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      const bool ok = req.get_param_value("token") == token_ || req.get_header_value("X-Citymorph-Token") == token_;
      if (ok) return httplib::Server::HandlerResponse::Unhandled;
      refuse(res, 403, "no valid session token: open the address the editor printed");
      return httplib::Server::HandlerResponse::Handled;
    });
    server_.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
      try {
        std::rethrow_exception(ep);
      } catch (const std::exception& e) {
        refuse(res, 500, e.what());
      } catch (...) {
        refuse(res, 500, "unknown error");
      }
    });
    server_.Get("/", [this](const httplib::Request&, httplib::Response& res) {
      send(res, io::html_report_page(session_.page_data()), "text/html; charset=utf-8");
    });
    server_.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
      send(res, session_.page_data(), "application/json");
    });
    server_.Get("/api/edits", [this](const httplib::Request&, httplib::Response& res) {
      send(res, io::edits_json(session_.edits()), "application/json");
    });
    server_.Post("/api/edit", [this](const httplib::Request& req, httplib::Response& res) {
      guarded(res, [&] {
        const double seconds = session_.add(req.body);
        answer_state(res, seconds);
      });
    });
    server_.Post("/api/undo", [this](const httplib::Request&, httplib::Response& res) {
      guarded(res, [&] {
        if (!session_.undo()) return refuse(res, 409, "nothing to undo");
        answer_state(res, 0);
      });
    });
    server_.Post("/api/redo", [this](const httplib::Request&, httplib::Response& res) {
      guarded(res, [&] {
        if (!session_.redo()) return refuse(res, 409, "nothing to redo");
        answer_state(res, 0);
      });
    });
    server_.Post("/api/export", [this](const httplib::Request& req, httplib::Response& res) {
      guarded(res, [&] {
        Json body;
        try {
          body = Json::parse(req.body);
        } catch (const Json::exception& e) {
          throw SessionError(std::string("not valid JSON: ") + e.what());
        }
        if (!body.is_object() || !body.contains("outputs") || !body["outputs"].is_array())
          throw SessionError("an export is {\"outputs\": [\"NAME.step\", ...]}");
        std::vector<std::string> names;
        for (const Json& n : body["outputs"]) {
          if (!n.is_string()) throw SessionError("an output is named by a text");
          names.push_back(n.get<std::string>());
        }
        reply(res, 200, Json{{"written", session_.export_outputs(names)}});
      });
    });
  }

  template <typename F>
  void guarded(httplib::Response& res, F&& work) {
    try {
      work();
    } catch (const SessionError& e) {
      refuse(res, 400, e.what());
    }
  }
  void answer_state(httplib::Response& res, double seconds) {
    res.set_header("X-Citymorph-Run-Seconds", std::to_string(seconds));
    send(res, session_.page_data(), "application/json");
  }

  EditSession& session_;
  std::string token_;
  httplib::Server server_;
  int port_ = 0;
};

EditServer::EditServer(EditSession& session, std::string token, std::size_t max_body)
    : impl_(std::make_unique<Impl>(session, std::move(token), max_body)) {}
EditServer::~EditServer() = default;

int EditServer::bind(int port) {
  const bool ok = port == 0 ? (impl_->port_ = impl_->server_.bind_to_any_port("127.0.0.1")) > 0
                            : impl_->server_.bind_to_port("127.0.0.1", impl_->port_ = port);
  if (!ok || impl_->port_ <= 0) throw std::runtime_error("cannot listen on 127.0.0.1:" + std::to_string(port));
  return impl_->port_;
}

void EditServer::serve() { impl_->server_.listen_after_bind(); }

void EditServer::stop() { impl_->server_.stop(); }

std::string EditServer::url() const {
  return "http://127.0.0.1:" + std::to_string(impl_->port_) + "/?token=" + impl_->token_;
}

}  // namespace citymorph
