# libFuzzer targets for every parser of user or plugin input (scripts/fuzz.sh builds them
# with clang and runs each for a bounded time on its committed seed corpus).
foreach(target fuzz_settings fuzz_checkpoint fuzz_plugin)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE srl_experiment)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
