#pragma once
// Where a local bus lives: one folder per bus NAME under a private folder of the user
// (hal/local_bus/README.md, "The bus folder"), and the rules for NAME.
#include <string>

namespace quv::hal::local_bus {

/// The longest socket file name a port binds in the bus folder (".PID-SEQ-RANDOM.new" at most),
/// counted when NAME is checked against the length of a Unix socket path.
inline constexpr size_t kSocketFileNameMax = 36;

/// The folder holding every bus: $XDG_RUNTIME_DIR/quv-can when that variable is an absolute
/// path, else /tmp/quv-can-UID. `xdg_runtime_dir` may be null (unset).
std::string bus_root(const char* xdg_runtime_dir, unsigned uid);

/// bus_root() of this process's environment and user.
std::string default_bus_root();

/// "" if NAME can name a bus under `root`, else one line saying why: empty, a character other
/// than A-Z a-z 0-9 . _ - (so no '/' and no way out of the folder), a leading '.' (so not "." or
/// ".."), or too long for a Unix socket path once the folder and the socket file are added.
std::string check_bus_name(const std::string& name, const std::string& root);

/// Creates `root` (mode 0700) if it is missing and checks that it is a real folder of this user
/// that nobody else can enter, so that no other user can read, inject or squat the bus. "" or
/// one line saying what is wrong.
std::string make_private_root(const std::string& root);

}  // namespace quv::hal::local_bus
