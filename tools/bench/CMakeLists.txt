# Benchmark programs: figures, never pass/fail (VDBPACK_BUILD_BENCHMARKS, on by default).
add_executable(vdbpack_voxelize_bench VoxelizeBench.cpp)
set_target_properties(vdbpack_voxelize_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(vdbpack_voxelize_bench PRIVATE vdbpack::vdbpack vdbpack_warnings)
