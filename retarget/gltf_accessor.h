#pragma once
// Reading glTF accessors from a GltfDocument (JSON + buffer bytes): the numbers an accessor holds,
// whatever its component type, byte stride or offsets. Used for the skin's mesh (positions, joints,
// weights, triangle indices) and its inverse bind matrices.
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/json_fields.h"
#include "retarget/gltf_document.h"

namespace gesturegen {

struct AccessorValues {
  int components = 1;        // per element: SCALAR 1, VEC3 3, VEC4 4, MAT4 16
  std::vector<double> values;  // count × components; normalised integers mapped to [0, 1] / [−1, 1]
  size_t count() const { return components ? values.size() / static_cast<size_t>(components) : 0; }
};

// Throws InputError(document.source, "accessors[i]…", …) for an index out of range, an unknown
// type or component type, a sparse accessor (not read here), or data running past its buffer view
// or buffer. `expected_components` (when > 0) must match the accessor's type.
AccessorValues read_accessor(const GltfDocument& document, int index, int expected_components = 0);

// The accessor index a field holds ("POSITION": 3); InputError when it is missing or not a
// whole number (read_accessor then checks that the accessor exists).
int accessor_index(const JsonFields& object, const std::string& key);

}  // namespace gesturegen
