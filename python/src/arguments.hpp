#pragma once
// Checks of the arguments Python code passes in: each takes the argument as Python gave it and
// either returns it as C++ wants it or raises TypeError / ValueError naming the argument and what
// it must be. pybind11's own conversions would truncate (seed=1.7 -> 1), accept bools as numbers
// and report a mismatch as "incompatible function arguments" with every overload.
#include <cstdint>
#include <string>

#include "common.hpp"

namespace fleetform::python {

/// Looks up the Python types the checks use (numbers.Real, numpy.bool_); called once when the
/// module is imported, so that no check imports a module while other threads wait for the GIL.
void init_argument_checks();

/// How a value appears in an error message: its repr (shortened) and its type, "1.7 (float)".
std::string describe(py::handle value);

/// True for a real number: int, float, NumPy integer or floating scalars, fractions; not bool (nor
/// numpy.bool_), str, complex or an array.
bool is_real_number(py::handle value);

/// `value` as an integer in [min, max]: an int or anything with __index__ (NumPy integers).
/// @throws py::type_error for a bool, a float (even 2.0) or a non-number, naming `what`;
///         py::value_error outside [min, max].
long long integer_argument(py::handle value, const std::string& what, long long min, long long max);

/// A seed: an integer in [0, 2**64 - 1]. @throws as integer_argument.
std::uint64_t seed_argument(py::handle value, const std::string& what);

/// A finite real number (see is_real_number). @throws py::type_error / py::value_error naming
/// `what`.
double real_argument(py::handle value, const std::string& what);

/// True or False (or numpy.bool_). @throws py::type_error naming `what` for anything else.
bool bool_argument(py::handle value, const std::string& what);

/// A str. @throws py::type_error naming `what` for anything else.
std::string string_argument(py::handle value, const std::string& what);

/// A path: a str or an os.PathLike (pathlib.Path). @throws py::type_error naming `what`.
std::string path_argument(py::handle value, const std::string& what);

}  // namespace fleetform::python
