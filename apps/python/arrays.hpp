#pragma once
// NumPy views of the module's results without copies: each array owns its Eigen matrix or vector
// through a capsule (the Python object frees it), and a Matrix2Xd's column-major 2 x N memory is
// the C-order (N, 2) array the Python side sees.
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <Eigen/Core>

#include "common/errors.hpp"

namespace tridem::python {

namespace py = pybind11;

// (N, 2) float64 over the moved matrix.
inline py::array_t<double> points_array(Eigen::Matrix2Xd&& m) {
  auto* owner = new Eigen::Matrix2Xd(std::move(m));
  const py::capsule free(owner, [](void* p) { delete static_cast<Eigen::Matrix2Xd*>(p); });
  const auto n = static_cast<py::ssize_t>(owner->cols());
  return py::array_t<double>({n, py::ssize_t{2}},
                             {py::ssize_t{2 * sizeof(double)}, py::ssize_t{sizeof(double)}},
                             owner->data(), free);
}

// 1-D array over the moved vector.
template <class T>
py::array_t<T> vector_array(std::vector<T>&& v) {
  auto* owner = new std::vector<T>(std::move(v));
  const py::capsule free(owner, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>({static_cast<py::ssize_t>(owner->size())}, {py::ssize_t{sizeof(T)}},
                        owner->data(), free);
}

inline py::array_t<double> vector_array(Eigen::VectorXd&& v) {
  auto* owner = new Eigen::VectorXd(std::move(v));
  const py::capsule free(owner, [](void* p) { delete static_cast<Eigen::VectorXd*>(p); });
  return py::array_t<double>({static_cast<py::ssize_t>(owner->size())},
                             {py::ssize_t{sizeof(double)}}, owner->data(), free);
}

// An (N, 2) array of points as a Matrix2Xd (one copy: the library's point sets own their
// memory). ValueError "<field> = array of shape (...): must have shape (N, 2)" otherwise.
inline Eigen::Matrix2Xd points_matrix(
    const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
    const std::string& field) {
  if (a.ndim() != 2 || a.shape(1) != 2) {
    std::string shape = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d)
      shape += (d ? ", " : "") + std::to_string(a.shape(d));
    if (a.ndim() == 1) shape += ",";
    throw app::input_error(field, "array of shape " + shape + ")", "must have shape (N, 2)");
  }
  Eigen::Matrix2Xd m(2, a.shape(0));
  if (a.shape(0) > 0) std::memcpy(m.data(), a.data(), sizeof(double) * 2 * a.shape(0));
  return m;
}

}  // namespace tridem::python
