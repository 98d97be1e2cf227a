// The parts of the `ratslam` Python module, one per file, registered by module.cpp.
#pragma once

#include <pybind11/pybind11.h>

namespace ratslam::python {

void bind_errors(pybind11::module_& m);      // errors.cpp: C++ errors -> Python exceptions
void bind_system(pybind11::module_& m);      // system_bindings.cpp: System, FrameResult, maps
void bind_evaluation(pybind11::module_& m);  // evaluation_bindings.cpp: evaluate()
void bind_tune(pybind11::module_& m);        // tune_bindings.cpp: tune(), TuneTrials

}  // namespace ratslam::python
