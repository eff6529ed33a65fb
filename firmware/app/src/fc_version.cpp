// The only file compiled with the version definitions (fc_version.cmake), so that a new commit
// recompiles this file and nothing else.
#include "quv/fw/fc_version.hpp"

#if !defined(QUV_VERSION_MAJOR) || !defined(QUV_VERSION_MINOR)
#error "QUV_VERSION_MAJOR and QUV_VERSION_MINOR come from fc_version.cmake"
#endif

namespace quv::fw {

FcVersion fc_version() {
  FcVersion v;
  v.major = QUV_VERSION_MAJOR;
  v.minor = QUV_VERSION_MINOR;
#ifdef QUV_VCS_COMMIT
  v.vcs_commit_known = true;
  v.vcs_commit = QUV_VCS_COMMIT;
#endif
  return v;
}

}  // namespace quv::fw
