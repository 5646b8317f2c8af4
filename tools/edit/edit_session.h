// One editing session of `citymorph edit`: the inputs, the parameters of the command line, the edits made so far
// (with undo and redo), the result of the last run, and exports. Every change re-runs the convert pipeline without
// outputs (tools/pipeline/convert_pipeline.h) with the raster clusters simplified before reused, so an edit re-does
// only the clusters it changed; the edits file is rewritten after each one. One request at a time (a mutex).
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/city_model.h"
#include "core/edits.h"
#include "core/report.h"
#include "raster/simplify_stage.h"

namespace citymorph {

struct SessionOptions {
  std::vector<std::string> inputs;
  Params params;             // of the command line (its --edits, when given, is the edits file)
  std::string out_dir = ".";  // exports go here, and edits.json unless --edits names another file
  bool force = false;        // exports write solids even when validation errors remain
};

// A request the session refuses (a bad edit, a path outside the output folder): the server's 400.
class SessionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class EditSession {
 public:
  // Loads the edits file when it exists, runs once. Throws InputError, ParamError or StageError as `convert`; and
  // SessionError when another session holds the edits file.
  explicit EditSession(SessionOptions options);
  ~EditSession();

  // The page's data: the HTML report's (io/html_report.h), with the edits and whether undo and redo can go on.
  std::string page_data() const;
  const std::string& edits_path() const { return edits_path_; }
  std::vector<Edit> edits() const;
  Report report() const;  // the last run's

  // `edit_json`: one edit as edits.json holds it; with "frame": "local", its coordinates are the page's (the local
  // frame) and are turned into the input's CRS first. Throws SessionError (nothing changed) for an edit that is
  // malformed or makes the run fail. Returns the run's seconds.
  double add(const std::string& edit_json);
  bool undo();
  bool redo();
  // Each output as `convert -o` writes it, under the output folder. `names`: paths relative to it; refused
  // (SessionError) when absolute, with "..", or of an extension convert does not write. Returns the paths written.
  std::vector<std::string> export_outputs(const std::vector<std::string>& names);

 private:
  double run(const std::vector<Edit>& edits);  // throws SessionError, leaving the last result as it was
  void save() const;

  SessionOptions options_;
  std::string edits_path_;
  int lock_fd_ = -1;
  mutable std::mutex mutex_;
  std::vector<Edit> edits_, undone_;
  CityModel input_, output_;
  Report report_;
  Params effective_;  // the command line's parameters with the edits' set
  double seconds_ = 0;
  std::shared_ptr<raster::ClusterCache> clusters_;
  std::string clusters_params_;  // the parameters the cache was filled with
};

}  // namespace citymorph
