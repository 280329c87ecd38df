#pragma once
// The memory ablation of `gesturegen evaluate --memory` (docs/model.md, "Does the generator use
// the memory?"): what the generator is handed in place of its own dictionary reads.
//   normal    its own reads;
//   shuffled  each segment (--data) or long-form unit (--corpus) gets the value — and the words —
//             that the dictionary returned for a segment or unit of ANOTHER clip: one seeded
//             permutation over everything evaluated, so reruns agree;
//   zeroed    a zero value whose words match nothing.
// If the scores do not move, the generator does not use the memory. Torch-free.
#include <cstdint>
#include <string>
#include <vector>

namespace gesturegen {

enum class MemoryReadout { Normal, Shuffled, Zeroed };
const char* memory_readout_name(MemoryReadout readout);  // "normal", "shuffled", "zeroed"

// Throws InputError("arguments", "--memory", …) for a readout other than normal when the model
// (`config_name`) has no dictionary to read.
void check_memory_readout(MemoryReadout readout, bool has_dictionary, const std::string& config_name);

// The shuffled readout's permutation: row i takes the read of row order[i], whose clip differs
// from clips[i] wherever some other clip's row can be swapped in (a clip holding more than half
// the rows cannot have all its rows served by the others). Seeded: the same clips give the same
// order, the one `evaluate --data --memory shuffled` has used since it was added.
std::vector<int64_t> cross_clip_permutation(const std::vector<int32_t>& clips);

}  // namespace gesturegen
