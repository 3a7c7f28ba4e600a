#pragma once
/// \file
/// Shared pieces of the pqrl._pqrl extension: the conversion between dlp::BigInt and
/// Python int (any size, through hexadecimal text, which CPython converts in linear time
/// and without the int_max_str_digits limit of decimal), NumPy helpers, and the
/// registration functions of each binding file.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "pqrl/dlp/bigint.hpp"
#include "pqrl/envs/registry.hpp"

namespace pqrl::python {

namespace py = pybind11;

/// Python int of any size with the value of `value`.
py::object to_python_int(const dlp::BigInt& value);
/// The value of a Python int (or any object with __index__); throws py::type_error otherwise.
dlp::BigInt from_python_int(py::handle object);

/// A 1-D float64 NumPy array holding a copy of `v`.
py::array_t<double> to_numpy(const Eigen::VectorXd& v);
/// A copy of a 1-D array-like as an Eigen vector; `what` names it in the error message.
Eigen::VectorXd from_numpy(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                           const char* what);

/// EnvOptions from make()'s keyword options; throws TypeError naming an unknown one.
envs::EnvOptions env_options_from_dict(const py::dict& options);

void bind_envs(py::module_& m);
void bind_dlp_envs(py::module_& m);
void bind_policies(py::module_& m);
void bind_number_theory(py::module_& m);
void bind_training(py::module_& m);

}  // namespace pqrl::python

namespace pybind11::detail {

/// dlp::BigInt (NTL::ZZ) <-> Python int.
template <>
struct type_caster<NTL::ZZ> {
 public:
  PYBIND11_TYPE_CASTER(NTL::ZZ, const_name("int"));
  bool load(handle src, bool convert) {
    if (!src) return false;
    if (!PyLong_Check(src.ptr()) && !(convert && PyIndex_Check(src.ptr()))) return false;
    value = pqrl::python::from_python_int(src);
    return true;
  }
  static handle cast(const NTL::ZZ& src, return_value_policy, handle) {
    return pqrl::python::to_python_int(src).release();
  }
};

}  // namespace pybind11::detail
