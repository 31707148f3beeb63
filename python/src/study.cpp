// Studies (fleetform.sweep) are bound once the C++ study library is part of the build; until
// then the package's sweep() raises NotImplementedError (python/fleetform/_study.py).
#include "common.hpp"

namespace fleetform::python {

void bind_study(py::module_& m) {
  m.attr("HAVE_STUDY") = false;
}

}  // namespace fleetform::python
