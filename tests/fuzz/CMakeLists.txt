# libFuzzer harnesses of the readers of outside input (VDBPACK_FUZZ=ON, clang with
# VDBPACK_SANITIZE=ON: tools/sanitize.sh configures it, tools/fuzz.sh runs them).
# Each harness fuzz_NAME (in build/fuzz/) has its seed corpus in corpus/NAME/; the ctest
# fuzz_replay_NAME runs every input of it once, the regression inputs of past findings
# among them.
function(vdbpack_fuzz_harness name source)
  add_executable(fuzz_${name} ${source})
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  target_link_libraries(fuzz_${name} PRIVATE vdbpack::vdbpack vdbpack_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz_replay_${name}
           COMMAND fuzz_${name} -runs=0 -timeout=30 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz TIMEOUT 600
                       ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tools/lsan.supp")
endfunction()

vdbpack_fuzz_harness(bed_file FuzzBedFile.cpp)
vdbpack_fuzz_harness(overrides FuzzOverrides.cpp)
vdbpack_fuzz_harness(pose_table FuzzPoseTable.cpp)
vdbpack_fuzz_harness(mesh FuzzMesh.cpp)
vdbpack_fuzz_harness(vdb_header FuzzVdbHeader.cpp)
