# Point location (CGAL, private to fnz_locator) and field sampling (no CGAL).
# Velocity-gradient kinematics (VelocityGradient.h, header-only): shared by the DEM and the postprocessor.
add_library(fnz_kinematics INTERFACE)
target_include_directories(fnz_kinematics INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fnz_kinematics INTERFACE Eigen3::Eigen)

add_library(fnz_locator TetDecomposition.cpp ExactTetTest.cpp TetFilter.cpp TetLocator.cpp WallSurface.cpp)
target_include_directories(fnz_locator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fnz_locator PUBLIC fnz_polymesh Eigen3::Eigen PRIVATE CGAL::CGAL fnz_warnings)

add_library(fnz_sampling Scheme.cpp LeastSquares.cpp FieldInterpolator.cpp VertexRecords.cpp FlowSampler.cpp)
target_include_directories(fnz_sampling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fnz_sampling PUBLIC fnz_locator fnz_kinematics PRIVATE fnz_warnings)
