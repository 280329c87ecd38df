// Where a rank stands, from torchrun's variables, Slurm's, or neither; bad values named.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "core/common/rank_layout.h"
#include "test_support/input_error_of.h"

using namespace gesturegen;

namespace {

RankLayout layout_of(const std::map<std::string, std::string>& variables) {
  return rank_layout_from_environment([&](const char* name) -> const char* {
    const auto it = variables.find(name);
    return it == variables.end() ? nullptr : it->second.c_str();
  });
}

std::string error_of(const std::map<std::string, std::string>& variables) {
  return test::input_error_of([&] { layout_of(variables); });
}

// Every field of a layout against the expected one, so a failure shows all that differ.
void expect_layout(const RankLayout& got, const RankLayout& want) {
  EXPECT_EQ(got.world, want.world);
  EXPECT_EQ(got.rank, want.rank);
  EXPECT_EQ(got.local_rank, want.local_rank);
  EXPECT_EQ(got.master_address, want.master_address);
  EXPECT_EQ(got.master_port, want.master_port);
  EXPECT_EQ(got.source, want.source);
}

}  // namespace

TEST(RankLayout, NoVariablesIsOneProcess) {
  const RankLayout layout = layout_of({});
  EXPECT_FALSE(layout.distributed());
  EXPECT_EQ(layout.world, 1);
  EXPECT_EQ(layout.rank, 0);
}

TEST(RankLayout, TorchrunVariables) {
  const RankLayout layout = layout_of({{"MASTER_ADDR", "10.0.0.7"}, {"MASTER_PORT", "29611"}, {"WORLD_SIZE", "8"},
                                       {"RANK", "5"}, {"LOCAL_RANK", "1"}});
  EXPECT_TRUE(layout.distributed());
  expect_layout(layout, {5, 8, 1, "10.0.0.7", 29611, "torchrun variables"});
}

TEST(RankLayout, SlurmVariablesTakeTheFirstHostAndTorchrunsDefaultPort) {
  const RankLayout layout = layout_of({{"SLURM_NTASKS", "4"}, {"SLURM_PROCID", "3"}, {"SLURM_LOCALID", "1"},
                                       {"SLURM_JOB_NODELIST", "gpu[07-08,11],cpu1"}});
  expect_layout(layout, {3, 4, 1, "gpu07", 29500, "Slurm"});
  // A MASTER_ADDR beside Slurm's variables wins over the node list.
  EXPECT_EQ(layout_of({{"SLURM_NTASKS", "2"}, {"SLURM_PROCID", "0"}, {"MASTER_ADDR", "head"}}).master_address, "head");
}

TEST(RankLayout, FirstHostOfNodeLists) {
  EXPECT_EQ(first_host_of_node_list("node7"), "node7");
  EXPECT_EQ(first_host_of_node_list("a1,b2"), "a1");
  EXPECT_EQ(first_host_of_node_list("rack2-n[001-016]"), "rack2-n001");
  EXPECT_EQ(first_host_of_node_list("n[3,5-6]"), "n3");
  EXPECT_THROW(first_host_of_node_list(""), InputError);
  EXPECT_THROW(first_host_of_node_list("n[01-04"), InputError);
  EXPECT_THROW(first_host_of_node_list("n[x]"), InputError);
}

TEST(RankLayout, BadValuesAreNamed) {
  EXPECT_EQ(error_of({{"WORLD_SIZE", "2"}, {"RANK", "2"}}), "environment: RANK: is 2; it must be 0 to 1");
  EXPECT_EQ(error_of({{"WORLD_SIZE", "two"}}), "environment: WORLD_SIZE: is 'two', not a whole number");
  EXPECT_EQ(error_of({{"WORLD_SIZE", "2"}}), "environment: RANK: is not set but WORLD_SIZE is 2");
  EXPECT_EQ(error_of({{"WORLD_SIZE", "2"}, {"RANK", "0"}, {"MASTER_PORT", "70000"}}),
            "environment: MASTER_PORT: is 70000; it must be 1 to 65535");
  EXPECT_EQ(error_of({{"SLURM_NTASKS", "2"}, {"SLURM_PROCID", "0"}}),
            "environment: SLURM_JOB_NODELIST: is not set: set MASTER_ADDR to rank 0's host");
}
