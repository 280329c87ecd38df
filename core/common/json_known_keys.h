#pragma once
// Unknown-key refusal for the readers of our own formats that walk a JSON object themselves
// (clips, bone maps, study files, transcripts) rather than read each field through JsonFields:
// the same refusal, and the same wording, as JsonFields::refuse_unknown_keys, with the keys the
// format knows listed beside its reader. The list is every key any of our writers has written, so
// files written before the refusal still load. Sections documented as free-form (a clip's
// provenance) are not checked.
#include <set>
#include <string>

#include <nlohmann/json.hpp>

namespace gesturegen {

// InputError "<source>: <path>.<key>: is not a known setting" for the first key of `object` that
// is not in `known`. `path` is the object's place in the document ("audio", "fk_switches[2]";
// empty for the top level). Does nothing when `object` is not an object: the reader's own check of
// its type says what is wrong.
void refuse_unknown_keys(const nlohmann::json& object, const std::set<std::string>& known, const std::string& source,
                         const std::string& path);

}  // namespace gesturegen
