set(postproc_tests testClosure.cpp testFolgarTucker.cpp testOrientationTensor.cpp testCiFit.cpp testFiberPostCli.cpp
  testStreamlineFT.cpp testNozzleStreamlines.cpp ConvergedCases.cpp testNozzleRegions.cpp testSteadyState.cpp
  testExitRecords.cpp testMeshFields.cpp testReferences.cpp testAlignmentContacts.cpp)
set(postproc_libs fnz_postproc fnz_nozzlepost)
# The case commands need the DEM module's fiber file reader/writer.
if(TARGET fnz_fiberio)
  list(APPEND postproc_tests testCaseCommands.cpp testNozzleCase.cpp testWallLoads.cpp testElasticFibers.cpp)
  list(APPEND postproc_libs fnz_fiberio)
endif()
fnz_add_tests(postprocTests SOURCES ${postproc_tests} LIBS ${postproc_libs})
# The OpenFOAM tests run the case scripts, which need the case tools built.
add_dependencies(postprocTests fiberPost nozzleMesh nozzleSummary)
# onePathTests: the DEM's view of the flow against the postprocessor's (an executable of its own: both
# modules have a FoamFlow.h, included here by path).
if(TARGET fnz_dem)
  fnz_add_tests(onePathTests SOURCES testOnePath.cpp ConvergedCases.cpp LIBS fnz_postproc fnz_nozzlepost fnz_dem)
  add_dependencies(onePathTests nozzleMesh nozzleSummary fiberPost)
endif()
