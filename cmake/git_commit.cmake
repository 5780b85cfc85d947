cmake_policy(VERSION 3.18)
# Writes OUTPUT (a C++ file defining taifun::kGitCommit) from `git rev-parse HEAD` of
# SOURCE_DIR, run at every build (target taifun_git_commit). The file is rewritten only when
# the commit changed, so an unchanged tree recompiles nothing.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE commit
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT commit)
  set(commit "unknown")
endif()
set(text "// Generated at build time by cmake/git_commit.cmake: do not edit.\n#include \"taifun/version.hpp\"\n\nnamespace taifun {\nconst char* const kGitCommit = \"${commit}\";\n}  // namespace taifun\n")
set(old "")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUTPUT} "${text}")
endif()
