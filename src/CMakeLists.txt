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
  io/Replicates.cpp
  io/SurfaceExport.cpp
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
  analysis/Voidage.cpp analysis/CrossSection.cpp analysis/Structure.cpp analysis/Orientation.cpp analysis/GridMeasure.cpp analysis/Images.cpp analysis/Png.cpp analysis/SvgPlot.cpp analysis/Report.cpp analysis/AnalysisOutput.cpp analysis/StructureOutput.cpp analysis/Aggregate.cpp
)
add_library(vdbpack::vdbpack ALIAS vdbpack)
target_include_directories(vdbpack
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(vdbpack
  PUBLIC OpenVDB::openvdb TBB::tbb Eigen3::Eigen nlohmann_json::nlohmann_json vdbpack_sanitize
  PRIVATE assimp::assimp tomlplusplus::tomlplusplus PNG::PNG vdbpack_warnings)
