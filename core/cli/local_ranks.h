#pragma once
// `gesturegen train --nproc N`: N ranks of one data-parallel run on this machine, started and
// supervised the way torchrun's local launcher does it (docs/training.md).
#include <string>
#include <vector>

namespace gesturegen::cli {

// Runs `argv` (this program's own command line without --nproc) as ranks 0..nproc−1, each with
// torchrun's variables set (MASTER_ADDR=127.0.0.1, a free MASTER_PORT, WORLD_SIZE, RANK,
// LOCAL_RANK, LOCAL_WORLD_SIZE), and waits for them. SIGINT and SIGTERM reach every rank as
// SIGINT (each saves and stops at the same batch). When a rank fails, the others are given
// `grace_seconds` to notice and stop on their own, then killed. Returns 0 when every rank
// succeeded, else the exit status of the first rank that failed (1 for one a signal ended).
int run_local_ranks(const std::vector<std::string>& argv, int nproc, int grace_seconds);

}  // namespace gesturegen::cli
