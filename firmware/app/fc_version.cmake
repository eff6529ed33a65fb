# The version FcNode reports in GetNodeInfo (fc_version.hpp): the project's major.minor, and the
# commit of the checkout at configure time (`git rev-parse --short=8 HEAD`, read-only). Outside a
# git checkout, or without git, QUV_VCS_COMMIT is left undefined and the commit reported as unknown.
# Set on fc_version.cpp alone: a new commit re-runs cmake (below) and recompiles that one file.
set(_quv_commit_defs "")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --short=8 HEAD
                  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                  OUTPUT_VARIABLE _quv_commit RESULT_VARIABLE _quv_git_rc
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_quv_git_rc EQUAL 0 AND _quv_commit MATCHES "^[0-9a-f]+$")
    # --short=8 gives more digits when 8 are ambiguous; vcs_commit is 32 bits.
    string(SUBSTRING "${_quv_commit}" 0 8 _quv_commit)
    set(_quv_commit_defs "QUV_VCS_COMMIT=0x${_quv_commit}u")
    # A commit or a checkout moves HEAD or its branch: configure again at the next build, so the
    # commit reported is never an older one.
    execute_process(COMMAND "${GIT_EXECUTABLE}" symbolic-ref -q HEAD WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                    OUTPUT_VARIABLE _quv_ref OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    foreach(_quv_path HEAD ${_quv_ref} packed-refs)
      execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --path-format=absolute --git-path ${_quv_path}
                      WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" OUTPUT_VARIABLE _quv_file
                      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      if(_quv_file AND EXISTS "${_quv_file}")
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_quv_file}")
      endif()
    endforeach()
  endif()
endif()
if(_quv_commit_defs STREQUAL "")
  message(STATUS "quv-fc version: ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}, commit unknown (not a git checkout)")
else()
  message(STATUS "quv-fc version: ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}, commit ${_quv_commit}")
endif()
set_source_files_properties("${CMAKE_CURRENT_LIST_DIR}/src/fc_version.cpp" PROPERTIES COMPILE_DEFINITIONS
  "QUV_VERSION_MAJOR=${PROJECT_VERSION_MAJOR};QUV_VERSION_MINOR=${PROJECT_VERSION_MINOR};${_quv_commit_defs}")
