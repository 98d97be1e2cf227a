#include "store/leftover_creations.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

namespace ratslam::store {
namespace {

namespace fs = std::filesystem;

// SQLite's unix locks are POSIX locks on bytes 0x40000000 .. +511 of the database file (its
// PENDING, RESERVED and SHARED bytes, os_unix.c): a creator that is alive holds one while its
// transaction runs, a killed one holds none (the kernel drops a process's locks when it dies).
bool locked_by_another_process(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  lock.l_start = 0x40000000;
  lock.l_len = 512;
  const bool locked = ::fcntl(fd, F_GETLK, &lock) == 0 && lock.l_type != F_UNLCK;
  ::close(fd);
  return locked;
}

// "<digits>" or "<digits>-journal": what follows "<name>.creating-" in a leftover's name; sets
// `journal` for the second.
bool is_creation_suffix(const std::string& suffix, bool& journal) {
  std::string digits = suffix;
  const std::string kJournal = "-journal";
  journal = digits.size() > kJournal.size() &&
            digits.compare(digits.size() - kJournal.size(), kJournal.size(), kJournal) == 0;
  if (journal) digits.resize(digits.size() - kJournal.size());
  return !digits.empty() &&
         std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c); });
}

}  // namespace

std::vector<std::string> remove_leftover_creations(const std::string& path) {
  std::vector<std::string> removed;
  const fs::path store(path);
  const fs::path folder = store.parent_path().empty() ? fs::path(".") : store.parent_path();
  const std::string prefix = store.filename().string() + ".creating-";
  std::error_code ec;
  fs::directory_iterator it(folder, ec);
  if (ec) return removed;
  std::vector<fs::path> journals;
  for (const fs::directory_entry& entry : it) {
    const std::string name = entry.path().filename().string();
    bool journal = false;
    if (name.compare(0, prefix.size(), prefix) != 0 ||
        !is_creation_suffix(name.substr(prefix.size()), journal) || !entry.is_regular_file(ec))
      continue;
    if (journal) {
      journals.push_back(entry.path());  // after its database, which tells whether it is live
      continue;
    }
    if (locked_by_another_process(entry.path())) continue;
    if (fs::remove(entry.path(), ec)) removed.push_back(entry.path().string());
  }
  for (const fs::path& journal : journals) {
    std::string database = journal.string();
    database.resize(database.size() - std::string("-journal").size());
    if (fs::exists(database, ec)) continue;  // a live creation's (its database was kept)
    if (fs::remove(journal, ec)) removed.push_back(journal.string());
  }
  return removed;
}

}  // namespace ratslam::store
