// The extension module pqrl._pqrl: conversions shared by the binding files, and the
// module definition. The Python package pqrl (python/pqrl/) wraps it in Gymnasium's API.
#include <NTL/ZZ.h>

#include <string>
#include <vector>

#include "common.hpp"

namespace pqrl::python {

py::object to_python_int(const dlp::BigInt& value) {
  const long bytes = NTL::NumBytes(value);
  std::vector<unsigned char> little(static_cast<std::size_t>(bytes > 0 ? bytes : 1), 0);
  NTL::BytesFromZZ(little.data(), NTL::abs(value), static_cast<long>(little.size()));
  static constexpr char digits[] = "0123456789abcdef";
  std::string hex = NTL::sign(value) < 0 ? "-" : "";
  hex.reserve(hex.size() + 2 * little.size());
  for (auto it = little.rbegin(); it != little.rend(); ++it) {
    hex.push_back(digits[*it >> 4]);
    hex.push_back(digits[*it & 15]);
  }
  PyObject* result = PyLong_FromString(hex.c_str(), nullptr, 16);
  if (result == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::object>(result);
}

dlp::BigInt from_python_int(py::handle object) {
  PyObject* index = PyNumber_Index(object.ptr());
  if (index == nullptr) throw py::error_already_set();
  PyObject* text = PyNumber_ToBase(index, 16);
  Py_DECREF(index);
  if (text == nullptr) throw py::error_already_set();
  const std::string hex = py::reinterpret_steal<py::str>(text);  // "0x1f" or "-0x1f"
  const bool negative = hex[0] == '-';
  const std::size_t begin = negative ? 3 : 2;
  const std::size_t n = hex.size() - begin;
  std::vector<unsigned char> little((n + 1) / 2, 0);
  auto nibble = [](char c) { return c <= '9' ? c - '0' : c - 'a' + 10; };
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t from_end = n - 1 - i;  // nibble i counted from the least significant
    little[from_end / 2] |=
        static_cast<unsigned char>(nibble(hex[begin + i]) << (4 * (from_end % 2)));
  }
  dlp::BigInt value = NTL::ZZFromBytes(little.data(), static_cast<long>(little.size()));
  return negative ? dlp::BigInt(-value) : value;
}

py::array_t<double> to_numpy(const Eigen::VectorXd& v) {
  py::array_t<double> out(v.size());
  std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}

Eigen::VectorXd from_numpy(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                           const char* what) {
  if (a.ndim() != 1) {
    throw py::value_error(std::string(what) + ": expected a 1-D array, got " +
                          std::to_string(a.ndim()) + " dimensions");
  }
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
}

}  // namespace pqrl::python

PYBIND11_MODULE(_pqrl, m) {
  m.doc() =
      "pqrl's C++ core (environments, PQC policies, number theory, training); "
      "use it through the package pqrl.";
  pqrl::python::bind_envs(m);
  pqrl::python::bind_dlp_envs(m);
  pqrl::python::bind_policies(m);
  pqrl::python::bind_number_theory(m);
  pqrl::python::bind_training(m);
}
