#include <pybind11/stl.h>

#include "blender_addon/module/bindings.h"
#include "core/common/input_error.h"
#include "core/data/clip.h"

namespace gesturegen::python {

py::dict clip_to_dict(Clip&& clip) {
  py::dict result;
  result["fps"] = clip.fps;
  result["skeleton"] = clip.skeleton;
  result["frame"] = std::string(frame_name(clip.frame));
  if (clip.audio) {
    result["audio"] = clip.audio->path;
    result["audio_offset_s"] = clip.audio->offset_s;
  } else {
    result["audio"] = py::none();
  }
  result["transcript"] = clip.transcript ? py::object(transcript_dicts(*clip.transcript)) : py::none();
  result["provenance"] = py::module_::import("json").attr("loads")(clip.provenance.dump());
  result["dir_vecs"] = to_numpy(std::move(clip.dir_vecs));
  return result;
}

FramedPoses clip_from_argument(const py::handle& argument) {
  if (py::isinstance<py::str>(argument) || py::hasattr(argument, "__fspath__"))
    return read_clip(py::str(argument).cast<std::string>()).framed_poses();
  if (!py::isinstance<py::dict>(argument))
    throw InputError("clip", "", "must be a .clip.json path or a dict with dir_vecs, fps and frame");
  const auto clip = argument.cast<py::dict>();
  if (!clip.contains("dir_vecs")) throw InputError("clip", "dir_vecs", "is missing");
  FramedPoses input;
  input.dir_vecs = pose_sequence_from_numpy(clip["dir_vecs"], "clip.dir_vecs");
  if (input.dir_vecs.rows() == 0) throw InputError("clip", "dir_vecs", "has no frames");
  validate_dir_vecs(input.dir_vecs, "clip.dir_vecs");
  if (clip.contains("fps")) input.fps = clip["fps"].cast<double>();
  if (!(input.fps > 0)) throw InputError("clip", "fps", "must be positive");
  if (clip.contains("frame")) {
    const auto name = clip["frame"].cast<std::string>();
    const auto frame = parse_frame_name(name);
    if (!frame) throw InputError("clip", "frame", "must be 'dataset' or 'gltf', got '" + name + "'");
    input.frame = *frame;
  }
  return input;
}

void bind_clip(py::module_& m) {
  m.def(
      "read_clip",
      [](const std::string& path) { return clip_to_dict(read_clip(path)); }, py::arg("path"),
      "Reads a .clip.json. Returns a dict: dir_vecs (frames, 9, 3) float32, fps, skeleton, frame "
      "('dataset': up is -y; 'gltf': up is +y), audio, audio_offset_s, transcript, provenance.");
  m.def(
      "write_clip",
      [](const std::string& path, const py::object& dir_vecs, double fps, const std::string& frame,
         const std::optional<std::string>& audio, double audio_offset_s,
         const std::optional<py::list>& transcript, const std::optional<py::dict>& provenance) {
        Clip clip;
        clip.fps = fps;
        if (!(fps > 0)) throw InputError("fps", "", "must be positive");
        const auto parsed = parse_frame_name(frame);
        if (!parsed) throw InputError("frame", "", "must be 'dataset' or 'gltf', got '" + frame + "'");
        clip.frame = *parsed;
        clip.dir_vecs = pose_sequence_from_numpy(dir_vecs, "dir_vecs");
        if (clip.dir_vecs.rows() == 0) throw InputError("dir_vecs", "", "has no frames");
        validate_dir_vecs(clip.dir_vecs, "dir_vecs");
        if (audio) clip.audio = AudioReference{*audio, audio_offset_s};
        if (transcript) clip.transcript = transcript_from_python(*transcript);
        if (provenance) {
          const std::string text = py::module_::import("json").attr("dumps")(*provenance).cast<std::string>();
          clip.provenance = nlohmann::json::parse(text);
        }
        // Round-trip through the reader's validation so Python writes nothing a reader refuses.
        parse_clip(clip_to_json(clip), path);
        write_clip(path, clip);
      },
      py::arg("path"), py::arg("dir_vecs"), py::arg("fps") = 15.0, py::arg("frame") = "dataset",
      py::arg("audio") = py::none(), py::arg("audio_offset_s") = 0.0,
      py::arg("transcript") = py::none(), py::arg("provenance") = py::none(),
      "Writes a .clip.json atomically. dir_vecs: (frames, 9, 3) or (frames, 27) unit vectors.");
}

}  // namespace gesturegen::python
