// Python: the gesture dictionary (core/gesture_dictionary/), torch-free. The same operations as
// `gesturegen dictionary`, on an in-memory object and on files:
//   GestureDictionary()                 an empty dictionary; read_dictionary(path) reads a .dict.json
//   d.write(path)                       atomically
//   len(d), d.entries                   entries as dicts: phrase, dir_vecs (frames, 9, 3), stroke,
//                                       hand, strength, offset, enabled, threshold (None: the
//                                       default), frames, source
//   d.add(phrase, motion, frames=None, stroke=None, bone_map=None, hand="both", strength=1.0,
//         offset=0, threshold=None, enabled=True, source=None) -> its index
//                                       motion: a BVH or .clip.json path, or direction vectors
//                                       (frames, 9, 3) at 15 fps in the dataset frame (the Blender
//                                       add-on's Action); frames=(first, end) and stroke count the
//                                       motion's own frames; source: provenance for an array
//   d.set(index, phrase=…, hand=…, strength=…, offset=…, threshold=…, enabled=…)  edits one entry
//   d.remove(index)
//   dir_vecs_from_posed_joints(joints, head_tops=None) -> (frames, 9, 3)
//                                       a posed skeleton's ted10 joints (frames, 10, 3), in its own
//                                       axes (an armature's posed bone heads), as direction vectors
//                                       in the dataset frame (core/data/posed_joints.h); head_tops
//                                       (frames, 3) when nose and head are not both given (NaN)
// Model.generate(dictionary=d or a path) plays it (bind_model.cpp). A bad value raises
// gesturegen.InputError naming the field.
#include <pybind11/stl.h>

#include "blender_addon/module/bindings.h"
#include "core/common/input_error.h"
#include "core/data/posed_joints.h"
#include "core/gesture_dictionary/entry_motion.h"
#include "core/gesture_dictionary/gesture_dictionary.h"

namespace gesturegen::python {

namespace {

nlohmann::json json_of(const py::handle& object) {
  return nlohmann::json::parse(py::module_::import("json").attr("dumps")(object).cast<std::string>());
}
py::object python_of(const nlohmann::json& value) { return py::module_::import("json").attr("loads")(value.dump()); }

size_t index_of(const GestureDictionary& dictionary, long index) {
  if (index < 0) index += long(dictionary.entries.size());
  if (index < 0 || size_t(index) >= dictionary.entries.size())
    throw py::index_error("entry " + std::to_string(index) + " of a dictionary of " +
                          std::to_string(dictionary.entries.size()));
  return size_t(index);
}

py::dict entry_dict(const DictionaryEntry& entry) {
  py::dict d;
  d["phrase"] = entry.phrase;
  d["dir_vecs"] = to_numpy(PoseSequence(entry.dir_vecs));
  d["frames"] = entry.frame_count();
  d["stroke"] = entry.stroke;
  d["hand"] = hand_name(entry.hand);
  d["strength"] = entry.strength;
  d["offset"] = entry.offset;
  d["enabled"] = entry.enabled;
  d["threshold"] = entry.threshold ? py::object(py::float_(*entry.threshold)) : py::none();
  d["source"] = python_of(entry.source);
  return d;
}

}  // namespace

std::shared_ptr<const GestureDictionary> dictionary_from_argument(const py::handle& argument) {
  if (argument.is_none()) return nullptr;
  if (py::isinstance<GestureDictionary>(argument))
    return std::make_shared<const GestureDictionary>(argument.cast<const GestureDictionary&>());
  if (py::isinstance<py::str>(argument) || py::hasattr(argument, "__fspath__"))
    return std::make_shared<const GestureDictionary>(read_gesture_dictionary(py::str(argument).cast<std::string>()));
  throw InputError("dictionary", "", "must be a GestureDictionary or a .dict.json path");
}

void bind_dictionary(py::module_& m) {
  py::class_<GestureDictionary>(m, "GestureDictionary",
                                "A gesture dictionary: phrases and the motion to play when one is spoken "
                                "(docs/dictionary.md).")
      .def(py::init<>())
      .def("__len__", [](const GestureDictionary& d) { return d.entries.size(); })
      .def_property_readonly("entries",
                             [](const GestureDictionary& d) {
                               py::list entries;
                               for (const DictionaryEntry& e : d.entries) entries.append(entry_dict(e));
                               return entries;
                             })
      .def(
          "write", [](const GestureDictionary& d, const std::string& path) { write_gesture_dictionary(path, d); },
          py::arg("path"), "Writes the dictionary to a .dict.json, atomically.")
      .def(
          "add",
          [](GestureDictionary& d, const std::string& phrase, const py::object& motion,
             std::optional<std::pair<int, int>> frames, std::optional<int> stroke, std::optional<std::string> bone_map,
             const std::string& hand, float strength, int offset, std::optional<float> threshold, bool enabled,
             const py::object& source) {
            EntryMotionRequest request;
            if (frames) request.frames = FrameRange{frames->first, frames->second};
            request.stroke = stroke;
            if (bone_map) {
              request.bone_map = read_bone_map(*bone_map);
              request.bone_map_source = *bone_map;
            }
            EntryMotion got;
            if (py::isinstance<py::str>(motion) || py::hasattr(motion, "__fspath__")) {
              got = entry_motion_from_file(py::str(motion).cast<std::string>(), request);
            } else {
              nlohmann::json provenance = source.is_none() ? nlohmann::json{{"kind", "dir_vecs"}} : json_of(source);
              got = entry_motion_from_dir_vecs(pose_sequence_from_numpy(motion, "motion"), request, std::move(provenance),
                                               "motion");
            }
            DictionaryEntry entry;
            entry.phrase = phrase;
            entry.dir_vecs = std::move(got.dir_vecs);
            entry.stroke = got.stroke;
            entry.hand = parse_hand_name(hand, "hand");
            entry.strength = strength;
            entry.offset = offset;
            entry.threshold = threshold;
            entry.enabled = enabled;
            entry.source = std::move(got.source);
            check_entry(entry, "the new entry", "");
            d.entries.push_back(std::move(entry));
            return d.entries.size() - 1;
          },
          py::arg("phrase"), py::arg("motion"), py::arg("frames") = py::none(), py::arg("stroke") = py::none(),
          py::arg("bone_map") = py::none(), py::arg("hand") = "both", py::arg("strength") = 1.0f, py::arg("offset") = 0,
          py::arg("threshold") = py::none(), py::arg("enabled") = true, py::arg("source") = py::none(),
          "Adds an entry and returns its index. motion: a BVH or .clip.json path, or (frames, 9, 3) direction "
          "vectors at 15 fps in the dataset frame; frames=(first, end) (end exclusive) and stroke count the "
          "motion's own frames (a BVH's rate); stroke None: where the arms are farthest from the first frame.")
      .def(
          "set",
          [](GestureDictionary& d, long index, std::optional<std::string> phrase, std::optional<std::string> hand,
             std::optional<float> strength, std::optional<int> offset, const py::object& threshold,
             std::optional<bool> enabled) {
            DictionaryEntry entry = d.entries[index_of(d, index)];
            if (phrase) entry.phrase = *phrase;
            if (hand) entry.hand = parse_hand_name(*hand, "hand");
            if (strength) entry.strength = *strength;
            if (offset) entry.offset = *offset;
            if (!threshold.is(py::ellipsis())) {
              if (threshold.is_none()) entry.threshold.reset();
              else entry.threshold = threshold.cast<float>();
            }
            if (enabled) entry.enabled = *enabled;
            check_entry(entry, "entry " + std::to_string(index), "");
            d.entries[index_of(d, index)] = std::move(entry);
          },
          py::arg("index"), py::arg("phrase") = py::none(), py::arg("hand") = py::none(),
          py::arg("strength") = py::none(), py::arg("offset") = py::none(), py::arg("threshold") = py::ellipsis(),
          py::arg("enabled") = py::none(),
          "Changes the given fields of one entry (threshold=None: back to the default); nothing changes when "
          "a value is refused.")
      .def(
          "remove", [](GestureDictionary& d, long index) { d.entries.erase(d.entries.begin() + long(index_of(d, index))); },
          py::arg("index"), "Removes one entry; later ones move up by one.");
  m.def(
      "dir_vecs_from_posed_joints",
      [](const py::array_t<double, py::array::c_style | py::array::forcecast>& joints,
         const std::optional<py::array_t<double, py::array::c_style | py::array::forcecast>>& head_tops) {
        if (joints.ndim() != 3 || joints.shape(1) != ted10::kJointCount || joints.shape(2) != 3)
          throw InputError("joints", "", "must be an array (frames, 10, 3) of the ted10 joints' positions");
        const auto frames = size_t(joints.shape(0));
        PosedJoints posed;
        posed.joints.resize(frames);
        const double* j = joints.data();
        bool nose_and_head = true;
        for (size_t f = 0; f < frames; ++f)
          for (int k = 0; k < ted10::kJointCount; ++k) {
            const Eigen::Vector3d p(j[(f * ted10::kJointCount + size_t(k)) * 3], j[(f * ted10::kJointCount + size_t(k)) * 3 + 1],
                                    j[(f * ted10::kJointCount + size_t(k)) * 3 + 2]);
            const bool head_joint = k == ted10::kNose || k == ted10::kHead;
            if (!p.allFinite()) {
              if (!head_joint)
                throw InputError("joints", "[" + std::to_string(f) + "][" + std::string(ted10::joint_names()[k]) + "]",
                                 "is not a finite position");
              nose_and_head = false;
            }
            posed.joints[f][k] = p.allFinite() ? p : Eigen::Vector3d::Zero();
          }
        posed.head_mapped = nose_and_head;
        if (!nose_and_head) {
          if (!head_tops || head_tops->ndim() != 2 || size_t(head_tops->shape(0)) != frames || head_tops->shape(1) != 3)
            throw InputError("head_tops", "", "must be an array (frames, 3) when nose and head are not both given");
          const double* h = head_tops->data();
          for (size_t f = 0; f < frames; ++f) posed.head_tops.emplace_back(h[3 * f], h[3 * f + 1], h[3 * f + 2]);
        }
        PosedMotion motion = posed_joints_to_dir_vecs(posed, "posed joints");
        return to_numpy(std::move(motion.dir_vecs));
      },
      py::arg("joints"), py::arg("head_tops") = py::none(),
      "A posed skeleton's ted10 joints (frames, 10, 3) in its own axes (NaN for an unknown nose and "
      "head) as direction vectors (frames, 9, 3) in the dataset frame; head_tops (frames, 3): where "
      "the head ends, when nose and head are not both given.");
  m.def(
      "read_dictionary", [](const std::string& path) { return read_gesture_dictionary(path); }, py::arg("path"),
      "Reads a .dict.json (gesturegen.InputError naming the field for anything unusable).");
}

}  // namespace gesturegen::python
