#pragma once
// An output directory that skein writes whole or not at all: runs, comparisons and
// problem comparisons each fill a hidden sibling staging directory, which is then
// renamed into place, so that a reader never sees a half-written directory and a
// failure leaves nothing. An earlier skein directory at the target (one holding the
// writer's `marker` file) is replaced; anything else there is refused.
//
// The siblings are ".NAME.tmp-PID-N" (staging, holding a ".skein-staging" file with
// the writer's pid and host while it fills) and ".NAME.old-PID-N" (the directory being
// replaced). A run killed part-way leaves them behind: the next write to the same
// target removes staging directories this host's dead processes left, and puts a
// retired directory whose replacement never arrived back under the target's name.
#include <filesystem>
#include <functional>
#include <string>

namespace skein {

// Throws InputError if `directory` exists and is neither empty nor a directory skein
// wrote (one holding `marker`), or if it cannot be created and written, or if its name
// or path is too long for the staging sibling and the files inside. Called before a
// run so that a long run does not fail at the very end.
void check_output_directory(const std::filesystem::path& directory, const std::string& marker);

// Writes a directory atomically: `fill` writes into a hidden sibling staging directory,
// which then replaces `directory` (an earlier one holding `marker` is swapped out and
// removed). On any failure the staging directory is removed and nothing changes.
void write_directory_atomically(const std::filesystem::path& directory, const std::string& marker,
                                const std::function<void(const std::filesystem::path&)>& fill);

}  // namespace skein
