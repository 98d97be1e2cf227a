// C++ errors arrive in Python as exceptions carrying the C++ message, which already names the
// file, line, key or argument at fault. Bad configuration is a ValueError (ratslam.ConfigError);
// unreadable or inconsistent input is ratslam.InputError (a RuntimeError), a map store that
// cannot be made, read or written ratslam.MapStoreError (a RuntimeError). pybind11 itself maps
// the other standard exceptions (std::invalid_argument, e.g. ParameterError, -> ValueError;
// std::runtime_error -> RuntimeError).
#include "bindings.hpp"
#include "config/ini_config.hpp"
#include "io/frame_source.hpp"
#include "store/map_store.hpp"

namespace ratslam::python {

void bind_errors(pybind11::module_& m) {
  pybind11::register_exception<ConfigError>(m, "ConfigError", PyExc_ValueError);
  pybind11::register_exception<InputError>(m, "InputError", PyExc_RuntimeError);
  pybind11::register_exception<store::MapStoreError>(m, "MapStoreError", PyExc_RuntimeError);
}

}  // namespace ratslam::python
