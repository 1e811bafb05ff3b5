# One libFuzzer target per reader of user input (docs/fuzzing.md), each calling the reader the
# CLI calls. Built only with -DTRIDEM_FUZZ=ON (clang); run by scripts/fuzz.sh on the seed corpus
# tests/fuzz/corpus/<target>/.
set(tridem_fuzz_targets simulate_toml study_toml pairs_csv traces_csv bed_elevations_csv
    growth_traces_csv fit_json run_file assembly_file)
# The readers' calls, compiled once (the default suite's test_apps_fuzz_corpus compiles them too).
add_library(tridem_fuzz_readers STATIC fuzz_readers.cpp)
target_link_libraries(tridem_fuzz_readers PUBLIC tridem_app)
foreach(target ${tridem_fuzz_targets})
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE tridem_fuzz_readers)
  target_include_directories(fuzz_${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzz_targets)
foreach(target ${tridem_fuzz_targets})
  add_dependencies(fuzz_targets fuzz_${target})
endforeach()
