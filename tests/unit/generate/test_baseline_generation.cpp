// Long-form generation with the baseline families: the same generate_gestures as the memory
// GAN gives each a deterministic clip of unit dir-vecs of the right length; Trimodal runs with
// the unknown speaker generation passes; the words reach the families that read them.
#include <gtest/gtest.h>

#include <cmath>

#include "core/generate/long_form_generation.h"
#include "test_support/baseline_configs.h"
#include "unit/generate/speechlike_signal.h"

using namespace gesturegen;

TEST(BaselineGeneration, EveryFamilyGivesADeterministicClipOfUnitDirVecs) {
  const HashedTextFeaturiser featuriser;
  GenerationInput input;
  input.samples = test::speechlike(5.1);  // 77 frames → 3 units (the last two seeded by the one before)
  input.words = {{"hello", 0.2, 0.9}, {"world", 1.0, 1.6}, {"again", 3.1, 3.8}};
  for (ModelFamily family : test::kBaselineFamilies) {
    GestureNetwork net(test::tiny_baseline(family));
    const PoseSequence a = generate_gestures(net, input, featuriser);
    const PoseSequence b = generate_gestures(net, input, featuriser);
    ASSERT_EQ(a.rows(), 77) << to_string(family);
    EXPECT_TRUE(a.isApprox(b, 0.f)) << to_string(family) << ": the same input must give the same clip";
    for (int f = 0; f < a.rows(); ++f)
      for (int bone = 0; bone < ted10::kBoneCount; ++bone)
        ASSERT_NEAR(bone_vector(a, f, bone).norm(), 1.f, 1e-5) << to_string(family);
    // Seq2Seq and Trimodal read the words; JointEmbedding reads speech only.
    GenerationInput silent_text = input;
    silent_text.words.clear();
    const PoseSequence c = generate_gestures(net, silent_text, featuriser);
    EXPECT_EQ(a.isApprox(c, 1e-7f), family == ModelFamily::JointEmbedding) << to_string(family);
  }
}
