// The editor's HTTP server (cpp-httplib), on 127.0.0.1 only. Every request carries the session's token (in the
// address as ?token=, or the X-Citymorph-Token header), else 403. The page is the HTML report's (io/html_report.html)
// in its editing mode; the API under /api answers JSON:
//   GET  /api/state                        the page's data (EditSession::page_data)
//   GET  /api/edits                        the edits file
//   POST /api/edit    {edit}               an edit added (400: malformed, or the run refuses it)
//   POST /api/undo, /api/redo
//   POST /api/export  {"outputs": [...]}   outputs written under the output folder (400: a path outside it)
// A body above the limit is refused with 413. Requests are served one at a time by the session's lock.
#pragma once

#include <memory>
#include <string>

#include "tools/edit/edit_session.h"

namespace citymorph {

// 32 hexadecimal digits from the system's random source.
std::string new_token();

class EditServer {
 public:
  EditServer(EditSession& session, std::string token, std::size_t max_body = 1 << 20);
  ~EditServer();
  // Binds 127.0.0.1:port (0: a free port); returns the port. Throws std::runtime_error when it cannot.
  int bind(int port);
  // Serves until stop() (from another thread or a signal watcher).
  void serve();
  void stop();
  std::string url() const;  // http://127.0.0.1:PORT/?token=...

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace citymorph
