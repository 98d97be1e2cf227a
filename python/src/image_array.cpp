#include "image_array.hpp"

#include <string>

namespace ratslam::python {
namespace py = pybind11;

ImageView image_view(const py::array& image) {
  // No silent conversion: a float image in [0, 1] cast to uint8 would be all but black.
  if (!image.dtype().is(py::dtype::of<std::uint8_t>()))
    throw py::type_error("image must be a uint8 array, got dtype " +
                         std::string(py::str(image.dtype())));
  std::string shape;
  for (py::ssize_t i = 0; i < image.ndim(); ++i)
    shape += (i ? ", " : "") + std::to_string(image.shape(i));
  const bool grey = image.ndim() == 2;
  const bool colour = image.ndim() == 3 && (image.shape(2) == 3 || image.shape(2) == 1);
  if (!(grey || colour) || image.size() == 0)
    throw py::value_error(
        "image must be (height, width) grey or (height, width, 3) colour, got "
        "shape (" +
        shape + ")");
  ImageView view;
  view.keep_alive = py::array_t<std::uint8_t, py::array::c_style>::ensure(image);
  const int channels = grey ? 1 : static_cast<int>(image.shape(2));
  view.mat =
      cv::Mat(static_cast<int>(image.shape(0)), static_cast<int>(image.shape(1)), CV_8UC(channels),
              const_cast<std::uint8_t*>(view.keep_alive.data()));  // only read
  return view;
}

}  // namespace ratslam::python
