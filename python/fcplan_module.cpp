// The Python module `fcplan`: a thin layer over plan_scene and the io library, as the command line
// is. Arrays in and out as numpy float64; the library's errors become ValueError with the same
// message; the GIL is released while the library plans or evaluates.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fcplan/core/error.hpp"
#include "fcplan/io/cloud_io.hpp"
#include "fcplan/io/config_file.hpp"
#include "fcplan/io/sortie_files.hpp"
#include "fcplan/io/plan_folder.hpp"
#include "fcplan/io/trajectory_files.hpp"
#include "fcplan/pipeline/plan_scene.hpp"

namespace py = pybind11;
using namespace fcplan;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Rows of `columns` doubles from `fill(row, out)`.
template <class F>
Array rows(std::size_t n, std::size_t columns, F fill) {
  Array a({n, columns});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < n; ++i) fill(i, &m(static_cast<py::ssize_t>(i), 0));
  return a;
}

std::vector<Vec3> points_of(const Array& points, const char* what) {
  if (points.ndim() != 2 || points.shape(1) != 3) {
    std::string shape;
    for (py::ssize_t d = 0; d < points.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(points.shape(d));
    throw InputError(std::string(what) + ": expected an (N, 3) array of x, y, z, got shape (" + shape + ")");
  }
  auto p = points.unchecked<2>();
  std::vector<Vec3> out(static_cast<std::size_t>(p.shape(0)));
  for (py::ssize_t i = 0; i < p.shape(0); ++i) out[static_cast<std::size_t>(i)] = Vec3(p(i, 0), p(i, 1), p(i, 2));
  return out;
}

// A Python value as the text a `--set key=value` takes.
std::string setting_text(const py::handle& value) {
  if (value.is_none()) return "null";
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value) || py::isinstance<py::array>(value)) {
    std::string out = "[";
    for (const py::handle item : value) out += (out.size() > 1 ? ", " : "") + setting_text(item);
    return out + "]";
  }
  return py::repr(value).cast<std::string>();
}

// A config dict ({"viewpoints": {"distance_m": 6, "advanced": {...}}, "seed": 2}) as key=value
// settings; the keys are checked by the same reader as the command line's --set.
void flatten(const py::dict& d, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& [k, v] : d) {
    const std::string key = prefix + py::str(k).cast<std::string>();
    if (py::isinstance<py::dict>(v)) flatten(v.cast<py::dict>(), key + ".", out);
    else out.push_back(key + "=" + setting_text(v));
  }
}

PlannerConfig config_of(const py::object& config) {
  PlannerConfig c;
  if (config.is_none()) return c;
  if (py::isinstance<py::dict>(config)) {
    std::vector<std::string> settings;
    flatten(config.cast<py::dict>(), "", settings);
    for (const auto& s : settings) io::apply_override(c, s);
  } else {
    io::apply_config_file(c, py::str(py::module_::import("os").attr("fspath")(config)).cast<std::string>());
  }
  c.validate();
  return c;
}

py::object json_to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// A plan and what it was made from, for Plan.write.
struct PyPlan {
  SurfaceCloud cloud;
  io::PlanSource source;
  ScenePlan scene;

  Array viewpoints() const {
    const auto& v = scene.plan.viewpoints.viewpoints;
    return rows(v.size(), 6, [&](std::size_t i, double* r) {
      const Pose p = scene.frame.to_input(v[i].pose);
      r[0] = p.position.x(), r[1] = p.position.y(), r[2] = p.position.z(), r[3] = p.pitch_rad, r[4] = p.yaw_rad;
      r[5] = v[i].subspace;
    });
  }
  Array path() const {
    const auto& w = scene.plan.path().waypoints;
    return rows(w.size(), 6, [&](std::size_t i, double* r) {
      const Pose p = scene.frame.to_input(w[i].pose);
      r[0] = p.position.x(), r[1] = p.position.y(), r[2] = p.position.z(), r[3] = p.pitch_rad, r[4] = p.yaw_rad;
      r[5] = w[i].viewpoint;
    });
  }
  Array trajectory() const {
    std::vector<io::TrajectorySample> s;
    if (scene.plan.trajectory) s = io::trajectory_csv_samples(scene.plan.trajectory->samples);
    return rows(s.size(), 9, [&](std::size_t i, double* r) {
      const Pose p = scene.frame.to_input(s[i].pose);
      r[0] = s[i].t_s, r[1] = p.position.x(), r[2] = p.position.y(), r[3] = p.position.z(), r[4] = p.pitch_rad,
      r[5] = p.yaw_rad, r[6] = s[i].velocity_mps.x(), r[7] = s[i].velocity_mps.y(), r[8] = s[i].velocity_mps.z();
    });
  }
  py::object report() const { return json_to_python(io::plan_report(scene, cloud.points.size(), source)); }
  std::vector<std::string> violations() const { return io::plan_violations(scene.plan); }
  py::object sorties() const {
    if (!scene.plan.sorties) return py::none();
    return json_to_python(io::sorties_json(*scene.plan.sorties, scene.config, scene.frame));
  }
  std::string write(const std::string& dir, bool view) const {
    const io::PlanFolderResult r = io::write_plan_folder(dir, cloud, scene, source, {view, {}});
    return r.dir.string();
  }
};

Array read_cloud(const std::string& path, double scale, double mesh_spacing_m) {
  io::ReadOptions o;
  o.scale = scale;
  o.mesh_spacing_m = mesh_spacing_m;
  io::CloudReadResult r;
  {
    py::gil_scoped_release release;
    r = io::read_cloud(path, o);
  }
  for (const auto& w : r.warnings) PyErr_WarnEx(PyExc_UserWarning, (path + ": " + w).c_str(), 1);
  const auto& p = r.cloud.points;
  return rows(p.size(), 3, [&](std::size_t i, double* row) {
    const Vec3 q = p[i] + r.cloud.offset_m;
    row[0] = q.x(), row[1] = q.y(), row[2] = q.z();
  });
}

std::unique_ptr<PyPlan> plan(const Array& points, const py::object& config, bool trajectory, bool evaluate,
                             const py::object& eval_points, const std::string& name) {
  auto out = std::make_unique<PyPlan>();
  const PlannerConfig c = config_of(config);
  io::CloudReadResult read = io::cloud_from_points(points_of(points, "points"), name);
  for (const auto& w : read.warnings) PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1);
  out->cloud = std::move(read.cloud);
  out->source.path = name;
  out->source.from_file = false;
  out->source.format = read.format;
  out->source.dropped = read.dropped;
  out->source.warnings = read.warnings;
  SceneOptions options;
  options.trajectory = trajectory;
  options.evaluate = evaluate;
  if (!eval_points.is_none()) {
    options.eval_cloud = io::cloud_from_points(points_of(eval_points.cast<Array>(), "eval_points"), "eval_points").cloud;
    out->source.eval_path = "eval_points";
  }
  {
    py::gil_scoped_release release;
    out->scene = plan_scene(out->cloud, c, options);
  }
  if (out->scene.shortfall) PyErr_WarnEx(PyExc_UserWarning, out->scene.shortfall->text().c_str(), 1);
  return out;
}

py::dict evaluate(const Array& points, const py::object& poses, const py::object& trajectory, const py::object& config) {
  const PlannerConfig c = config_of(config);
  const SurfaceCloud cloud = io::cloud_from_points(points_of(points, "points"), "points").cloud;
  std::vector<Pose> viewpoints;
  std::vector<TimedPose> samples;
  const auto table = [](const py::object& o, py::ssize_t columns, const char* what) {
    const Array a = o.cast<Array>();
    if (a.ndim() != 2 || a.shape(1) != columns)
      throw InputError(std::string(what) + ": expected an (N, " + std::to_string(columns) + ") array");
    return a;
  };
  if (!poses.is_none()) {
    const Array a = table(poses, 5, "poses (x, y, z, pitch, yaw)");
    auto m = a.unchecked<2>();
    for (py::ssize_t i = 0; i < m.shape(0); ++i) viewpoints.push_back({Vec3(m(i, 0), m(i, 1), m(i, 2)), m(i, 3), m(i, 4)});
  }
  if (!trajectory.is_none()) {
    const Array a = table(trajectory, 6, "trajectory (t, x, y, z, pitch, yaw)");
    auto m = a.unchecked<2>();
    for (py::ssize_t i = 0; i < m.shape(0); ++i)
      samples.push_back({m(i, 0), {Vec3(m(i, 1), m(i, 2), m(i, 3)), m(i, 4), m(i, 5)}});
  }
  eval::Metrics m;
  {
    py::gil_scoped_release release;
    m = evaluate_scene(cloud, samples, viewpoints, c);
  }
  py::dict d;
  const auto put = [&](const char* key, const auto& v) { d[key] = v ? py::cast(*v) : py::none(); };
  put("trajectory_coverage", m.trajectory_coverage);
  put("viewpoint_coverage", m.viewpoint_coverage);
  put("path_length_m", m.path_length_m);
  put("execution_time_s", m.execution_time_s);
  put("min_clearance_m", m.min_clearance_m);
  put("unsafe_samples", m.unsafe_samples);
  d["cloud_points"] = m.cloud_points;
  d["coverage_poses"] = m.coverage_poses;
  return d;
}

}  // namespace

PYBIND11_MODULE(fcplan, m) {
  m.doc() = "FC-Planner: fast aerial coverage planning of 3D structures from a point cloud";
  m.attr("__version__") = FCPLAN_VERSION;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const fcplan::Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<PyPlan>(m, "Plan", "A plan: numpy arrays in the input cloud's frame, the report, write()")
      .def_property_readonly("viewpoints", &PyPlan::viewpoints, "(V, 6) x, y, z, pitch, yaw, subspace in flight order")
      .def_property_readonly("path", &PyPlan::path, "(W, 6) x, y, z, pitch, yaw, viewpoint (-1 = pass-through)")
      .def_property_readonly("trajectory", &PyPlan::trajectory, "(T, 9) t, x, y, z, pitch, yaw, vx, vy, vz every 0.1 s")
      .def_property_readonly("photos", [](const PyPlan&) { return py::none(); },
                             "the photo schedule: None until the planner makes one")
      .def_property_readonly("report", &PyPlan::report, "report.json as a dict")
      .def_property_readonly("violations", &PyPlan::violations,
                             "the trajectory's limit violations, and each sortie's (empty: none)")
      .def_property_readonly("sorties", &PyPlan::sorties,
                             "sorties.json as a dict with mission.flight_budget_s or mission.drones, else None")
      .def("write", &PyPlan::write, py::arg("dir"), py::arg("view") = true,
           "Writes the plan folder (as `fcplan plan` does); returns where it went (<dir>-rejected when the "
           "trajectory breaks a limit)");

  m.def("read_cloud", &read_cloud, py::arg("path"), py::arg("scale") = 1.0, py::arg("mesh_spacing_m") = 0.2,
        "Reads a cloud or mesh file (PCD, PLY, XYZ/TXT/CSV, OBJ, STL, ...) into an (N, 3) float64 array");
  m.def("plan", &plan, py::arg("points"), py::arg("config") = py::none(), py::kw_only(), py::arg("trajectory") = true,
        py::arg("evaluate") = true, py::arg("eval_points") = py::none(), py::arg("name") = "array",
        "Plans a coverage flight for an (N, 3) cloud; config: a dict of sections or a YAML file's path");
  m.def("evaluate", &evaluate, py::arg("points"), py::arg("poses") = py::none(), py::kw_only(),
        py::arg("trajectory") = py::none(), py::arg("config") = py::none(),
        "The coverage metric (BENCHMARK.md) of (N, 5) viewpoint poses and/or an (N, 6) trajectory t, x, y, z, pitch, yaw");
}
