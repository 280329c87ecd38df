#pragma once
// espeak-ng work in a child process. espeak-ng keeps state in globals that no API call resets
// (e.g. the pitch-flutter phase), so a second synthesis in one process differs slightly from
// the first, and no two threads may use it at once. Everything that calls espeak-ng (the voice,
// the letter-to-sound fallback of the aligner) therefore runs its calls here: the process
// forks, `work` runs in the child from espeak-ng's pristine state and returns bytes, which come
// back through a pipe. A mutex lets one such child run at a time (bounded memory, no races).
#include <functional>
#include <string>

namespace gesturegen {

// Returns what `work` returned in the child. `work` must not throw (the child has no way to
// report an exception other than its exit code) and must not touch the parent's objects beyond
// reading its arguments. Throws std::runtime_error naming `what` when fork/pipe fail or the
// child dies without answering.
std::string run_espeak_process(const std::function<std::string()>& work, const std::string& what);

}  // namespace gesturegen
