fnz_add_tests(demTests
  SOURCES DemTestSupport.cpp testLayout.cpp testJeffery.cpp testBond.cpp testBreakage.cpp testScene.cpp testOutput.cpp testGolden.cpp testExtremes.cpp testDrag.cpp
          testContact.cpp testContactScenes.cpp testSuspension.cpp testRestart.cpp testHardContacts.cpp testProgress.cpp
          testOutputLayout.cpp testMemory.cpp testConstraintSolver.cpp
          testNozzleFlow.cpp testNozzleCase.cpp ../postproc/ConvergedCases.cpp ../mesh/MeshCases.cpp
  LIBS fnz_demcase HDF5::HDF5)
# The nozzle tests run the converged pipe case (tests/postproc/ConvergedCases, cached per build tree).
target_include_directories(demTests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../postproc ${CMAKE_CURRENT_SOURCE_DIR}/../mesh)
if(TARGET nozzleMesh)
  add_dependencies(demTests nozzleMesh nozzleSummary)
endif()
# The CLI, foamDictionary and crash tests run the application.
add_dependencies(demTests fiberDEM)
