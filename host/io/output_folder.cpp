#include "io/output_folder.hpp"

#include <unistd.h>

#include <algorithm>
#include <system_error>

#include "io/frame_source.hpp"

namespace ratslam {
namespace fs = std::filesystem;
namespace {

bool matches(const std::string& name, const std::string& pattern) {
  const auto star = pattern.find('*');
  if (star == std::string::npos) return name == pattern;
  const std::string prefix = pattern.substr(0, star), suffix = pattern.substr(star + 1);
  return name.size() >= prefix.size() + suffix.size() &&
         name.compare(0, prefix.size(), prefix) == 0 &&
         name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool is_output(const std::string& name, const std::vector<std::string>& outputs) {
  const std::string partial = ".partial";
  const bool temporary = name.size() > partial.size() &&
                         name.compare(name.size() - partial.size(), partial.size(), partial) == 0;
  const std::string base = temporary ? name.substr(0, name.size() - partial.size()) : name;
  return std::any_of(outputs.begin(), outputs.end(),
                     [&](const std::string& p) { return matches(base, p); });
}

std::string list(const std::vector<std::string>& names) {
  std::string text;
  const std::size_t shown = std::min<std::size_t>(names.size(), 5);
  for (std::size_t i = 0; i < shown; ++i) text += (i ? ", " : "") + names[i];
  if (names.size() > shown) text += ", ... (" + std::to_string(names.size()) + " in all)";
  return text;
}

// The first ancestor that exists must be a folder we may write into, else making `path` fails
// with a message that names neither.
void check_can_create(const fs::path& path) {
  fs::path existing = fs::absolute(path).parent_path();
  std::error_code ec;
  while (!existing.empty() && !fs::exists(existing, ec)) existing = existing.parent_path();
  if (existing.empty()) return;
  if (!fs::is_directory(existing, ec))
    throw InputError("cannot make the output folder '" + path.string() + "': '" +
                     existing.string() + "' is a file, not a folder");
  if (::access(existing.c_str(), W_OK) != 0)
    throw InputError("cannot make the output folder '" + path.string() +
                     "': no permission to "
                     "write in '" +
                     existing.string() + "'");
}

}  // namespace

std::vector<std::string> OutputFolder::matching(const fs::path& folder,
                                                const std::vector<std::string>& outputs) {
  std::vector<std::string> found;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (is_output(name, outputs)) found.push_back(name);
  }
  std::sort(found.begin(), found.end());
  return found;
}

OutputFolder::OutputFolder(const std::string& path, std::vector<std::string> outputs,
                           bool overwrite)
    : path_(path), outputs_(std::move(outputs)) {
  if (path.empty()) throw InputError("no output folder given");
  std::error_code ec;
  if (fs::exists(path_, ec)) {
    if (!fs::is_directory(path_, ec))
      throw InputError("output folder '" + path + "' is a file, not a folder");
    if (::access(path_.c_str(), W_OK) != 0)
      throw InputError("output folder '" + path + "': no permission to write in it");
    const std::vector<std::string> earlier = matching(path_, outputs_);
    if (!earlier.empty() && !overwrite)
      throw InputError("output folder '" + path + "' holds an earlier run's outputs (" +
                       list(earlier) + "): give --overwrite to replace them, or another folder");
    for (const std::string& name : earlier) {
      fs::remove_all(path_ / name, ec);
      if (ec)
        throw InputError("cannot remove the earlier output '" + (path_ / name).string() +
                         "': " + ec.message());
    }
    return;
  }
  check_can_create(path_);
  fs::create_directories(path_, ec);
  if (ec) throw InputError("cannot make the output folder '" + path + "': " + ec.message());
  created_ = true;
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ec;
  for (const std::string& name : matching(path_, outputs_)) fs::remove_all(path_ / name, ec);
  if (created_ && fs::is_empty(path_, ec)) fs::remove(path_, ec);
}

}  // namespace ratslam
