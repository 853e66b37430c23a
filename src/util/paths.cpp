#include "util/paths.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <stdexcept>

namespace rf {

std::string directory_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}

void check_destination(const std::string& path, const std::string& flag, const std::string& probe) {
  const std::string dir = directory_of(path), at = flag + " " + path + ": ";
  struct stat sb;
  if (stat(dir.c_str(), &sb) != 0) throw std::invalid_argument(at + "directory '" + dir + "' does not exist");
  if (!S_ISDIR(sb.st_mode)) throw std::invalid_argument(at + "'" + dir + "' is not a directory");
  if (stat(path.c_str(), &sb) == 0 && S_ISDIR(sb.st_mode)) throw std::invalid_argument(at + "is a directory");
  if (stat(path.c_str(), &sb) == 0 && !S_ISREG(sb.st_mode))
    throw std::invalid_argument(at + "exists and is not a regular file");
  const std::string base = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  const long name_max = pathconf(dir.c_str(), _PC_NAME_MAX);
  if (name_max > 0 && base.size() > static_cast<size_t>(name_max))
    throw std::invalid_argument(at + "the file name is longer than this file system allows (" +
                                std::to_string(name_max) + " bytes)");
  // The one test that tells: create the writer's temporary file, and remove it.
  const int fd = open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    if (err == EEXIST) return;  // this process writes there already: it was writable
    throw std::invalid_argument(at + "cannot create a file in '" + dir + "': " + std::strerror(err));
  }
  close(fd);
  unlink(probe.c_str());
}

namespace {

std::string this_host() {
  char host[256] = {0};
  if (gethostname(host, sizeof host - 1) != 0 || !host[0]) std::strcpy(host, "host");
  for (char* c = host; *c; ++c)
    if (*c == '/' || *c == '-') *c = '_';
  return host;
}

bool process_gone(const std::string& digits) {
  if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return false;
  const pid_t pid = static_cast<pid_t>(std::stol(digits));
  return pid > 0 && pid != getpid() && kill(pid, 0) != 0 && errno == ESRCH;
}

}  // namespace

std::string temporary_for(const std::string& target, const std::string& kind, const std::string& ext) {
  const std::string dir = directory_of(target);
  return (dir == "/" ? "" : dir) + "/.rayfilm-" + kind + "-" + this_host() + "-" + std::to_string(getpid()) + "." + ext;
}

void remove_stale_temporaries(const std::string& dir, const std::string& kind) {
  DIR* d = opendir(dir.c_str());
  if (!d) return;
  const std::string prefix = ".rayfilm-" + kind + "-", mine = prefix + this_host() + "-";
  const std::string base = dir == "/" ? "" : dir;
  while (const dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    const size_t dot = name.find_last_of('.');
    if (name.rfind(prefix, 0) != 0 || dot == std::string::npos || dot < prefix.size()) continue;
    const std::string path = base + "/" + name;
    if (name.rfind(mine, 0) == 0) {
      if (process_gone(name.substr(mine.size(), dot - mine.size()))) unlink(path.c_str());
      continue;
    }
    // a name without a host (rayfilm before it had one): its own process may run elsewhere
    struct stat sb;
    if (process_gone(name.substr(prefix.size(), dot - prefix.size())) && stat(path.c_str(), &sb) == 0 &&
        time(nullptr) - sb.st_mtime > 3600)
      unlink(path.c_str());
  }
  closedir(d);
}

void require_regular_file(const std::string& path, const std::string& what) {
  struct stat sb;
  const std::string at = what.empty() ? path : what + " " + path;
  if (path.empty()) throw std::invalid_argument((what.empty() ? "a file" : what) + ": the file name is empty");
  if (stat(path.c_str(), &sb) != 0)
    throw std::invalid_argument(at + ": " + (errno == ENOENT ? std::string("does not exist") : std::strerror(errno)));
  if (S_ISDIR(sb.st_mode)) throw std::invalid_argument(at + ": is a directory");
  if (!S_ISREG(sb.st_mode)) throw std::invalid_argument(at + ": is not a regular file (a FIFO, socket or device)");
}

FileRoles::Key FileRoles::key_of(const std::string& path) {
  Key k;
  struct stat sb;
  if (stat(path.c_str(), &sb) == 0) {
    k.exists = true;
    k.dev = static_cast<unsigned long long>(sb.st_dev);
    k.ino = static_cast<unsigned long long>(sb.st_ino);
  }
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(path, ec);
  const std::filesystem::path canon = ec ? std::filesystem::path(path) : std::filesystem::weakly_canonical(abs, ec);
  k.absolute = (ec ? abs : canon).lexically_normal().string();
  return k;
}

bool FileRoles::Key::same(const Key& o) const {
  if (exists && o.exists) return dev == o.dev && ino == o.ino;
  return absolute == o.absolute;
}

void FileRoles::input(const std::string& path, const std::string& what) {
  m_entries.push_back({key_of(path), what, true});
}

bool FileRoles::is_input(const std::string& path) const {
  const Key k = key_of(path);
  for (const Entry& e : m_entries)
    if (e.input && e.key.same(k)) return true;
  return false;
}

void FileRoles::output(const std::string& path, const std::string& flag) {
  const Key k = key_of(path);
  for (const Entry& e : m_entries) {
    if (!e.key.same(k)) continue;
    if (e.input)
      throw std::invalid_argument(flag + " " + path + ": that is a file this command reads (" + e.label +
                                  "); rayfilm never writes over its inputs");
    throw std::invalid_argument(flag + " " + path + ": the same file as " + e.label);
  }
  m_entries.push_back({k, flag + " " + path, false});
}

}  // namespace rf
