add_executable(vdbpack_cli
  vdbpack/main.cpp
  vdbpack/CommandLine.cpp
  vdbpack/Voxelize.cpp
  vdbpack/Info.cpp
  vdbpack/Params.cpp
  vdbpack/Pack.cpp
  vdbpack/Analyze.cpp vdbpack/Aggregate.cpp
  vdbpack/Compare.cpp
  vdbpack/Export.cpp
)
set_target_properties(vdbpack_cli PROPERTIES OUTPUT_NAME vdbpack RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(vdbpack_cli PRIVATE vdbpack::vdbpack CLI11::CLI11 vdbpack_warnings)

if(VDBPACK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
