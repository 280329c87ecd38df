#include <cmath>

#include <pybind11/stl.h>

#include "blender_addon/module/bindings.h"
#include "core/metrics/diversity_metrics.h"
#include "core/metrics/motion_comparison.h"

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
  m.def(
      "motion_statistics",
      [](const py::object& clip, const py::object& reference) {
        MotionSamples generated;
        generated.add(clip_from_argument(clip), "clip");
        nlohmann::json report;
        if (reference.is_none()) {
          report = {{"generated", to_json(motion_statistics(generated))}};
        } else {
          MotionSamples beside;
          beside.add(clip_from_argument(reference), "reference");
          report = to_json(compare_motion(generated, beside));
        }
        return py::module_::import("json").attr("loads")(report.dump());
      },
      py::arg("clip"), py::arg("reference") = py::none(),
      "How human a motion is (docs/evaluation.md), the figures of `gesturegen motion --json`: "
      "{'generated': {arm_speed_deg_s, left/right_arm_speed_deg_s, speed_balance, raise_mean_deg, "
      "raise_sd_deg, raised_above_60_share, near_rest_share, jitter_e_absdiv_90, clips, frames}}, and "
      "with a reference also 'reference', 'ratios' (generated / reference) and 'pose_frechet_distance'. "
      "clip, reference: a .clip.json path or a dict as read_clip returns it (15 fps, at least 3 frames); "
      "the reference may be of any length.");
}

}  // namespace gesturegen::python
