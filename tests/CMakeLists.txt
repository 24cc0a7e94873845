find_package(GTest REQUIRED)
include(GoogleTest)

# ThreadSanitizer (VDBPACK_TSAN, tools/sanitize.sh --thread): only the tests of the code
# that runs in parallel (the engine's parallel step, its resumes on 1 to 8 threads, its
# turns and occupancy, the parallel mesh inside tests, voxelisation and grid build), in a
# binary of their own, so that the instrumented build compiles no more than it runs.
if(VDBPACK_TSAN)
  add_executable(vdbpack_tsan_tests
    TestMain.cpp
    packing/PackerTest.cpp
    packing/PackerCheckpointTest.cpp
    packing/TurnTest.cpp
    packing/OccupancyTest.cpp
    shape/MeshShapeTest.cpp
    shape/MeshVoxelizeTest.cpp
    shape/MeshResampleTest.cpp
    grid/GridBuildTest.cpp
  )
  target_include_directories(vdbpack_tsan_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(vdbpack_tsan_tests PRIVATE VDBPACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(vdbpack_tsan_tests PRIVATE vdbpack::vdbpack GTest::gtest vdbpack_warnings)
  # VDBPACK_TSAN_TBB_LIB: the folder of a libtbb.so.12 built with ThreadSanitizer
  # (tools/tsan-tbb.sh), loaded in place of Debian's by the tests, and by OpenVDB in them.
  set(tsanEnvironment "")
  if(VDBPACK_TSAN_TBB_LIB)
    set(tsanEnvironment "LD_LIBRARY_PATH=${VDBPACK_TSAN_TBB_LIB}")
  endif()
  gtest_discover_tests(vdbpack_tsan_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 900 ENVIRONMENT "${tsanEnvironment}")
  return()
endif()

add_executable(vdbpack_tests
  TestMain.cpp
  FormatTest.cpp
  shape/AnalyticShapesTest.cpp
  shape/MeshShapeTest.cpp
  shape/MeshCrossingsTest.cpp
  shape/MeshVoxelizeTest.cpp
  shape/MeshResampleTest.cpp
  container/ContainerTest.cpp
  grid/VoxelSetTest.cpp
  grid/GridBuildTest.cpp
  io/BedFileTest.cpp
  io/BedOptionsTest.cpp
  io/BedBuildTest.cpp
  io/VdbFileTest.cpp
  io/AnalyzeVdbTest.cpp
  io/AnalyzePosesTest.cpp
  io/PelletsCsvTest.cpp
  io/ReplicatesTest.cpp
  io/CheckpointTest.cpp
  io/SurfaceExportTest.cpp
  packing/PackerTest.cpp
  packing/PackerCheckpointTest.cpp
  packing/PhysicsTest.cpp
  packing/OccupancyTest.cpp
  packing/TurnTest.cpp
  packing/MotionModelTest.cpp
  packing/SupportTest.cpp
  packing/DescentTest.cpp
  packing/RandomTest.cpp
  analysis/VoidageTest.cpp analysis/OrientationTest.cpp analysis/AnalysisOutputTest.cpp analysis/AnalyzeCliTest.cpp analysis/StructureTest.cpp analysis/ReportViewTest.cpp
  analysis/CompareTest.cpp
  cli/CliTest.cpp cli/ValidationSmokeTest.cpp
  cli/CompareCliTest.cpp
)
target_include_directories(vdbpack_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(vdbpack_tests PRIVATE
  VDBPACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VDBPACK_BINARY="$<TARGET_FILE:vdbpack_cli>")
target_link_libraries(vdbpack_tests PRIVATE vdbpack::vdbpack GTest::gtest ZLIB::ZLIB vdbpack_warnings)
gtest_discover_tests(vdbpack_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The report rules of tools/validate.py (any Python 3.11+, no pyopenvdb needed).
find_package(Python3 3.11 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME validate_py COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/test_validate.py)
  # The tools' shared package (tools/vdbpack_tools), its analyses through this build's binary.
  add_test(NAME vdbpack_tools_py COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/test_vdbpack_tools.py)
  set_tests_properties(vdbpack_tools_py PROPERTIES ENVIRONMENT "VDBPACK_BINARY=$<TARGET_FILE:vdbpack_cli>")
  # The one-way layers (docs/architecture.md): the check itself, and its tests.
  add_test(NAME check_layers COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check-layers.py)
  add_test(NAME check_layers_py COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/test_check_layers.py)
  # No committed doc or example names a path of one machine (tools/check-paths.py), and its tests.
  add_test(NAME check_paths COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check-paths.py --root ${PROJECT_SOURCE_DIR})
  add_test(NAME check_paths_py COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/test_check_paths.py)
else()
  message(WARNING "Python 3.11 not found: the tools/validate.py tests are not run")
endif()

# tools/ring-nesting.py overlap on pose tables with known answers (needs numpy: Debian's
# /usr/bin/python3 with python3-numpy, which tools/setup.sh installs).
find_program(NUMPY_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NUMPY_PYTHON3)
  execute_process(COMMAND ${NUMPY_PYTHON3} -c "import numpy" RESULT_VARIABLE _numpy_missing OUTPUT_QUIET ERROR_QUIET)
endif()
if(NUMPY_PYTHON3 AND NOT _numpy_missing)
  add_test(NAME ring_nesting_py COMMAND ${NUMPY_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/test_ring_nesting.py)
else()
  message(WARNING "/usr/bin/python3 with numpy not found: the tools/ring-nesting.py tests are not run")
endif()

# The 3-D view of report.html in headless chromium with SwiftShader WebGL
# (tools/check-report-view.py; chromium and libjs-three come from tools/setup.sh).
find_program(CHROMIUM_PROGRAM NAMES chromium chromium-browser)
find_program(VIEW_PYTHON3 python3)
if(CHROMIUM_PROGRAM AND VIEW_PYTHON3)
  add_test(NAME report_view
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analysis/test-report-view.sh $<TARGET_FILE:vdbpack_cli>
                   ${PROJECT_SOURCE_DIR} ${VIEW_PYTHON3})
  set_tests_properties(report_view PROPERTIES TIMEOUT 300 PROCESSORS 2)
else()
  message(WARNING "chromium or python3 not found: the report's 3-D view is not tested (tools/setup.sh installs chromium)")
endif()

# tools/cluster/make-array.sh end to end against a fake sbatch (bash, coreutils, awk; docs/cluster.md).
find_program(BASH_PROGRAM bash)
if(BASH_PROGRAM)
  add_test(NAME cluster_make_array
           COMMAND ${BASH_PROGRAM} ${PROJECT_SOURCE_DIR}/tests/cluster/test-make-array.sh $<TARGET_FILE:vdbpack_cli>)
  set_tests_properties(cluster_make_array PROPERTIES TIMEOUT 180 PROCESSORS 2)
  # tools/bench/same-beds.sh: same binary twice, a binary that packs another bed, one that fails.
  add_test(NAME bench_same_beds
           COMMAND ${BASH_PROGRAM} ${PROJECT_SOURCE_DIR}/tests/bench/test-same-beds.sh $<TARGET_FILE:vdbpack_cli>)
  set_tests_properties(bench_same_beds PROPERTIES TIMEOUT 300 PROCESSORS 2)
endif()
