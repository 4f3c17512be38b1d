// The native part of the Python package `robopack` (python/robopack/__init__.py re-exports it).

#include "objects.hpp"

#include <pybind11/pybind11.h>

namespace py = pybind11;

PYBIND11_MODULE(_robopack, m) {
  m.doc() = "robopack's library from Python: orders, plans, metrics, packing (docs/python.md).";
  // Bad options and misuse: ValueError with robopack's message (registered first, so the more
  // specific OrderError below is tried before it).
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const robopack::python::OrderInputError&) {
      throw;
    } catch (const robopack::Error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  py::register_exception<robopack::python::OrderInputError>(m, "OrderError", PyExc_ValueError);
  robopack::python::bind_objects(m);
  robopack::python::bind_functions(m);
  robopack::python::bind_pack(m);
}
