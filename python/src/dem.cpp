// sagmill.Mill: one DEM run of a mill charge, the same run as sag_dem's
// (apps/dem_session.hpp): the same set-up checks, outputs, checkpoints and summary.
#include <omp.h>

#include <csignal>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "dem_session.hpp"

namespace sagmill::python {

namespace {

namespace fs = std::filesystem;
namespace ds = app::dem_session;

// Keeps the Python Mill alive while a numpy view of its particle arrays exists, and tells the
// Mill that one does (`alive` is shared).
struct ViewBase {
  py::object owner;
  std::shared_ptr<int> alive;
};

class Mill {
 public:
  // A new run: the set-up read and checked (every key), the output folder checked, the mill
  // built (its own checks), then the folder made: as sag_dem run.
  Mill(ds::Setup setup, const fs::path& out, bool force, bool progress) {
    folder_.emplace(out, ds::run_policy(out, force));
    folder_->check();
    run_ = std::make_unique<ds::Run>(std::move(setup), folder_->path(), progress, hooks());
    folder_->prepare();
  }

  // A run from its checkpoint, into the checkpoint's folder or `out`: as sag_dem resume.
  Mill(const std::string& checkpoint, const std::optional<std::string>& out, bool force,
       bool allow_changed, bool progress) {
    ds::Restored r = ds::read_checkpoint(checkpoint, allow_changed);
    const fs::path own = fs::path(checkpoint).parent_path().empty()
                             ? fs::path(".")
                             : fs::path(checkpoint).parent_path();
    const bool into_own = !out || io::same_path(*out, own);
    io::OutputPolicy policy = ds::run_policy(into_own ? own : fs::path(*out), force);
    if (into_own) {
      policy.own_run = true;
      policy.option = "the checkpoint's folder";
    }
    folder_.emplace(into_own ? own : fs::path(*out), policy);
    folder_->check();
    run_ = std::make_unique<ds::Run>(std::move(r.setup), folder_->path(), progress, hooks());
    run_->restore(r.file);
    if (!r.changed.empty()) {
      ds::warn_changed(r.changed);
      run_->set_inputs_changed(r.changed);
    }
    folder_->prepare();
    restored_ = true;
  }

  py::dict run(const std::optional<py::function>& callback, std::optional<int> threads) {
    if (finished_) {
      throw std::logic_error("this run is finished: read its summary, or make a new Mill");
    }
    if (views_.use_count() > 1) {
      // The engine reorders (and so reallocates) its arrays as it runs.
      throw std::logic_error(
          "numpy views of this run's particles are alive: the run would move the memory they "
          "show. Delete them, or take particles(copy=True) before the run");
    }
    if (threads) {
      if (*threads < 1 || *threads > 1024) {
        throw InputError("threads " + std::to_string(*threads) + ": allowed range [1, 1024]");
      }
      omp_set_num_threads(*threads);
    }
    callback_ = callback;
    int code = 0;
    {
      py::gil_scoped_release release;
      code = started_ ? run_->resume() : (restored_ ? run_->resume() : run_->start());
    }
    started_ = true;
    callback_.reset();
    if (code == app::kInterrupted) {
      interrupted_ = true;
      // The pending Python exception: KeyboardInterrupt from Ctrl-C, or the callback's.
      if (pending_) {
        py::error_already_set e = std::move(*pending_);
        pending_.reset();
        throw e;
      }
      PyErr_SetNone(PyExc_KeyboardInterrupt);
      throw py::error_already_set();
    }
    interrupted_ = false;
    finished_ = true;
    return summary();
  }

  py::dict summary() const { return to_python(run_->summary_json(interrupted_ || !finished_)); }

  py::dict particles(py::object self, bool copy) {
    const dem::ParticleData& p = run_->mill_run().mill().simulation().particles();
    py::dict d;
    py::object base = py::none();
    if (!copy && !running_) {
      auto* vb = new ViewBase{self, views_};
      base = py::capsule(vb, [](void* v) { delete static_cast<ViewBase*>(v); });
    }
    auto put = [&](const char* name, const auto& v) {
      using T = typename std::decay_t<decltype(v)>::value_type;
      const py::ssize_t n = static_cast<py::ssize_t>(v.size());
      if (base.is_none()) {
        d[name] = py::array_t<T>(n, v.data());  // a copy
      } else {
        py::array_t<T> a({n}, {static_cast<py::ssize_t>(sizeof(T))}, v.data(), base);
        // Read-only: the engine's state is changed by the engine only.
        a.attr("flags").attr("writeable") = false;
        d[name] = a;
      }
    };
    put("x_m", p.x);
    put("y_m", p.y);
    put("z_m", p.z);
    put("vx_m_s", p.vx);
    put("vy_m_s", p.vy);
    put("vz_m_s", p.vz);
    put("wx_rad_s", p.wx);
    put("wy_rad_s", p.wy);
    put("wz_rad_s", p.wz);
    put("fx_n", p.fx);
    put("fy_n", p.fy);
    put("fz_n", p.fz);
    put("radius_m", p.radius);
    put("mass_kg", p.mass);
    put("material", p.material);
    put("id", p.id);
    return d;
  }

  double time_s() const { return run_->mill_run().time_s(); }
  double omega_rad_s() const { return run_->mill_run().mill().omega(); }
  bool finished() const { return finished_; }
  bool interrupted() const { return interrupted_; }
  std::string out_dir() const { return run_->out_dir().string(); }
  std::string checkpoint_path() const { return (run_->out_dir() / ds::kCheckpointName).string(); }
  std::string timeseries_csv() const { return run_->mill_run().timeseries_csv("sagmill python"); }

 private:
  ds::Run::Hooks hooks() {
    ds::Run::Hooks h;
    h.echo = false;
    // Polled before every sample, without the GIL: Python's own SIGINT handler has noted a
    // Ctrl-C, PyErr_CheckSignals raises it (KeyboardInterrupt) here, and the run stops the
    // way sag_dem's does (checkpoint, partial summary). An exception of the callback stops
    // it the same way.
    h.signal = [this]() -> int {
      py::gil_scoped_acquire gil;
      if (pending_) return SIGINT;
      if (PyErr_CheckSignals() != 0) {
        pending_.emplace();
        return SIGINT;
      }
      return 0;
    };
    h.sample = [this](double t_s) {
      if (!callback_) return;
      py::gil_scoped_acquire gil;
      running_ = true;
      try {
        (*callback_)(t_s);
      } catch (py::error_already_set& e) {
        pending_.emplace(std::move(e));
      }
      running_ = false;
    };
    return h;
  }

  std::optional<io::OutputFolder> folder_;
  std::unique_ptr<ds::Run> run_;
  std::optional<py::function> callback_;
  std::optional<py::error_already_set> pending_;
  std::shared_ptr<int> views_ = std::make_shared<int>(0);
  bool restored_ = false;
  bool started_ = false;
  bool finished_ = false;
  bool interrupted_ = false;
  bool running_ = false;
};

struct Overrides {
  std::optional<double> speed_rad_s, max_time_s, average_s;
  ds::Overrides app() const {
    ds::Overrides o;
    o.speed = speed_rad_s;
    o.max_time_s = max_time_s;
    o.average_s = average_s;
    return o;
  }
};

// A config file path, or a dict of the same keys (written as TOML and read as the file
// would be: the same checks, the same InputError naming the key).
ds::Setup load(const py::object& config, const Overrides& ov,
               const std::optional<std::string>& base) {
  if (py::isinstance<py::dict>(config)) {
    const std::string text = dict_to_toml(config.cast<py::dict>());
    const fs::path dir = base ? fs::absolute(*base) : fs::current_path();
    return ds::load_setup("<dict>", text, dir, ov.app());
  }
  if (config.is_none()) return ds::load_setup_file(std::nullopt, ov.app());
  return ds::load_setup_file(py::str(config).cast<std::string>(), ov.app());
}

}  // namespace

void init_dem(py::module_& m) {
  py::class_<Mill>(m, "Mill", R"doc(One DEM run of a mill charge at one speed (or a speed schedule).

The same run as `sag_dem run` (docs/sag_dem.md): the config's keys are read and checked
the same way (bad input raises sagmill.InputError naming the file, key, value and limit),
the run writes the same outputs into `out` (summary.json, timeseries.csv, snapshot.csv,
VTK frames, checkpoint.sgck) and its numbers are bit for bit the app's for the same inputs
and thread count (docs/python.md).

    m = sagmill.Mill("data/sag_dem/small-drum.toml", out="run1", max_time_s=2.0)
    summary = m.run()                      # dict: summary.json's content
    summary["probes"]["power_kw"]          # {"mean": ..., "standard_error": ...}
    p = m.particles()                      # numpy views of the particle arrays (SI)

Ctrl-C during run() stops it at the next sample: the checkpoint is written, the partial
summary too, and KeyboardInterrupt is raised; Mill.resume(m.checkpoint_path) (or
`sag_dem resume`) continues it bit for bit. The GIL is released while the engine runs.)doc")
      .def(py::init([](const py::object& config, const std::string& out,
                       std::optional<double> speed_rad_s, std::optional<double> max_time_s,
                       std::optional<double> average_s, bool force,
                       std::optional<std::string> base_dir, bool progress) {
             return std::make_unique<Mill>(
                 load(config, Overrides{speed_rad_s, max_time_s, average_s}, base_dir), out, force,
                 progress);
           }),
           py::arg("config"), py::arg("out"), py::arg("speed_rad_s") = py::none(),
           py::arg("max_time_s") = py::none(), py::arg("average_s") = py::none(),
           py::arg("force") = false, py::arg("base_dir") = py::none(), py::arg("progress") = false,
           R"doc(config: a sag_dem TOML file (path) or a dict of the same keys (sections as
nested dicts); None: the shipped data/sag_dem.toml. out: the output folder (refused when it
holds another run's outputs, unless force). speed_rad_s (rad/s), max_time_s (s), average_s
(s): sag_dem's --speed, --max-time, --average. base_dir: where a dict's relative paths
(materials_file, mesh) are resolved (default: the current folder). progress: sag_dem's
progress line on stderr.)doc")
      .def_static(
          "resume",
          [](const std::string& checkpoint, std::optional<std::string> out, bool force,
             bool allow_changed_inputs, bool progress) {
            return std::make_unique<Mill>(checkpoint, out, force, allow_changed_inputs, progress);
          },
          py::arg("checkpoint"), py::arg("out") = py::none(), py::arg("force") = false,
          py::arg("allow_changed_inputs") = false, py::arg("progress") = false,
          "A run from a checkpoint.sgck of sag_dem or of Mill (as `sag_dem resume`): into the "
          "checkpoint's folder, or `out`. Call run() to continue it.")
      .def("run", &Mill::run, py::arg("callback") = py::none(), py::arg("threads") = py::none(),
           R"doc(Fills the drum (a new run) and turns it until the averaging window is
complete; returns summary.json's content as a dict. callback(t_s) is called after every
probe sample (t_s: rotation time, s) with the GIL held; particles() inside it returns
copies. threads: OpenMP threads (as sag_dem --threads). Ctrl-C, or an exception of the
callback, stops the run at the next sample with its checkpoint written and is raised.
run() again after an interruption continues in the same process.)doc")
      .def_property_readonly("summary", &Mill::summary,
                             "summary.json's content for the state the run is in (dict).")
      .def(
          "particles",
          [](py::object self, bool copy) { return self.cast<Mill&>().particles(self, copy); },
          py::arg("copy") = false,
          R"doc(The particle state as a dict of 1-d numpy arrays: x_m, y_m, z_m (m),
vx_m_s.. (m/s), wx_rad_s.. (rad/s), fx_n.. (N), radius_m, mass_kg, material, id (stable
across the engine's reordering). Without copy they are read-only views of the engine's own
structure-of-arrays memory (no copy); each keeps this Mill alive, and run() refuses to
start while one exists (the engine moves its arrays as it runs). copy=True: owned copies.)doc")
      .def_property_readonly("time_s", &Mill::time_s, "Rotation time since the fill (s).")
      .def_property_readonly("omega_rad_s", &Mill::omega_rad_s, "Drum speed now (rad/s).")
      .def_property_readonly("finished", &Mill::finished)
      .def_property_readonly("interrupted", &Mill::interrupted)
      .def_property_readonly("out_dir", &Mill::out_dir)
      .def_property_readonly("checkpoint_path", &Mill::checkpoint_path,
                             "Where the run writes its checkpoint (out_dir/checkpoint.sgck).")
      .def("timeseries_csv", &Mill::timeseries_csv,
           "The probe time series as CSV text (timeseries.csv's rows).");

  m.def(
      "dem_report",
      [](const std::string& checkpoint, bool allow_changed_inputs) {
        ds::Restored r = ds::read_checkpoint(checkpoint, allow_changed_inputs);
        ds::Run run(std::move(r.setup), fs::path(), false);
        run.restore(r.file);
        return to_python(run.summary_json(true));
      },
      py::arg("checkpoint"), py::arg("allow_changed_inputs") = false,
      "The summary of a checkpoint without stepping (as `sag_dem report --json`), as a dict.");
}

}  // namespace sagmill::python
