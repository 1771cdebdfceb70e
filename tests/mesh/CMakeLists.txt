fnz_add_tests(meshTests
  SOURCES MeshCases.cpp testPolyMeshReader.cpp testReaderErrors.cpp testSampler.cpp testWalkRecords.cpp testProbeAndWalls.cpp
  LIBS fnz_sampling fnz_polymesh Eigen3::Eigen Threads::Threads)
add_dependencies(meshTests fiberProbe)
