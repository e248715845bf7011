# ctest tests (label "fuzz") that run the libFuzzer binaries of a separate
# clang tree, SSPC_FUZZ_BUILD_DIR (scripts/setup.sh makes build-fuzz):
#   fuzz_replay:<target>  every file of the committed corpus, once;
#   fuzz_run:<target>     mutation from that corpus for a bounded time with a
#                         fixed seed; new inputs go to the build tree, never
#                         to the source tree, and so do crash artefacts.
# A finding fails the test and leaves its input under
# <build>/tests/fuzz-artifacts/ to be replayed with the target.
set(SSPC_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz_run test mutates for")
include(${CMAKE_CURRENT_LIST_DIR}/fuzz_targets.cmake)

set(fuzz_bin "${SSPC_FUZZ_BUILD_DIR}/tests/fuzz")
set(fuzz_work "${PROJECT_BINARY_DIR}/tests/fuzz-work")
# Memory (MB) and per-input time (s) past which an input counts as a finding.
set(fuzz_limits -rss_limit_mb=2048 -timeout=60)
foreach(entry ${SSPC_FUZZ_TARGETS})
  string(REPLACE ":" ";" entry "${entry}")
  list(GET entry 0 target)
  list(GET entry 1 corpus)
  set(seeds "${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/${corpus}")
  file(MAKE_DIRECTORY "${fuzz_work}/${target}" "${PROJECT_BINARY_DIR}/tests/fuzz-artifacts")
  set(artifacts -artifact_prefix=${PROJECT_BINARY_DIR}/tests/fuzz-artifacts/${target}-)
  add_test(NAME fuzz_replay:${target}
           COMMAND ${fuzz_bin}/${target} -runs=0 ${fuzz_limits} ${artifacts} ${seeds})
  add_test(NAME fuzz_run:${target}
           COMMAND ${fuzz_bin}/${target} -max_total_time=${SSPC_FUZZ_SECONDS} -seed=1
                   -print_final_stats=1 ${fuzz_limits} ${artifacts} ${fuzz_work}/${target} ${seeds})
  set_tests_properties(fuzz_replay:${target} fuzz_run:${target} PROPERTIES
                       LABELS fuzz TIMEOUT 300 WORKING_DIRECTORY ${fuzz_work})
endforeach()
