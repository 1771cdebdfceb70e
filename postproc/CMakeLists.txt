# postproc/: orientation tensors, regions, Folgar-Tucker with closures, Ci fits, fiberPost.
# See postproc/README.md.

add_library(fnz_postproc
  lib/Tensor4.cpp
  lib/Closure.cpp
  lib/FolgarTucker.cpp
  lib/OrientationTensor.cpp
  lib/Region.cpp
  lib/CiFit.cpp
  lib/SteadyState.cpp)
target_include_directories(fnz_postproc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(fnz_postproc PUBLIC Eigen3::Eigen fnz_foamio fnz_kinematics PRIVATE fnz_warnings)

# Nozzle analyses on an OpenFOAM case: streamline Folgar-Tucker, regions, mesh binning.
add_library(fnz_nozzlepost
  nozzle/FoamFlow.cpp
  nozzle/StreamlineFolgarTucker.cpp
  nozzle/StreamlineSeeding.cpp
  nozzle/StreamlineModel.cpp
  nozzle/NozzleRegions.cpp
  nozzle/ExitRecords.cpp
  nozzle/CellOrientation.cpp
  nozzle/FoamFieldWriter.cpp
  nozzle/SteadyOrientation.cpp
  nozzle/OutletProfile.cpp
  nozzle/NozzleFrameStats.cpp
  nozzle/AlignmentContacts.cpp
  nozzle/WallLoads.cpp)
target_include_directories(fnz_nozzlepost PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/nozzle)
target_link_libraries(fnz_nozzlepost PUBLIC fnz_postproc fnz_sampling fnz_polymesh fnz_nozzle PRIVATE fnz_warnings)
# Per-fiber measures need the DEM module's frame type (dem/io/FiberFile.h).
if(TARGET fnz_fiberio)
  target_sources(fnz_nozzlepost PRIVATE nozzle/FiberMeasures.cpp nozzle/FiberTable.cpp nozzle/FiberFragments.cpp
    nozzle/ElasticFibers.cpp)
  target_link_libraries(fnz_nozzlepost PUBLIC fnz_fiberio)
endif()

add_executable(fiberPost
  app/fiberPost.cpp
  app/Options.cpp
  app/FolgarTuckerCommand.cpp
  app/Plots.cpp
  app/NozzleSettings.cpp
  app/StreamlineCommand.cpp)
target_include_directories(fiberPost PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app)
target_compile_definitions(fiberPost PRIVATE FNZ_PLOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plots")
target_link_libraries(fiberPost PRIVATE fnz_postproc fnz_nozzlepost fnz_cli fnz_warnings)

# The case commands read dem/fibers.h5 through the DEM module's reader (dem/io/FiberFile.h).
if(TARGET fnz_fiberio)
  target_sources(fiberPost PRIVATE app/CaseCommands.cpp app/NozzleCommand.cpp)
  target_compile_definitions(fiberPost PRIVATE FNZ_WITH_CASE=1)
  target_link_libraries(fiberPost PRIVATE fnz_fiberio)
else()
  target_compile_definitions(fiberPost PRIVATE FNZ_WITH_CASE=0)
endif()

# fiberSweep: sweeps over any dictionary entries of a case, one case per point (postproc/sweep).
add_library(fnz_sweep sweep/EntryEdit.cpp sweep/SweepPlan.cpp sweep/SweepResults.cpp sweep/SweepRunner.cpp sweep/SlurmJob.cpp)
target_include_directories(fnz_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/sweep)
target_link_libraries(fnz_sweep PUBLIC fnz_nozzle PRIVATE fnz_warnings)
add_executable(fiberSweep sweep/fiberSweep.cpp)
target_link_libraries(fiberSweep PRIVATE fnz_sweep fnz_cli fnz_warnings)
