#include <cmath>

#include <pybind11/stl.h>

#include "blender_addon/module/bindings.h"
#include "core/metrics/diversity_metrics.h"

namespace gesturegen::python {

namespace {
// Thresholds come back as the keys the caller passed: 90 → 90, 112.5 → 112.5.
py::object threshold_object(double t) {
  if (t == std::floor(t)) return py::int_(static_cast<long>(t));
  return py::float_(t);
}
}  // namespace

void bind_metrics(py::module_& m) {
  m.def(
      "metrics",
      [](const py::object& generated, const py::object& reference, const std::vector<double>& thresholds) {
        const PoseSequence g = pose_sequence_from_numpy(generated, "generated");
        const PoseSequence r = pose_sequence_from_numpy(reference, "reference");
        const DiversityReport report = diversity_metrics(g, r, thresholds);
        py::dict absdiv, div, result;
        for (const auto& [t, v] : report.e_absdiv) absdiv[threshold_object(t)] = v;
        for (const auto& [t, v] : report.e_div)
          div[threshold_object(t)] = v ? py::object(py::float_(*v)) : py::object(py::none());
        result["e_syn"] = report.e_syn;
        result["e_absdiv"] = absdiv;
        result["e_div"] = div;
        return result;
      },
      py::arg("generated"), py::arg("reference"), py::arg("thresholds") = std::vector<double>{90.0, 120.0},
      "The paper's velocity metrics over two whole sequences of equal length: returns "
      "{'e_syn': float, 'e_absdiv': {threshold: float}, 'e_div': {threshold: float or None}}. "
      "e_div is None when e_syn is 0 (identical motion). Arrays: (frames, 9, 3) or (frames, 27).");
}

}  // namespace gesturegen::python
