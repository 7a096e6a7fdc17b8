#pragma once
// clearance.view (view.cpp).
#include <pybind11/pybind11.h>

namespace clearance::python {

void bind_view(pybind11::module_& m);

}  // namespace clearance::python
