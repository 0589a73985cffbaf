# Install (cmake --install BUILD --prefix PREFIX, or make install PREFIX=...):
#   PREFIX/bin/famvr
#   PREFIX/share/famvr/{data,studies,reports,docs}   (famvr finds data/ and studies/ from its own
#                                                     location: studies/io/install_paths.h)
#   PREFIX/include/famvr/core/*.h, PREFIX/lib/libfamvr_core.a
#   PREFIX/lib/cmake/famvr/famvrConfig.cmake          (find_package(famvr) -> famvr::core)
# share/famvr/studies holds the study files of the source's studies-data/ (the source's studies/
# is C++). The build tree has the same share/famvr layout (links to the sources), so famvr runs
# from BUILD/famvr without installing and without a compiled-in source path.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/famvr)
# share/famvr/<name> -> the source folder <folder>; a link of an older layout (share/famvr/studies
# -> studies/, before the study files moved to studies-data/) is laid anew.
foreach(pair data=data studies=studies-data reports=reports)
  string(REPLACE "=" ";" pair ${pair})
  list(GET pair 0 name)
  list(GET pair 1 folder)
  set(link ${PROJECT_BINARY_DIR}/share/famvr/${name})
  if(IS_SYMLINK ${link})
    file(READ_SYMLINK ${link} target)
    if(NOT target STREQUAL "${PROJECT_SOURCE_DIR}/${folder}")
      file(REMOVE ${link})
    endif()
  endif()
  if(NOT EXISTS ${link} AND NOT IS_SYMLINK ${link})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${link} SYMBOLIC)
  endif()
endforeach()

set(FAMVR_INSTALL_SHARE ${CMAKE_INSTALL_DATADIR}/famvr)
install(TARGETS famvr RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${FAMVR_INSTALL_SHARE}/data)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/studies-data/ DESTINATION ${FAMVR_INSTALL_SHARE}/studies
        FILES_MATCHING PATTERN "*.json")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/reports/ DESTINATION ${FAMVR_INSTALL_SHARE}/reports
        FILES_MATCHING PATTERN "*.py" PATTERN "out" EXCLUDE PATTERN "figures" EXCLUDE PATTERN "__pycache__" EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/docs/model.md ${PROJECT_SOURCE_DIR}/docs/decisions.md
        DESTINATION ${FAMVR_INSTALL_SHARE}/docs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/schema DESTINATION ${FAMVR_INSTALL_SHARE}/docs)

# The C++ library of the physics (core/) for C++ users.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/famvr/core
        FILES_MATCHING PATTERN "*.h")
install(TARGETS famvr_core EXPORT famvrTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/famvr)
set(FAMVR_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/famvr)
install(EXPORT famvrTargets NAMESPACE famvr:: DESTINATION ${FAMVR_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/famvrConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/famvrConfig.cmake INSTALL_DESTINATION ${FAMVR_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/famvrConfigVersion.cmake VERSION ${PROJECT_VERSION}
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/famvrConfig.cmake ${PROJECT_BINARY_DIR}/famvrConfigVersion.cmake
        DESTINATION ${FAMVR_CMAKE_DIR})
