# Writes OUT (a header defining DEM_CODE_VERSION: "VERSION (commit)") from the checkout SRC, at
# every build, touching it only when the text changes. The commit is `git describe --dirty`, so a
# build from uncommitted changes says so.
execute_process(COMMAND git -C ${SRC} describe --always --dirty --abbrev=7
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT commit)
  set(commit "unknown commit")
endif()
set(text "#pragma once\n#define DEM_CODE_VERSION \"${VERSION} (${commit})\"\n")
set(old "")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
