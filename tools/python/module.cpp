// The Python module's native part, `citymorph._citymorph`: the parameter table, and one call that runs a command
// through the library facade (tools/pipeline) as the tool does, with the GIL released. The Python package
// (tools/python/citymorph/__init__.py) builds on it: keyword parameters, in-memory input and output, exceptions.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "core/errors.h"
#include "core/params.h"
#include "tools/pipeline/command_run.h"
#include "tools/pipeline/convert_pipeline.h"

namespace py = pybind11;

namespace citymorph {
namespace {

// Progress for a Python callable `callback(stage, done, total, unit)`, called with the GIL held (from the stages'
// threads too). On the thread that started the run it looks for Ctrl-C, between stages and as a stage advances; a
// callback that raises or a Ctrl-C stops the run before the next stage (the runner asks stop_requested), and the
// caller raises what stopped it. Nothing is thrown from here: stages call it from their own threads.
class PythonProgress : public Progress {
 public:
  explicit PythonProgress(py::object callback) : callback_(std::move(callback)), runner_(std::this_thread::get_id()) {}

  void stage_started(const std::string& stage) override { between_stages(stage, 0, 0, "start"); }
  void advance(std::size_t done, std::size_t total, const std::string& unit) override {
    if (stopped()) return;
    const bool runner = std::this_thread::get_id() == runner_;
    if (callback_.is_none() && !runner) return;
    std::string stage;
    {
      const std::lock_guard lock(mutex_);
      stage = stage_;
    }
    {
      py::gil_scoped_acquire gil;
      if (runner) check_signals();
      if (!callback_.is_none() && !stopped()) call(stage, done, total, unit);
    }
  }
  void stage_finished(const StageRecord& record, const CityModel&) override { between_stages(record.name, 1, 1, "end"); }

  bool stopped() {
    const std::lock_guard lock(mutex_);
    return error_ || interrupted_;
  }

  bool stop_requested() override {
    {
      py::gil_scoped_acquire gil;
      check_signals();
    }
    return stopped();
  }

  // Raises, with the GIL held, what stopped the run: the callback's exception or KeyboardInterrupt.
  void raise_stop() {
    if (error_) std::rethrow_exception(error_);
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }

 private:
  // Ctrl-C (with the GIL held, on the thread that started the run).
  void check_signals() {
    if (PyErr_CheckSignals() == 0) return;
    PyErr_Clear();
    const std::lock_guard lock(mutex_);
    interrupted_ = true;
  }
  void between_stages(const std::string& stage, std::size_t done, std::size_t total, const std::string& unit) {
    {
      const std::lock_guard lock(mutex_);
      stage_ = stage;
    }
    py::gil_scoped_acquire gil;
    if (std::this_thread::get_id() == runner_) check_signals();
    if (!callback_.is_none() && !stopped()) call(stage, done, total, unit);
  }
  void call(const std::string& stage, std::size_t done, std::size_t total, const std::string& unit) {
    try {
      callback_(stage, done, total, unit);
    } catch (py::error_already_set&) {
      const std::lock_guard lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }

  py::object callback_;
  std::thread::id runner_;
  std::mutex mutex_;
  std::string stage_;
  std::exception_ptr error_;
  bool interrupted_ = false;
};

// The table's parameters as dicts: name (the flag), group, unit, help, symbol, numeric, default (None: unset),
// choices, minimum, maximum.
py::list param_table() {
  const Params defaults;
  py::list out;
  for (const ParamSpec& spec : param_specs()) {
    py::dict d;
    d["name"] = std::string(spec.name);
    d["group"] = std::string(spec.group);
    d["unit"] = std::string(spec.unit);
    d["help"] = std::string(spec.help);
    d["symbol"] = std::string(spec.symbol);
    d["numeric"] = is_numeric(spec);
    std::visit(
        [&](auto member) {
          const auto& value = defaults.*member;
          using T = std::decay_t<decltype(value)>;
          if constexpr (std::is_same_v<T, std::optional<double>>)
            d["default"] = value ? py::object(py::float_(*value)) : py::object(py::none());
          else
            d["default"] = value;
        },
        spec.field);
    py::list choices;
    std::string_view rest = spec.choices;
    while (!rest.empty()) {
      const std::size_t bar = rest.find('|');
      choices.append(std::string(rest.substr(0, bar)));
      rest = bar == std::string_view::npos ? std::string_view() : rest.substr(bar + 1);
    }
    d["choices"] = choices;
    d["minimum"] = spec.minimum ? py::object(py::float_(*spec.minimum)) : py::object(py::none());
    d["maximum"] = spec.maximum ? py::object(py::float_(*spec.maximum)) : py::object(py::none());
    out.append(d);
  }
  return out;
}

Pipeline pipeline_of(const std::string& command, const Params& params, const std::vector<std::string>& inputs,
                     const std::vector<std::string>& outputs, bool force) {
  if (command == "convert") {
    if (outputs.empty()) throw ParamError("convert needs at least one output");
    return convert_pipeline(params, {inputs, outputs, force});
  }
  if (command == "validate") return validate_pipeline(params, inputs);
  if (command == "info") return info_pipeline(params, inputs);
  throw ParamError("unknown command '" + command + "'");
}

// Runs a command as `citymorph COMMAND` would: returns (exit code, report JSON, message). The exit codes are the
// tool's (core/errors.h); the message says why a run failed. Raises only what stopped it from Python: the progress
// callback's exception, or KeyboardInterrupt.
std::tuple<int, std::string, std::string> run(const std::string& command, const std::vector<std::string>& inputs,
                                              const std::vector<std::string>& outputs,
                                              const std::vector<std::string>& reports,
                                              const std::vector<std::pair<std::string, std::string>>& settings,
                                              const std::string& config, bool force, py::object progress) {
  auto watcher = std::make_unique<PythonProgress>(std::move(progress));
  PythonProgress& watch = *watcher;
  std::vector<std::pair<const ParamSpec*, std::string>> specs;
  try {
    for (const auto& [name, text] : settings) {
      const ParamSpec* spec = find_param(name);
      if (!spec) throw ParamError("unknown parameter '" + name + "'");
      specs.emplace_back(spec, text);
    }
    if (inputs.empty()) throw ParamError(command + " needs at least one input");
    const Params params = command_params(config, specs);
    CommandRun cmd(command, reports, pipeline_of(command, params, inputs, outputs, force), std::move(watcher));
    int code = exit_ok;
    std::string message;
    {
      py::gil_scoped_release release;
      try {
        cmd.go();
      } catch (const RunStopped&) {
        code = -1;
      } catch (const StageError& e) {
        code = e.code(), message = e.what();
      }
    }
    if (code == -1 || watch.stopped()) watch.raise_stop();  // also a callback that raised in the last stage
    if (code == exit_ok && cmd.report.validation_errors.value_or(0) > 0) code = exit_invalid;
    if (code == exit_ok && command == "validate" && cmd.report.error_count() > 0) code = exit_invalid;
    return {code, cmd.report_json(), message};
  } catch (const ParamError& e) {
    return {exit_usage, "", e.what()};
  } catch (const py::error_already_set&) {
    throw;
  } catch (const std::logic_error& e) {
    return {exit_internal, "", std::string("internal error: ") + e.what()};
  } catch (const std::exception& e) {  // a report could not be written
    return {exit_output, "", e.what()};
  }
}

}  // namespace
}  // namespace citymorph

PYBIND11_MODULE(_citymorph, m) {
  m.doc() = "citymorph's native part: the parameter table and the command runner (use the citymorph package)";
  m.def("param_table", &citymorph::param_table, "The parameters: one dict each, in the table's order.");
  m.def("run", &citymorph::run, py::arg("command"), py::arg("inputs"), py::arg("outputs"), py::arg("reports"),
        py::arg("settings"), py::arg("config"), py::arg("force"), py::arg("progress"),
        "Runs a command as the tool does; returns (exit code, report JSON, message).");
  m.attr("EXIT_OK") = static_cast<int>(citymorph::exit_ok);
  m.attr("EXIT_INTERNAL") = static_cast<int>(citymorph::exit_internal);
  m.attr("EXIT_USAGE") = static_cast<int>(citymorph::exit_usage);
  m.attr("EXIT_INPUT") = static_cast<int>(citymorph::exit_input);
  m.attr("EXIT_OUTPUT") = static_cast<int>(citymorph::exit_output);
  m.attr("EXIT_INVALID") = static_cast<int>(citymorph::exit_invalid);
  m.attr("__version__") = CITYMORPH_VERSION;
}
