#pragma once
// The rig of a glTF asset: the joints of its largest skin, plus any non-joint nodes lying between
// two joints (their transforms are part of the chain), parents first. Joint names are the node
// names; unnamed nodes are addressed "#<node index>" (RigJoint::source_index = node index).
// World here means relative to the parent of the skeleton's top node: the armature node's own
// transform does not matter to retargeting, which reads the body frame from the rest pose.
// Rest = the nodes' own TRS (or matrix, decomposed), not the inverse bind matrices: glTF
// animation channels replace exactly those TRS values.
#include <filesystem>
#include <string>

#include "core/skeleton/rig.h"
#include "retarget/gltf_document.h"

namespace gesturegen {

// The skin the rig is read from: the one with the most joints (the first of equals). Throws
// InputError when the asset has no skin.
size_t rig_skin_index(const GltfDocument& document);

// Throws InputError(source, …) for an asset without a skin, a skin joint that is not a node, or
// a node whose transform has a non-finite number.
Rig rig_from_gltf(const GltfDocument& document);
Rig read_gltf_rig(const std::filesystem::path& path);

}  // namespace gesturegen
