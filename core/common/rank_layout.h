#pragma once
// Where one process stands in a data-parallel training run (docs/training.md): its rank, how
// many ranks there are and where rank 0 listens for the rendezvous. Read from the variables
// the launchers people already use set: torchrun's (MASTER_ADDR, MASTER_PORT, WORLD_SIZE,
// RANK, LOCAL_RANK; `gesturegen train --nproc N` sets the same) or, under `srun`, Slurm's
// (SLURM_PROCID, SLURM_NTASKS, SLURM_LOCALID, the first host of SLURM_JOB_NODELIST).
// Torch-free: the CLI reads it before it opens the networks library.
#include <functional>
#include <string>

namespace gesturegen {

struct RankLayout {
  int rank = 0, world = 1, local_rank = 0;
  std::string master_address = "127.0.0.1";
  int master_port = 29500;  // torchrun's default
  std::string source = "single process";  // "torchrun variables", "Slurm", …, for the log

  bool distributed() const { return world > 1; }
};

// The value of an environment variable, or nullptr (std::getenv; tests pass their own).
using EnvironmentLookup = std::function<const char*(const char*)>;

// torchrun's variables when WORLD_SIZE is set, else Slurm's when SLURM_NTASKS is set (a
// MASTER_ADDR/MASTER_PORT beside them wins over the node list and the default port), else one
// process. Throws InputError naming the variable for a value that is not a number, a rank
// outside 0..WORLD_SIZE−1, a port outside 1..65535 or a node list without a host.
RankLayout rank_layout_from_environment(const EnvironmentLookup& lookup);

// The first host of a Slurm node list: "gpu[03-05,09],cpu1" → "gpu03", "node7" → "node7".
// Throws InputError("SLURM_JOB_NODELIST", …) for an empty or malformed list.
std::string first_host_of_node_list(const std::string& node_list);

}  // namespace gesturegen
