// signed_distance_batch: one call for N pairs given as rows of float64
// arrays, looping in C++ with the GIL released.
//
// Row layouts (metres, world frame):
//   sphere     [x y z r]                                   4 values
//   capsule    [px py pz qx qy qz r]                       7 values
//   box        [cx cy cz, R row-major (9), hx hy hz]       15 values
//   halfspace  [nx ny nz offset]                           4 values
// Each row is turned into the shape by its constructor (the same validation
// as Sphere(...) etc. from Python) and passed to the typed kernel, so row i
// gives bit for bit what signed_distance(a_i, b_i) gives.

#include <stdexcept>
#include <string>
#include <type_traits>

#include "bindings.h"
#include "clearance/kernels/signed_distance.h"

namespace clearance::python {
namespace {

enum class Kind { kSphere, kCapsule, kBox, kHalfspace };

Kind parse_kind(const std::string& name, const char* field) {
  if (name == "sphere") return Kind::kSphere;
  if (name == "capsule") return Kind::kCapsule;
  if (name == "box") return Kind::kBox;
  if (name == "halfspace") return Kind::kHalfspace;
  throw std::invalid_argument(std::string("signed_distance_batch: ") + field + " is '" + name +
                              "', expected 'sphere', 'capsule', 'box' or 'halfspace'");
}

py::ssize_t row_length(Kind kind) {
  switch (kind) {
    case Kind::kSphere:
      return 4;
    case Kind::kCapsule:
      return 7;
    case Kind::kBox:
      return 15;
    case Kind::kHalfspace:
      return 4;
  }
  return 0;
}

const char* kind_name(Kind kind) {
  switch (kind) {
    case Kind::kSphere:
      return "sphere";
    case Kind::kCapsule:
      return "capsule";
    case Kind::kBox:
      return "box";
    case Kind::kHalfspace:
      return "halfspace";
  }
  return "?";
}

// Shapes from rows; the constructors validate and throw naming the field.
template <class S>
S from_row(const double* r);
template <>
Sphere from_row<Sphere>(const double* r) {
  return Sphere(Eigen::Vector3d(r[0], r[1], r[2]), r[3]);
}
template <>
Capsule from_row<Capsule>(const double* r) {
  return Capsule(Eigen::Vector3d(r[0], r[1], r[2]), Eigen::Vector3d(r[3], r[4], r[5]), r[6]);
}
template <>
Box from_row<Box>(const double* r) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(r[0], r[1], r[2]);
  Eigen::Matrix3d R;
  R << r[3], r[4], r[5], r[6], r[7], r[8], r[9], r[10], r[11];
  X.linear() = R;
  return Box(X, Eigen::Vector3d(r[12], r[13], r[14]));
}
template <>
Halfspace from_row<Halfspace>(const double* r) {
  return Halfspace(Eigen::Vector3d(r[0], r[1], r[2]), r[3]);
}

// Where the loop stopped on an invalid row.
struct RowError {
  bool failed = false;
  char side = 'A';
  py::ssize_t row = -1;
  std::string message;
};

struct Outputs {
  double* distance;
  double* p_WA;
  double* p_WB;
  double* n_AB_W;
};

// The loop for one pair type. A stride of 0 broadcasts that side's single row
// (its shape is then built once).
template <class A, class B>
void run(const double* rows_a, py::ssize_t stride_a, const double* rows_b, py::ssize_t stride_b, py::ssize_t n,
         const Outputs& out, RowError& error) noexcept {
  static_assert(!(std::is_same_v<A, Halfspace> && std::is_same_v<B, Halfspace>), "no half-space pair kernel");
  A a;
  B b;
  char side = 'A';
  py::ssize_t i = 0;
  try {
    if (stride_a == 0) a = from_row<A>(rows_a);
    side = 'B';
    if (stride_b == 0) b = from_row<B>(rows_b);
    for (; i < n; ++i) {
      side = 'A';
      if (stride_a != 0) a = from_row<A>(rows_a + i * stride_a);
      side = 'B';
      if (stride_b != 0) b = from_row<B>(rows_b + i * stride_b);
      const SignedDistanceResult r = signed_distance(a, b);
      out.distance[i] = r.distance;
      for (int k = 0; k < 3; ++k) {
        out.p_WA[3 * i + k] = r.p_WA[k];
        out.p_WB[3 * i + k] = r.p_WB[k];
        out.n_AB_W[3 * i + k] = r.n_AB_W[k];
      }
    }
  } catch (const std::exception& e) {
    error.failed = true;
    error.side = side;
    error.row = ((side == 'A' ? stride_a : stride_b) == 0) ? 0 : i;
    error.message = e.what();
  }
}

template <class A>
void run_b(Kind kind_b, const double* rows_a, py::ssize_t stride_a, const double* rows_b, py::ssize_t stride_b,
           py::ssize_t n, const Outputs& out, RowError& error) noexcept {
  switch (kind_b) {
    case Kind::kSphere:
      run<A, Sphere>(rows_a, stride_a, rows_b, stride_b, n, out, error);
      break;
    case Kind::kCapsule:
      run<A, Capsule>(rows_a, stride_a, rows_b, stride_b, n, out, error);
      break;
    case Kind::kBox:
      run<A, Box>(rows_a, stride_a, rows_b, stride_b, n, out, error);
      break;
    case Kind::kHalfspace:
      if constexpr (!std::is_same_v<A, Halfspace>) run<A, Halfspace>(rows_a, stride_a, rows_b, stride_b, n, out, error);
      break;
  }
}

// Rows of one side as a C-contiguous (rows, k) array; a 1-D array of k
// values is one row.
py::array_t<double, py::array::c_style | py::array::forcecast> side_rows(const py::handle& object, Kind kind,
                                                                         const char* field) {
  auto array = as_float_array(object, std::string("signed_distance_batch: ") + field);
  const py::ssize_t k = row_length(kind);
  if (array.ndim() == 1 && array.shape(0) == k) {
    array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array.reshape({py::ssize_t{1}, k}));
  }
  if (array.ndim() != 2 || array.shape(1) != k) {
    throw std::invalid_argument(std::string("signed_distance_batch: ") + field + " must be N x " + std::to_string(k) +
                                " for kind '" + kind_name(kind) + "', got shape " + shape_text(array));
  }
  return array;
}

py::dict signed_distance_batch(const std::string& kind_a_name, const py::object& A, const std::string& kind_b_name,
                               const py::object& B) {
  const Kind kind_a = parse_kind(kind_a_name, "kind_a");
  const Kind kind_b = parse_kind(kind_b_name, "kind_b");
  if (kind_a == Kind::kHalfspace && kind_b == Kind::kHalfspace) {
    throw std::invalid_argument("signed_distance_batch: two half-spaces have no finite signed distance");
  }
  const auto rows_a = side_rows(A, kind_a, "A");
  const auto rows_b = side_rows(B, kind_b, "B");
  const py::ssize_t na = rows_a.shape(0);
  const py::ssize_t nb = rows_b.shape(0);
  if (na != nb && na != 1 && nb != 1) {
    throw std::invalid_argument("signed_distance_batch: A has " + std::to_string(na) + " rows and B " +
                                std::to_string(nb) + "; they must match, or one of them must have 1 row");
  }
  const py::ssize_t n = (na == 1 || nb == 1) ? std::max(na, nb) : na;
  const py::ssize_t stride_a = na == 1 && n != 1 ? 0 : row_length(kind_a);
  const py::ssize_t stride_b = nb == 1 && n != 1 ? 0 : row_length(kind_b);

  py::array_t<double> distance(n);
  py::array_t<double> p_WA({n, py::ssize_t{3}});
  py::array_t<double> p_WB({n, py::ssize_t{3}});
  py::array_t<double> n_AB_W({n, py::ssize_t{3}});
  const Outputs out{distance.mutable_data(), p_WA.mutable_data(), p_WB.mutable_data(), n_AB_W.mutable_data()};
  const double* a = rows_a.data();
  const double* b = rows_b.data();
  RowError error;
  {
    py::gil_scoped_release release;
    switch (kind_a) {
      case Kind::kSphere:
        run_b<Sphere>(kind_b, a, stride_a, b, stride_b, n, out, error);
        break;
      case Kind::kCapsule:
        run_b<Capsule>(kind_b, a, stride_a, b, stride_b, n, out, error);
        break;
      case Kind::kBox:
        run_b<Box>(kind_b, a, stride_a, b, stride_b, n, out, error);
        break;
      case Kind::kHalfspace:
        run_b<Halfspace>(kind_b, a, stride_a, b, stride_b, n, out, error);
        break;
    }
  }
  if (error.failed) {
    throw std::invalid_argument("signed_distance_batch: " + std::string(1, error.side) + " row " +
                                std::to_string(error.row) + " (" + kind_name(error.side == 'A' ? kind_a : kind_b) +
                                "): " + error.message);
  }
  py::dict result;
  result["distance"] = distance;
  result["p_WA"] = p_WA;
  result["p_WB"] = p_WB;
  result["n_AB_W"] = n_AB_W;
  return result;
}

}  // namespace

void bind_batch(py::module_& m) {
  m.def("signed_distance_batch", &signed_distance_batch, py::arg("kind_a"), py::arg("A"), py::arg("kind_b"),
        py::arg("B"),
        R"doc(Signed distance for N pairs at once (metres, world frame).

kind_a, kind_b: 'sphere' | 'capsule' | 'box' | 'halfspace' (not both 'halfspace').
A, B: float64 arrays of rows, N x k:
  sphere    [x y z r]                              k = 4
  capsule   [px py pz qx qy qz r]                  k = 7
  box       [cx cy cz, R row-major (9), hx hy hz]  k = 15
  halfspace [nx ny nz offset]                      k = 4
Either side may have a single row (1 x k, or k values), used for every row of the other.
Returns a dict of new arrays: 'distance' (N,), 'p_WA' (N, 3), 'p_WB' (N, 3), 'n_AB_W' (N, 3);
row i equals signed_distance(a_i, b_i) exactly. The loop runs without the GIL.
Raises ValueError naming the side, the row index and the field of an invalid row.)doc");
}

}  // namespace clearance::python
