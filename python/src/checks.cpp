// Independent engines for cross-checks: clearance.reference (the exact
// long-double reference, validation/reference.h) and clearance.fcl (FCL 0.7's
// unsigned GST_INDEP distance, adapters/fcl/fcl_adapter.h).

#include <stdexcept>

#include "bindings.h"
#include "clearance/adapters/fcl_adapter.h"
#include "clearance/kernels/signed_distance.h"
#include "clearance/validation/reference.h"

namespace clearance::python {
namespace {

// The reference's long-double answer rounded to double, as our result type.
SignedDistanceResult to_double(const validation::ReferenceResult& r) {
  SignedDistanceResult out;
  out.distance = static_cast<double>(r.distance);
  out.p_WA = r.p_WA.cast<double>();
  out.p_WB = r.p_WB.cast<double>();
  out.n_AB_W = r.n_AB_W.cast<double>();
  return out;
}

}  // namespace

void bind_checks(py::module_& m) {
  py::module_ reference = m.def_submodule(
      "reference",
      "The exact reference (validation/reference.h): written independently of the kernels, every input in long "
      "double, closest features by brute-force enumeration, depth by exhaustive separating axes. Slow; for "
      "cross-checks.");
  reference.def(
      "signed_distance",
      [](const Shape& a, const Shape& b) { return to_double(validation::reference_signed_distance(a, b)); },
      py::arg("a"), py::arg("b"),
      "Exact signed distance (rounded from long double to float64). On penetration the witnesses are "
      "informative only. ValueError for two half-spaces.");
  reference.def(
      "point_signed_distance",
      [](const Shape& s, const py::object& p) {
        const Eigen::Vector3d p_W = to_vector3(p, "p");
        return static_cast<double>(validation::reference_point_signed_distance(s, p_W.cast<long double>()));
      },
      py::arg("shape"), py::arg("p"), "Signed distance (m) from point p (W) to the shape's surface; < 0 inside.");

  py::module_ fcl = m.def_submodule(
      "fcl",
      "FCL 0.7 (Debian's libfcl) on the same shapes, for cross-checks. Only safe on SEPARATED pairs without "
      "half-spaces: FCL's distance on half-space pairs crashes or is wrong, and on overlapping shapes its "
      "unsigned value is -1 or unspecified (the signed solvers can crash or stall).");
  fcl.def(
      "distance",
      [](const Shape& a, const Shape& b, bool allow_overlap) {
        using fcl_adapter::Solver;
        if (!fcl_adapter::is_distance_supported(a, b, Solver::kIndep, false)) {
          throw std::invalid_argument("fcl.distance: FCL's distance is not supported for half-space pairs");
        }
        if (!allow_overlap && signed_distance(a, b).distance <= 0.0) {
          throw std::invalid_argument(
              "fcl.distance: the shapes touch or overlap; FCL's unsigned distance is only meaningful for separated "
              "pairs (pass allow_overlap=True for FCL's own value)");
        }
        fcl_adapter::FclPair pair(a, b);
        return pair.distance(Solver::kIndep, false);
      },
      py::arg("a"), py::arg("b"), py::arg("allow_overlap") = false,
      "FCL's unsigned distance (solver GST_INDEP, tolerance 1e-9) as a SignedDistanceResult: nearest points "
      "and the normal derived from them. ValueError for half-space pairs, and for touching or overlapping pairs "
      "(judged by clearance's own kernel) unless allow_overlap=True.");
  fcl.def(
      "collide", [](const Shape& a, const Shape& b) { return fcl_adapter::FclPair(a, b).collide(); }, py::arg("a"),
      py::arg("b"), "fcl::collide with a default request: True when FCL reports a contact (any pair).");
}

}  // namespace clearance::python
