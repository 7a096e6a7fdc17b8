// clearance.view(...): the browser pages of `clearance view` (web/cpp/scene_page.h).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "clearance/robot/srdf.h"
#include "clearance/robot/urdf_loader.h"
#include "scene_page.h"
#include "view.h"

namespace py = pybind11;

namespace clearance::python {
namespace {

std::string view(const std::string& source, const std::string& out, const std::optional<std::string>& srdf,
                 const std::vector<std::string>& package_paths, const std::optional<Eigen::VectorXd>& q,
                 const std::map<std::string, std::string>& arms, int samples, const std::optional<std::string>& scenario,
                 int max_frames, long max_mesh_triangles) {
  std::error_code ec;
  std::string html;
  if (std::filesystem::is_directory(source, ec)) {
    viewer::SimulationPageOptions options;
    options.max_frames = max_frames;
    options.max_mesh_triangles = max_mesh_triangles;
    html = viewer::run_directory_page(source, scenario.value_or(""), options);
  } else {
    RobotModel model = load_urdf(source, UrdfOptions{package_paths});
    if (srdf) model = apply_srdf(model, *srdf);
    MonitorOptions monitor_options;
    for (const auto& [name, root_link] : arms) monitor_options.arms.push_back(ArmSpec{name, root_link});
    viewer::RobotPageOptions options;
    options.urdf_path = source;
    options.package_paths = package_paths;
    options.samples_per_joint = samples;
    options.max_mesh_triangles = max_mesh_triangles;
    if (q) options.q = *q;
    html = viewer::robot_page(model, monitor_options, options);
  }
  viewer::write_page(out, html);
  return out;
}

}  // namespace

void bind_view(py::module_& m) {
  m.def("view", &view, py::arg("source"), py::arg("out"), py::arg("srdf") = std::nullopt,
        py::arg("package_paths") = std::vector<std::string>{}, py::arg("q") = std::nullopt,
        py::arg("arms") = std::map<std::string, std::string>{}, py::arg("samples") = 17,
        py::arg("scenario") = std::nullopt, py::arg("max_frames") = 400,
        py::arg("max_mesh_triangles") = viewer::kDefaultMaxMeshTriangles,
        "Writes one self-contained HTML page (three.js, opens from file://, fetches nothing) and returns its path.\n\n"
        "source: a URDF (the robot page: every collision primitive over its collision mesh, joint sliders and the\n"
        "monitor's closest pair of each class for the configurations the sliders offer, one joint at a time from q,\n"
        "rad or m, default the home configuration; srdf, package_paths and arms={name: root_link} as for\n"
        "clearance.load_urdf and the Monitor) or a run directory of `clearance simulate` (the simulation page:\n"
        "timeline, closest pairs, paths and clearance plot; scenario overrides the file summary.json names).\n"
        "Raises ValueError naming the file or field (no trajectory.csv, q of the wrong size, ...).");
  m.attr("viewer_available") = viewer::bundle_available();
}

}  // namespace clearance::python
