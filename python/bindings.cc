// The compiled half of the Python module `granforce` (granforce._core); python/granforce/__init__.py
// is the other half (keyword defaults, pandas, per-R columns as numpy arrays).
//
// Bindings to the C++ library itself, never calls to the program: each function here runs the same
// library calls as its `granforce` subcommand (cli/cmd_<name>.cc) with the same options, so a
// result agrees with the CLI's on the same input (python/tests checks it against the program).
// Summaries come from the library's own JSON serialisers (fit::to_json, dem::stats_to_json, ...);
// to_python only turns that JSON into dicts and lists, it never builds a second format.
//
// Errors: InputError becomes granforce.InputError (a ValueError), NumericalError becomes
// granforce.NumericalError (a RuntimeError), both with the message the CLI prints after
// "granforce: error: " / "granforce: numerical failure: ".
// Threads: long calls release the GIL, and OpenMP inside the library runs as in the CLI (`threads`).
#include <omp.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "dem/make_packing.h"
#include "dem/output.h"
#include "dem/packing.h"
#include "dem/packing_dir.h"
#include "models/generator_table.h"
#include "models/null_ensembles.h"
#include "models/realisation_sampler.h"
#include "models/rsa_layout.h"
#include "src/analysis_json.h"
#include "src/cell_design.h"
#include "src/cell_statistics.h"
#include "src/correlation.h"
#include "src/errors.h"
#include "src/field_csv.h"
#include "fit/fit_report.h"
#include "fit/pdf_fit.h"
#include "src/json_summary.h"
#include "src/wall_force_field.h"

namespace py = pybind11;

namespace granforce::python {
namespace {

// JSON -> Python objects, key order kept (ordered_json, dicts keep insertion order).
py::object to_python(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null:
      return py::none();
    case Json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case Json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case Json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case Json::value_t::number_float:
      return py::float_(j.get<double>());
    case Json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case Json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(to_python(e));
      return l;
    }
    case Json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_python(v);
      return d;
    }
    default:
      throw NumericalError("JSON value of an unexpected type (binary or discarded)");
  }
}

using Column = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string metadata_value(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  return py::str(v).cast<std::string>();
}

WallForceField make_field(const Column& x, const Column& y, const Column& radius, const Column& force, double lx,
                          double ly, double r_max, bool periodic, const py::dict& metadata) {
  const char* where = "WallForceField";
  for (const auto* c : {&x, &y, &radius, &force})
    if (c->ndim() != 1)
      throw InputError(std::string(where) + ": x, y, radius and force must be one-dimensional arrays");
  const py::ssize_t n = force.shape(0);
  if (x.shape(0) != n || y.shape(0) != n || radius.shape(0) != n)
    throw InputError(std::string(where) + ": x, y, radius and force differ in length (" + std::to_string(x.shape(0)) +
                     ", " + std::to_string(y.shape(0)) + ", " + std::to_string(radius.shape(0)) + ", " +
                     std::to_string(n) + ")");
  WallForceField f;
  f.wall.lx = lx;
  f.wall.ly = ly;
  f.wall.r_max = r_max;
  f.positions.resize(2, n);
  f.forces.resize(n);
  f.radii.resize(n);
  const double *px = x.data(), *py_ = y.data(), *pr = radius.data(), *pf = force.data();
  for (py::ssize_t i = 0; i < n; ++i) {
    f.positions(0, i) = px[i];
    f.positions(1, i) = py_[i];
    f.radii[i] = pr[i];
    f.forces[i] = pf[i];
  }
  for (const auto& [k, v] : metadata) {
    const std::string key = py::str(k).cast<std::string>();
    if (key == "lx" || key == "ly" || key == "r_max" || key == "periodic")
      throw InputError(std::string(where) + ": metadata '" + key + "' is a keyword argument, not metadata");
    if (key == "source") {
      f.provenance.source = metadata_value(v);
    } else if (key == "seed") {
      if (!py::isinstance<py::int_>(v) || py::isinstance<py::bool_>(v) || v.cast<py::int_>() < py::int_(0))
        throw InputError(std::string(where) + ": metadata seed '" + metadata_value(v) +
                         "' is not a non-negative integer");
      f.provenance.seed = v.cast<std::uint64_t>();
    } else {
      f.provenance.parameters[key] = metadata_value(v);
    }
  }
  f.wall.periodic = periodic;
  validate(f, where);
  return f;
}

py::dict field_metadata(const WallForceField& f) {
  py::dict d;
  d["source"] = f.provenance.source;
  d["seed"] = f.provenance.seed;
  for (const auto& [k, v] : f.provenance.parameters) d[py::str(k)] = v;
  return d;
}

// A read-only numpy view of n doubles at `data` with the given stride, kept alive by `owner`.
py::array view(const py::object& owner, const double* data, py::ssize_t n, py::ssize_t stride_bytes) {
  py::array a(py::dtype::of<double>(), {n}, {stride_bytes}, data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

// ---- generate: the realisations of models/realisation_sampler.h, as `granforce generate` writes them.
std::vector<WallForceField> generate(const std::string& name, const WallForceField* like, const std::string& like_name,
                                     std::optional<double> lx, std::optional<double> ly, double r_max,
                                     double radius_ratio, std::uint64_t seed, int realisations, bool same_layout,
                                     const std::map<std::string, std::string>& params,
                                     std::vector<std::string>& warnings) {
  const GeneratorEntry& entry = find_generator(name);
  GeneratorOptions options;
  for (const auto& [k, v] : params) options.set(k, v);
  const auto generator = make_generator(name, options);
  if (realisations < 1) throw InputError("--realisations: must be >= 1, got " + std::to_string(realisations));
  if (entry.needs_layout_forces && !like)
    throw InputError("--like: generator '" + name + "' reads the layout's forces, so it needs --like FILE");
  if (!like && (!lx || !ly))
    throw InputError("--lx/--ly: give the wall size (--lx, --ly, --r-max, --radius-ratio) or --like FILE");
  RealisationPlan plan;
  plan.seed = seed;
  plan.count = realisations;
  plan.same_layout = same_layout;
  if (like) {
    plan.like = like;
    plan.like_name = like_name;
  } else {
    plan.rsa.lx = *lx;
    plan.rsa.ly = *ly;
    plan.rsa.r_max = r_max;
    plan.rsa.radius_ratio = radius_ratio;
  }
  plan.generator_name = name;
  RealisationSampler sampler(*generator, plan);
  std::vector<WallForceField> out;
  py::gil_scoped_release release;
  for (int k = 0; k < realisations; ++k) {
    RsaStatistics st;
    WallForceField field = sampler.sample(k, &st);
    // One warning per layout drawn (with same_layout, the first only).
    if (!st.saturated && (k == 0 || !same_layout))
      warnings.push_back("RSA layout not saturated after " + std::to_string(st.levels) + " splits (live area " +
                         std::to_string(st.live_area) + ")");
    out.push_back(std::move(field));
  }
  return out;
}

// ---- fit: cli/cmd_fit.cc's checks and its two fits (the model, and the companion q-model).
py::dict fit_pdf(const std::vector<std::vector<double>>& per_file, const std::string& model, const std::string& method,
                 bool eliminate, const std::string& normalise, double bin_width, double min_count, int restarts,
                 int bootstrap, std::uint64_t seed, bool allow_unstable) {
  fit::PdfFitOptions o;
  o.model = fit::parse_pdf_model(model);
  o.method = fit::parse_fit_method(method);
  o.eliminate = eliminate;
  o.bin_width = bin_width;
  o.min_count = min_count;
  o.restarts = restarts;
  o.bootstrap = bootstrap;
  o.seed = seed;
  if (normalise != "per-file" && normalise != "pooled")
    throw InputError("--normalise: '" + normalise + "' is not one of per-file, pooled");
  if (bin_width <= 0) throw InputError("--bin-width: must be positive");
  if (restarts < 1) throw InputError("--restarts: must be at least 1");
  if (bootstrap < 0) throw InputError("--bootstrap: must not be negative");
  Json j;
  bool trustworthy = true;
  {
    py::gil_scoped_release release;
    std::vector<double> forces;
    for (const auto& f : per_file) {
      const std::vector<double> fw = normalise == "per-file" ? fit::normalise_by_mean(f) : f;
      forces.insert(forces.end(), fw.begin(), fw.end());
    }
    forces = fit::normalise_by_mean(forces);
    const fit::PdfFit result = fit::fit_force_pdf(forces, o);
    fit::PdfFitOptions qo = o;
    qo.model = fit::PdfModel::qmodel;
    qo.eliminate = false;
    qo.bootstrap = 0;
    const fit::PdfFit qmodel = o.model == fit::PdfModel::qmodel ? result : fit::fit_force_pdf(forces, qo);
    j["normalise"] = normalise;
    j["fit"] = fit::to_json(result);
    j["parameters"] = j["fit"]["parameters"];
    j["qmodel"] = fit::to_json(qmodel);
    trustworthy = result.trustworthy();
  }
  if (!trustworthy && !allow_unstable)
    throw NumericalError("the fit is not trustworthy (see warnings); pass allow_unstable=True to accept it");
  return to_python(j);
}

// ---- analyze: the options of cli/cmd_analyze.cc, the same two library calls, the one serialiser.
py::dict analyze(const std::vector<WallForceField>& walls, const std::vector<std::string>& names, double r_min,
                 double r_max, double r_step, double alpha, const std::string& cells, long max_cells_per_wall,
                 int bootstrap, double n_min, const std::string& null, int ensemble, std::uint64_t seed,
                 double corr_bin, double corr_max, int threads) {
  if (threads > 0) omp_set_num_threads(threads);
  AnalysisOptions opt;
  opt.cells.r_min = r_min;
  opt.cells.r_max = r_max;
  opt.cells.r_step = r_step;
  opt.cells.cells = parse_cell_estimator(cells);
  opt.cells.max_cells_per_wall = max_cells_per_wall;
  opt.alpha = alpha;
  opt.bootstrap = bootstrap;
  opt.n_min = n_min;
  opt.seed = seed;
  opt.interval_model = interval_model_factory();
  if (!null.empty()) opt.nulls = parse_null_list(null);
  opt.ensemble = ensemble;
  CorrelationOptions copt;
  copt.corr_bin = corr_bin;
  copt.corr_max = corr_max;
  copt.r_max_cells = r_max;
  Json j;
  {
    py::gil_scoped_release release;
    const CellAnalysis res = analyse_pressure_cells(walls, opt);
    const auto corr = correlation_function(walls, copt);
    j = analysis_to_json(walls, names, opt, null, copt, res, corr);
  }
  return to_python(j);
}

// ---- design_cell: cli/cmd_design_cell.cc's model walls (realisation k: layout from stream 2k,
// forces from stream 2k+1 of the seed) or the given walls, design_cell, the one serialiser.
py::dict design(const std::vector<WallForceField>& given, const std::vector<std::string>& names,
                const std::string& model, const std::vector<std::string>& params, double lx, double ly,
                double radius_ratio, int realisations, double tolerance, double confidence, double r_min, double r_max,
                double r_step, const std::string& cells, long max_cells_per_wall, int bootstrap, double n_min,
                double max_wall_fraction,
                std::uint64_t seed) {
  const int sources = !given.empty() + !model.empty();
  if (sources != 1) throw InputError("give exactly one of: wall files, --from DIR, --model NAME");
  DesignOptions opt;
  opt.tolerance = tolerance;
  opt.confidence = confidence;
  opt.cells.r_min = r_min;
  opt.cells.r_max = r_max;
  opt.cells.r_step = r_step;
  opt.cells.cells = parse_cell_estimator(cells);
  opt.cells.max_cells_per_wall = max_cells_per_wall;
  opt.bootstrap = bootstrap;
  opt.n_min = n_min;
  opt.max_wall_fraction = max_wall_fraction;
  opt.seed = seed;
  opt.interval_model = interval_model_factory();
  std::vector<WallForceField> model_walls;
  std::unique_ptr<ForceFieldGenerator> gen;
  if (!model.empty()) {
    GeneratorOptions options;
    for (const auto& kv : params) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos) throw InputError("--param " + kv + ": expected KEY=VALUE");
      options.set(kv.substr(0, eq), kv.substr(eq + 1));
    }
    if (find_generator(model).needs_layout_forces)
      throw InputError("--model " + model + " needs a measured field; use --from or files");
    gen = make_generator(model, options);
  }
  Json j;
  {
    py::gil_scoped_release release;
    if (gen) {
      RsaOptions rsa;
      rsa.lx = lx;
      rsa.ly = ly;
      rsa.radius_ratio = radius_ratio;
      for (int k = 0; k < realisations; ++k) {
        Rng lrng = make_stream(seed, 2 * static_cast<std::uint64_t>(k));
        Rng frng = make_stream(seed, 2 * static_cast<std::uint64_t>(k) + 1);
        model_walls.push_back(gen->sample(rsa_layout(rsa, lrng), frng));
      }
    }
    const CellDesign d = design_cell(gen ? model_walls : given, opt);
    const Json inputs = gen ? Json{{"model", model},
                                   {"params", params},
                                   {"lx", lx},
                                   {"ly", ly},
                                   {"radius_ratio", radius_ratio},
                                   {"realisations", realisations}}
                            : Json(names);
    j = design_to_json(inputs, opt, d);
  }
  return to_python(j);
}

// ---- make_packing: dem::make_packing with the options of `granforce dem`.
py::dict make_packing(const dem::DemOptions& opt_in, bool progress) {
  dem::DemOptions opt = opt_in;
  opt.progress = progress;
  const dem::RunPlan plan = dem::plan_run(opt);  // validated and resolved once, as `granforce dem`
  dem::DemResult res;
  {
    py::gil_scoped_release release;
    dem::ProgressFn fn;
    if (progress) fn = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    res = dem::make_packing(plan, fn);
  }
  // The summary's keys as dem/packing_dir.h writes them for `granforce dem`.
  Json summary = summary_head("dem");
  summary["inputs"] = dem::packing_key(plan.opt);
  summary["resolved_law"] = {{"law", res.packing.law.law},
                             {"k", res.packing.law.k},
                             {"k2", res.packing.law.k2},
                             {"gamma", res.packing.law.gamma}};
  summary["results"] = dem::stats_to_json(res.stats);
  py::dict walls;  // a periodic (xy) slab has walls only at z0 and z1
  for (int w = plan.opt.periodic_xy ? 4 : 0; w < 6; ++w)
    walls[py::str(dem::kWallNames[w])] = py::cast(std::move(res.walls[w]));
  py::dict out;
  out["walls"] = walls;
  out["summary"] = to_python(summary);
  return out;
}

}  // namespace
}  // namespace granforce::python

PYBIND11_MODULE(_core, m) {
  using namespace granforce;
  using namespace granforce::python;
  m.doc() = "granforce's C++ library (use the package granforce, not this module)";
  m.attr("version") = GRANFORCE_VERSION;

  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<NumericalError> numerical_error(m, "NumericalError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const NumericalError& e) {
      numerical_error(e.what());
    }
  });

  py::class_<WallForceField>(m, "WallForceField",
                             "The contacts on one flat wall: positions (x, y) in the wall's own coordinates, "
                             "particle radius and normal force per contact, the wall's extent and provenance.")
      .def(py::init(&make_field), py::kw_only(), py::arg("x"), py::arg("y"), py::arg("radius"), py::arg("force"),
           py::arg("lx"), py::arg("ly"), py::arg("r_max"), py::arg("periodic") = false,
           py::arg("metadata") = py::dict(),
           "A field from arrays (copied once into the library's storage; validated as a CSV is).")
      .def_property_readonly(
          "x",
          [](const py::object& self) {
            const auto& f = self.cast<const WallForceField&>();
            return view(self, f.positions.data(), f.size(), 2 * sizeof(double));
          },
          "contact x (read-only view, no copy)")
      .def_property_readonly(
          "y",
          [](const py::object& self) {
            const auto& f = self.cast<const WallForceField&>();
            return view(self, f.positions.data() + 1, f.size(), 2 * sizeof(double));
          },
          "contact y (read-only view, no copy)")
      .def_property_readonly(
          "radius",
          [](const py::object& self) {
            const auto& f = self.cast<const WallForceField&>();
            return view(self, f.radii.data(), f.size(), sizeof(double));
          },
          "radius of the particle making each contact (read-only view, no copy)")
      .def_property_readonly(
          "force",
          [](const py::object& self) {
            const auto& f = self.cast<const WallForceField&>();
            return view(self, f.forces.data(), f.size(), sizeof(double));
          },
          "normal contact force (read-only view, no copy)")
      .def_property_readonly("lx", [](const WallForceField& f) { return f.wall.lx; })
      .def_property_readonly("ly", [](const WallForceField& f) { return f.wall.ly; })
      .def_property_readonly("r_max", [](const WallForceField& f) { return f.wall.r_max; })
      .def_property_readonly("periodic", [](const WallForceField& f) { return f.wall.periodic; })
      .def_property_readonly("metadata", &field_metadata, "source, seed and every other parameter (a copy)")
      .def("__len__", [](const WallForceField& f) { return f.size(); })
      .def("__repr__", [](const WallForceField& f) {
        return "<granforce.WallForceField " + std::to_string(f.size()) + " contacts, " + std::to_string(f.wall.lx) +
               " x " + std::to_string(f.wall.ly) + ", r_max " + std::to_string(f.wall.r_max) + ", source " +
               f.provenance.source + ">";
      });

  m.def("read_field", &read_field_csv, py::arg("path"), "Read a wall force field CSV (the CLI's reader).");
  m.def("write_field", &write_field_csv, py::arg("path"), py::arg("field"),
        "Write a wall force field CSV atomically (17 significant digits: exact round trip).");
  m.def(
      "format_field",
      [](const WallForceField& f) {
        std::ostringstream s;
        format_field_csv(s, f);
        return s.str();
      },
      py::arg("field"), "The CSV text of a field.");

  m.def("generate", [](const std::string& name, const WallForceField* like, const std::string& like_name,
                       std::optional<double> lx, std::optional<double> ly, double r_max, double radius_ratio,
                       std::uint64_t seed, int realisations, bool same_layout,
                       const std::map<std::string, std::string>& params) {
    std::vector<std::string> warnings;
    auto out =
        generate(name, like, like_name, lx, ly, r_max, radius_ratio, seed, realisations, same_layout, params, warnings);
    for (const auto& w : warnings)
      if (PyErr_WarnEx(PyExc_RuntimeWarning, w.c_str(), 1) != 0) throw py::error_already_set();
    return out;
  });
  m.def("fit", &fit_pdf);
  m.def("analyze", &analyze);
  m.def("design_cell", &design);

  py::class_<dem::DemOptions>(m, "DemOptions")
      .def(py::init<>())
      .def_readwrite("particles", &dem::DemOptions::particles)
      .def_readwrite("volume_fraction", &dem::DemOptions::volume_fraction)
      .def_readwrite("radius_ratio", &dem::DemOptions::radius_ratio)
      .def_readwrite("r_max", &dem::DemOptions::r_max)
      .def_property(
          "law", [](const dem::DemOptions& o) { return o.law.law; },
          [](dem::DemOptions& o, const std::string& v) { o.law.law = v; })
      .def_property(
          "kn", [](const dem::DemOptions& o) { return o.law.k; }, [](dem::DemOptions& o, double v) { o.law.k = v; })
      .def_property(
          "k2", [](const dem::DemOptions& o) { return o.law.k2; }, [](dem::DemOptions& o, double v) { o.law.k2 = v; })
      .def_property(
          "gamma", [](const dem::DemOptions& o) { return o.law.gamma; },
          [](dem::DemOptions& o, double v) { o.law.gamma = v; })
      .def_property(
          "restitution", [](const dem::DemOptions& o) { return o.law.restitution; },
          [](dem::DemOptions& o, double v) { o.law.restitution = v; })
      .def_readwrite("protocol", &dem::DemOptions::protocol)
      .def_readwrite("pressure", &dem::DemOptions::pressure)
      .def_readwrite("relax", &dem::DemOptions::relax)
      .def_readwrite("seed", &dem::DemOptions::seed)
      .def_readwrite("threads", &dem::DemOptions::threads)
      .def_readwrite("epsilon", &dem::DemOptions::epsilon)
      .def_readwrite("residual", &dem::DemOptions::residual)
      .def_readwrite("dt", &dem::DemOptions::dt)
      .def_readwrite("dt_fraction", &dem::DemOptions::dt_fraction)
      .def_readwrite("allow_unstable", &dem::DemOptions::allow_unstable)
      .def_readwrite("skin", &dem::DemOptions::skin)
      .def_readwrite("growth_steps", &dem::DemOptions::growth_steps)
      .def_readwrite("wall_speed", &dem::DemOptions::wall_speed)
      .def_readwrite("max_steps", &dem::DemOptions::max_steps);
  m.def("make_packing", &make_packing, py::arg("options"), py::arg("progress") = false);
  m.def("set_threads", [](int threads) {
    if (threads > 0) omp_set_num_threads(threads);
  });
}
