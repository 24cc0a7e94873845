configure_file(VersionConfig.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/VersionConfig.h @ONLY)

add_library(vdbpack STATIC
  Version.cpp
  Files.cpp
  Format.cpp
  shape/Shape.cpp
  shape/AnalyticShapes.cpp
  shape/TriangleMesh.cpp
  shape/MeshShape.cpp
  container/Container.cpp
  container/MeshVessel.cpp
  grid/VoxelSet.cpp
  grid/GridBuild.cpp
  io/BedFile.cpp
  io/BedBuild.cpp
  io/BedEffective.cpp
  io/BedOptions.cpp
  io/BedValues.cpp
  io/BedHelp.cpp
  io/PelletsCsv.cpp
  io/VdbFile.cpp
  io/VdbStructure.cpp
  io/AnalyzeVdb.cpp
  io/AnalyzePoses.cpp
  io/PoseTableKinds.cpp
  io/StartPoses.cpp
  io/PackOutput.cpp
  io/Checkpoint.cpp
  io/MemoryLimit.cpp
  io/Replicates.cpp
  io/CompareInputs.cpp
  io/SurfaceExport.cpp io/SurfaceLevelSets.cpp io/SurfaceContacts.cpp io/SurfaceTreatment.cpp io/SurfaceMesh.cpp
  io/MeshWrite.cpp
  packing/PackParams.cpp
  packing/PackInput.cpp
  packing/Random.cpp
  packing/Occupancy.cpp
  packing/MotionModels.cpp
  packing/Moves.cpp
  packing/Support.cpp
  packing/Descent.cpp
  packing/WalkModel.cpp
  packing/CgpModel.cpp
  packing/Turn.cpp
  packing/Commit.cpp
  packing/Feeder.cpp
  packing/Packer.cpp
  analysis/Voidage.cpp analysis/CrossSection.cpp analysis/Structure.cpp analysis/Orientation.cpp analysis/GridMeasure.cpp analysis/Images.cpp analysis/Png.cpp analysis/SvgPlot.cpp analysis/Report.cpp analysis/ReportView.cpp analysis/AnalysisOutput.cpp analysis/StructureOutput.cpp analysis/Aggregate.cpp
  analysis/Compare.cpp analysis/CompareReport.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/ViewScripts.cpp
)
add_library(vdbpack::vdbpack ALIAS vdbpack)

# The 3-D view of report.html inlines three.js r111 and its OrbitControls from Debian 12's
# libjs-three (tools/setup.sh installs it; npm's current release cannot be fetched here)
# and its own script, src/analysis/view/BedView.js: compiled into the library.
find_file(VDBPACK_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH)
find_file(VDBPACK_ORBIT_CONTROLS_JS OrbitControls.js PATHS /usr/share/javascript/three/examples/js/controls NO_DEFAULT_PATH)
if(NOT VDBPACK_THREE_JS OR NOT VDBPACK_ORBIT_CONTROLS_JS)
  message(FATAL_ERROR "three.js not found: install Debian's libjs-three (tools/setup.sh does), "
                      "or set VDBPACK_THREE_JS and VDBPACK_ORBIT_CONTROLS_JS to three.min.js and OrbitControls.js")
endif()
set(_view_js ${CMAKE_CURRENT_SOURCE_DIR}/analysis/view/BedView.js)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/ViewScripts.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/ViewScripts.cpp
          "-DNAMES=threeJsSource$<SEMICOLON>bedViewJsSource"
          "-DFILES_threeJsSource=${VDBPACK_THREE_JS}$<SEMICOLON>${VDBPACK_ORBIT_CONTROLS_JS}"
          -DFILES_bedViewJsSource=${_view_js}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/analysis/view/Embed.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/analysis/view/Embed.cmake ${_view_js} ${VDBPACK_THREE_JS} ${VDBPACK_ORBIT_CONTROLS_JS}
  COMMENT "Embedding three.js and the report's 3-D view script"
  VERBATIM)
target_include_directories(vdbpack
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(vdbpack
  PUBLIC OpenVDB::openvdb TBB::tbb Eigen3::Eigen nlohmann_json::nlohmann_json vdbpack_sanitize
  PRIVATE assimp::assimp tomlplusplus::tomlplusplus PNG::PNG ZLIB::ZLIB vdbpack_warnings)
