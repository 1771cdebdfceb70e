# mesh/: OpenFOAM file I/O (dictionaries, polyMesh, fields), nozzle geometry, CGAL locator.

# Dictionary tokenizer/parser shared by every reader (scene, nozzleDict, polyMesh headers).
add_library(fnz_foamio
  foam/Tokenizer.cpp
  foam/Dictionary.cpp
  foam/TextFile.cpp
  foam/TransportModel.cpp)
target_include_directories(fnz_foamio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/foam)
target_link_libraries(fnz_foamio PUBLIC Eigen3::Eigen PRIVATE ZLIB::ZLIB fnz_warnings)

# The command-line convention shared by every application (-case DIR, -help, -version, one set of
# messages), and the version text: FnzVersion.h is rewritten at build time from git when it changes.
add_custom_target(fnz_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/generated/FnzVersion.h
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/foam/version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/FnzVersion.h
  COMMENT "fiber-nozzle version from git")
add_library(fnz_cli foam/CommandLine.cpp)
add_dependencies(fnz_cli fnz_version)
target_include_directories(fnz_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/foam PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(fnz_cli PUBLIC fnz_foamio PRIVATE fnz_warnings)

foreach(part nozzle polyMesh sampling apps bench studies)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
