#include "core/common/rank_layout.h"

#include "core/common/input_error.h"
#include "core/common/whole_number.h"

namespace gesturegen {

namespace {

int integer_variable(const EnvironmentLookup& lookup, const char* name, int minimum, int maximum) {
  const char* text = lookup(name);
  const std::string value = text ? text : "";
  const std::optional<int> parsed = whole_number(value);
  if (!parsed) throw InputError("environment", name, "is '" + value + "', not a whole number");
  const int number = *parsed;
  if (number < minimum || number > maximum)
    throw InputError("environment", name,
                     "is " + value + "; it must be " + std::to_string(minimum) + " to " + std::to_string(maximum));
  return number;
}

bool is_set(const EnvironmentLookup& lookup, const char* name) {
  const char* text = lookup(name);
  return text && *text;
}

}  // namespace

std::string first_host_of_node_list(const std::string& node_list) {
  // Hosts are separated by commas outside brackets; a bracket holds ranges "03-05" and single
  // numbers whose zero padding is part of the name.
  std::string host;
  size_t i = 0;
  for (; i < node_list.size() && node_list[i] != ',' && node_list[i] != '['; ++i) host += node_list[i];
  if (i < node_list.size() && node_list[i] == '[') {
    const size_t close = node_list.find(']', i);
    if (close == std::string::npos)
      throw InputError("SLURM_JOB_NODELIST", "", "'" + node_list + "' opens a '[' it never closes");
    const std::string first = node_list.substr(i + 1, node_list.find_first_of(",-]", i + 1) - i - 1);
    if (first.empty() || first.find_first_not_of("0123456789") != std::string::npos)
      throw InputError("SLURM_JOB_NODELIST", "", "'" + node_list + "' has a bracket that does not start with a number");
    host += first;
  }
  if (host.empty()) throw InputError("SLURM_JOB_NODELIST", "", "'" + node_list + "' names no host");
  return host;
}

RankLayout rank_layout_from_environment(const EnvironmentLookup& lookup) {
  RankLayout layout;
  constexpr int kMaxRanks = 1 << 20;
  if (is_set(lookup, "WORLD_SIZE")) {
    layout.source = "torchrun variables";
    layout.world = integer_variable(lookup, "WORLD_SIZE", 1, kMaxRanks);
    layout.rank = is_set(lookup, "RANK") ? integer_variable(lookup, "RANK", 0, layout.world - 1) : 0;
    layout.local_rank = is_set(lookup, "LOCAL_RANK") ? integer_variable(lookup, "LOCAL_RANK", 0, kMaxRanks) : 0;
    if (layout.world > 1 && !is_set(lookup, "RANK"))
      throw InputError("environment", "RANK", "is not set but WORLD_SIZE is " + std::to_string(layout.world));
  } else if (is_set(lookup, "SLURM_NTASKS")) {
    layout.source = "Slurm";
    layout.world = integer_variable(lookup, "SLURM_NTASKS", 1, kMaxRanks);
    layout.rank = integer_variable(lookup, "SLURM_PROCID", 0, layout.world - 1);
    layout.local_rank = is_set(lookup, "SLURM_LOCALID") ? integer_variable(lookup, "SLURM_LOCALID", 0, kMaxRanks) : 0;
    if (!is_set(lookup, "MASTER_ADDR")) {
      if (!is_set(lookup, "SLURM_JOB_NODELIST"))
        throw InputError("environment", "SLURM_JOB_NODELIST", "is not set: set MASTER_ADDR to rank 0's host");
      layout.master_address = first_host_of_node_list(lookup("SLURM_JOB_NODELIST"));
    }
  } else {
    return layout;
  }
  if (is_set(lookup, "MASTER_ADDR")) layout.master_address = lookup("MASTER_ADDR");
  if (is_set(lookup, "MASTER_PORT")) layout.master_port = integer_variable(lookup, "MASTER_PORT", 1, 65535);
  return layout;
}

}  // namespace gesturegen
