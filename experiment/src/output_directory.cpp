#include "skein/experiment/output_directory.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <climits>
#include <fstream>
#include <limits>
#include <system_error>

#include "skein/framework/error.hpp"

namespace skein {

namespace fs = std::filesystem;

namespace {

void write_marker_file(const fs::path& file, const std::string& text) {
  std::ofstream out(file);
  if (!out) throw Error("cannot write " + file.string());
  out << text;
  out.flush();
  if (!out) throw Error("failed writing " + file.string());
}

// The staging and retired siblings of a target directory: ".NAME.tmp-PID-N" and
// ".NAME.old-PID-N". The longest tag is a 10-digit pid and a 10-digit counter.
std::string sibling_prefix(const fs::path& target, const char* kind) {
  return "." + target.filename().string() + "." + kind + "-";
}
constexpr std::size_t longest_tag_chars = 21;

// The absolute target without a trailing separator ("runs/x/" names "runs/x").
fs::path normal_target(const fs::path& directory) {
  fs::path target = fs::absolute(directory).lexically_normal();
  if (!target.has_filename() && target.has_parent_path()) target = target.parent_path();
  return target;
}

// The nearest ancestor of `target` that exists (the target itself does not, or is
// about to be replaced).
fs::path existing_ancestor(const fs::path& target) {
  fs::path ancestor = target.parent_path();
  std::error_code error;
  while (!ancestor.empty() && !fs::exists(ancestor, error)) {
    if (ancestor == ancestor.parent_path()) break;
    ancestor = ancestor.parent_path();
  }
  return ancestor;
}

// What a staging directory holds while skein fills it: the writer's pid and host, so
// that a later run removes only staging directories it can prove abandoned. Removed
// before the directory is renamed into place.
constexpr const char* staging_marker = ".skein-staging";

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "";
  return name;
}

// The pid of a sibling named exactly PREFIX + PID + "-" + N, else 0.
long sibling_pid(const std::string& name, const std::string& prefix) {
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return 0;
  const char* end = name.data() + name.size();
  long pid = 0;
  const auto parsed = std::from_chars(name.data() + prefix.size(), end, pid);
  if (parsed.ec != std::errc() || pid <= 0 || pid > std::numeric_limits<pid_t>::max() ||
      parsed.ptr == end || *parsed.ptr != '-') {
    return 0;
  }
  long counter = 0;
  const auto rest = std::from_chars(parsed.ptr + 1, end, counter);
  return rest.ec == std::errc() && rest.ptr == end && rest.ptr != parsed.ptr + 1 ? pid : 0;
}

bool process_gone(long pid) { return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH; }

// A killed run leaves its staging directory: removed once its marker shows it was this
// host's and its process is gone. A retired directory whose replacement never arrived
// is put back under the target's name, and never removed.
void clean_stale_siblings(const fs::path& target) {
  std::error_code error;
  const fs::path parent = target.parent_path();
  if (!fs::is_directory(parent, error)) return;
  const std::string staging_prefix = sibling_prefix(target, "tmp");
  const std::string retired_prefix = sibling_prefix(target, "old");
  const std::string host = host_name();
  for (const auto& entry : fs::directory_iterator(parent, error)) {
    const std::string name = entry.path().filename().string();
    std::error_code ignored;
    if (const long pid = sibling_pid(name, staging_prefix); pid != 0) {
      std::ifstream marker(entry.path() / staging_marker);
      long marked_pid = 0;
      std::string marked_host;
      if (!(marker >> marked_pid >> marked_host) || marked_pid != pid || marked_host != host ||
          !process_gone(pid)) {
        continue;
      }
      fs::remove_all(entry.path(), ignored);
    } else if (const long old_pid = sibling_pid(name, retired_prefix); old_pid != 0) {
      if (process_gone(old_pid) && !fs::exists(target, ignored)) {
        fs::rename(entry.path(), target, ignored);
      }
    }
  }
}

}  // namespace

void check_output_directory(const fs::path& directory, const std::string& marker) {
  if (directory.empty()) throw InputError("the output directory name is empty; give --out DIR");
  const std::string name = quote_path(directory.string());
  const fs::path target = normal_target(directory);
  if (target.filename().empty() || target == target.root_path()) {
    throw InputError(name + ": not usable as an output directory (it has no name)");
  }
  std::error_code error;
  if (fs::exists(directory, error)) {
    if (!fs::is_directory(directory)) {
      throw InputError(name + ": exists and is not a directory");
    }
    if (!fs::is_empty(directory, error) && !fs::is_regular_file(directory / marker, error)) {
      throw InputError(name + ": exists and is not a skein output directory (no " + marker +
                       "); refusing to replace it — choose another --out");
    }
  }
  // Everything the write will need, checked before any work: a writable place to
  // create the directory and its staging sibling, and names the file system takes.
  const fs::path ancestor = existing_ancestor(target);
  if (!fs::is_directory(ancestor, error)) {
    throw InputError(name + ": cannot be created, " + ancestor.string() + " is not a directory");
  }
  long name_max = ::pathconf(ancestor.c_str(), _PC_NAME_MAX);
  if (name_max <= 0) name_max = 255;
  const std::size_t staging_chars = sibling_prefix(target, "tmp").size() + longest_tag_chars;
  for (const auto& part : target.lexically_relative(ancestor)) {
    if (part.string().size() > static_cast<std::size_t>(name_max)) {
      throw InputError(name + ": the name '" + part.string().substr(0, 40) +
                       "...' is longer than the file system's " + std::to_string(name_max) +
                       " characters");
    }
  }
  if (staging_chars > static_cast<std::size_t>(name_max)) {
    throw InputError(name +
                     ": the name is too long: skein writes through a staging "
                     "directory named ." +
                     target.filename().string().substr(0, 20) +
                     "....tmp-PID-N, and that must fit the file system's " +
                     std::to_string(name_max) + " characters (keep the name under " +
                     std::to_string(name_max - static_cast<long>(staging_chars) +
                                    static_cast<long>(target.filename().string().size())) +
                     ")");
  }
  // A real probe, not access(): it answers for root, read-only mounts and /proc alike,
  // and proves that a name as long as the staging directory's is taken.
  const fs::path probe =
      ancestor / (sibling_prefix(target, "tmp") + std::to_string(::getpid()) + "-probe" +
                  std::string(longest_tag_chars - std::to_string(::getpid()).size() - 6, '0'));
  if (::mkdir(probe.c_str(), 0700) != 0) {
    throw InputError(name + ": cannot be written: creating a directory in " + ancestor.string() +
                     " failed (" + std::generic_category().message(errno) + ")");
  }
  ::rmdir(probe.c_str());
  // runs/<solver>-seed<20 digits>/figures/<file>, under the staging name.
  constexpr std::size_t longest_inner_path_chars = 160;
  if (target.string().size() + longest_inner_path_chars > PATH_MAX) {
    throw InputError(name +
                     ": the path is too long for the files skein writes "
                     "inside it (at most " +
                     std::to_string(PATH_MAX - longest_inner_path_chars) + " characters)");
  }
}

void write_directory_atomically(const fs::path& directory, const std::string& marker,
                                const std::function<void(const fs::path&)>& fill) {
  check_output_directory(directory, marker);
  const fs::path target = normal_target(directory);
  const fs::path parent = target.parent_path();
  fs::create_directories(parent);
  clean_stale_siblings(target);
  static std::atomic<int> counter = 0;
  const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(++counter);
  const fs::path staging = parent / (sibling_prefix(target, "tmp") + tag);
  const fs::path retired = parent / (sibling_prefix(target, "old") + tag);
  try {
    fs::create_directory(staging);
    write_marker_file(staging / staging_marker,
                      std::to_string(::getpid()) + " " + host_name() + "\n");
    fill(staging);
    fs::remove(staging / staging_marker);
    const bool replacing = fs::exists(target);
    if (replacing) fs::rename(target, retired);
    fs::rename(staging, target);
    if (replacing) fs::remove_all(retired);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    if (fs::exists(retired, ignored) && !fs::exists(target, ignored)) {
      fs::rename(retired, target, ignored);
    }
    throw;
  }
}

}  // namespace skein
