#include "quv/hal/local_bus_dir.hpp"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

namespace quv::hal::local_bus {

std::string bus_root(const char* xdg_runtime_dir, unsigned uid) {
  if (xdg_runtime_dir && xdg_runtime_dir[0] == '/') return std::string(xdg_runtime_dir) + "/quv-can";
  return "/tmp/quv-can-" + std::to_string(uid);
}

std::string default_bus_root() { return bus_root(getenv("XDG_RUNTIME_DIR"), unsigned(getuid())); }

std::string check_bus_name(const std::string& name, const std::string& root) {
  if (name.empty()) return "the local bus name is empty (expected local:NAME, e.g. local:quv)";
  for (char c : name) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '-';
    if (!ok)
      return "the local bus name '" + name + "' has the character '" + std::string(1, c) +
             "': only A-Z a-z 0-9 . _ - are allowed";
  }
  if (name[0] == '.') return "the local bus name '" + name + "' starts with '.': it must not";
  const size_t path_bytes = root.size() + 1 + name.size() + 1 + kSocketFileNameMax;
  const size_t limit = sizeof(sockaddr_un{}.sun_path) - 1;
  if (path_bytes > limit)
    return "the local bus name '" + name + "' is too long: its socket paths in " + root + " take up to " +
           std::to_string(path_bytes) + " bytes, a Unix socket path at most " + std::to_string(limit);
  return "";
}

std::string make_private_root(const std::string& root) {
  if (mkdir(root.c_str(), 0700) != 0 && errno != EEXIST)
    return "cannot create the local bus folder " + root + ": " + strerror(errno);
  struct stat st {};
  if (lstat(root.c_str(), &st) != 0) return "cannot read the local bus folder " + root + ": " + strerror(errno);
  if (!S_ISDIR(st.st_mode)) return "the local bus folder " + root + " is not a folder (a link or a file): remove it";
  if (st.st_uid != getuid())
    return "the local bus folder " + root + " belongs to user " + std::to_string(st.st_uid) + ", not to you (" +
           std::to_string(getuid()) + "): remove it, or set XDG_RUNTIME_DIR";
  if (st.st_mode & 077)
    return "the local bus folder " + root + " is open to other users (mode " + std::to_string((st.st_mode >> 6) & 7) +
           std::to_string((st.st_mode >> 3) & 7) + std::to_string(st.st_mode & 7) + "): chmod 700 it";
  return "";
}

}  // namespace quv::hal::local_bus
