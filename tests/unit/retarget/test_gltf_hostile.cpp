// A glTF whose node tree or buffers lie: the default character with one thing broken, each an
// InputError naming the field, never a loop that does not end, a stack overflow or an allocation
// of what the file merely claims.
#include <fstream>

#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "retarget/default_rig.h"
#include "retarget/gltf_accessor.h"
#include "retarget/gltf_document.h"
#include "retarget/gltf_rig.h"
#include "test_support/input_error_of.h"
#include "test_support/test_paths.h"

namespace gesturegen {
namespace {

using nlohmann::json;

using test::input_error_of;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The node of the default character that has children (the first one found) and one of them.
std::pair<size_t, int> parent_and_child(const json& nodes) {
  for (size_t n = 0; n < nodes.size(); ++n)
    if (nodes[n].contains("children") && !nodes[n]["children"].empty()) return {n, nodes[n]["children"][0].get<int>()};
  ADD_FAILURE() << "the default character has no node with children";
  return {0, 0};
}

TEST(GltfHostile, TheDefaultCharacterReadsAsItIs) { EXPECT_NO_THROW(rig_from_gltf(default_rig_document())); }

TEST(GltfHostile, ANodeThatIsItsOwnAncestorIsACycle) {
  GltfDocument document = default_rig_document();
  json& nodes = document.json["nodes"];
  const auto [parent, child] = parent_and_child(nodes);
  nodes[size_t(child)]["children"].push_back(parent);  // parent → child → parent
  // The parent now has two parents only if it had one already; either is refused.
  const std::string message = input_error_of([&] { rig_from_gltf(document); });
  EXPECT_TRUE(contains(message, "cycle") || contains(message, "already has a parent")) << message;

  GltfDocument own = default_rig_document();
  own.json["nodes"][size_t(child)]["children"].push_back(child);
  EXPECT_TRUE(contains(input_error_of([&] { rig_from_gltf(own); }), "already has a parent"));
}

TEST(GltfHostile, ARootLoopWithoutOtherParentsIsACycle) {
  GltfDocument document = default_rig_document();
  json& nodes = document.json["nodes"];
  // Two new nodes that are each other's only child and parent: no node has two parents.
  const int a = int(nodes.size()), b = a + 1;
  nodes.push_back({{"name", "loop_a"}, {"children", {b}}});
  nodes.push_back({{"name", "loop_b"}, {"children", {a}}});
  EXPECT_TRUE(contains(input_error_of([&] { rig_from_gltf(document); }), "cycle"));
}

TEST(GltfHostile, ChildrenMustBeNodeIndices) {
  for (const json& child : {json("hips"), json(-1), json(1e6), json(2.5)}) {
    GltfDocument document = default_rig_document();
    const auto [parent, first] = parent_and_child(document.json["nodes"]);
    document.json["nodes"][parent]["children"].push_back(child);
    EXPECT_TRUE(contains(input_error_of([&] { rig_from_gltf(document); }), "is not a node index")) << child.dump();
  }
}

TEST(GltfHostile, AChainDeeperThanTheLimitIsRefusedWithoutRecursingIntoIt) {
  GltfDocument document = default_rig_document();
  json& nodes = document.json["nodes"];
  const int first = int(nodes.size());
  constexpr int kChain = 100000;
  for (int i = 0; i < kChain; ++i)
    nodes.push_back(i + 1 < kChain ? json{{"children", {first + i + 1}}} : json::object());
  EXPECT_TRUE(contains(input_error_of([&] { rig_from_gltf(document); }), "levels deep"));
}

TEST(GltfHostile, AnAccessorCountIsCheckedBeforeAnythingIsAllocated) {
  GltfDocument document = default_rig_document();
  json& accessor = document.json["accessors"][0];
  accessor["count"] = int64_t(1) << 39;  // 4 TiB of doubles, were it believed
  EXPECT_TRUE(contains(input_error_of([&] { read_accessor(document, 0); }), "runs past its buffer view"));
  accessor.erase("bufferView");
  EXPECT_TRUE(contains(input_error_of([&] { read_accessor(document, 0); }), "with no bufferView behind it"));
  accessor["count"] = "many";
  EXPECT_TRUE(contains(input_error_of([&] { read_accessor(document, 0); }), "accessors[0].count: must be a whole number"));
}

TEST(GltfHostile, ABufferViewPastItsBufferIsRefusedWhenTheFileIsRead) {
  const auto dir = test::scratch_dir("gltf_hostile");
  write_gltf_document(default_rig_document(), dir / "rig.gltf");
  json root;
  std::ifstream(dir / "rig.gltf") >> root;
  root["bufferViews"][0]["byteLength"] = root["buffers"][0]["byteLength"].get<int64_t>() + 1;
  std::ofstream(dir / "bad.gltf") << root.dump();
  EXPECT_TRUE(contains(input_error_of([&] { read_gltf_document(dir / "bad.gltf"); }), "bufferViews[0].byteLength: runs past"));
  root["bufferViews"][0]["buffer"] = "first";
  std::ofstream(dir / "bad.gltf") << root.dump();
  EXPECT_TRUE(contains(input_error_of([&] { read_gltf_document(dir / "bad.gltf"); }), "bufferViews[0].buffer: must be a whole number"));
}

}  // namespace
}  // namespace gesturegen
