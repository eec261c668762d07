#pragma once
#include <pybind11/pybind11.h>

#include "ceilsim/sensor/sensor_noise.h"

namespace ceilsim::python {
// None | "none" | "kinect" | SensorNoise -> the noise model, with `seed`.
SensorNoise NoiseFrom(const pybind11::object& noise, uint64_t seed);
}  // namespace ceilsim::python
