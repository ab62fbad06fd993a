# Writes OUTPUT (a header defining SRL_HOST_COMMIT) from `git describe` of SOURCE_DIR;
# run at every build, it rewrites the file only when the commit changes.
execute_process(COMMAND git describe --always --dirty --abbrev=12
  WORKING_DIRECTORY "${SOURCE_DIR}" OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT commit)
  set(commit "unknown")
endif()
set(content "// Generated at build time by cmake/WriteCommit.cmake.\n#define SRL_HOST_COMMIT \"${commit}\"\n")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT old STREQUAL content)
  file(WRITE "${OUTPUT}" "${content}")
endif()
