# Install rules, the CMake package (find_package(MergeStudio)) and the Debian packages (CPack).
# Two components:
#   app  bin/merge-studio, libexec/merge-studio/merge-studio-sumo-worker (with SUMO),
#        share/merge-studio/{assets,scenarios}, share/doc/merge-studio
#   dev  the core libraries (static), their public headers, lib/cmake/MergeStudio
# The same names work inside this build: MergeStudio::dmdp, ::scenario, ::sim are ALIAS targets.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(MERGE_PACKAGE_LIBS merge_dmdp)
foreach(lib merge_scenario merge_sim)
  if(TARGET ${lib})
    list(APPEND MERGE_PACKAGE_LIBS ${lib})
  endif()
endforeach()
foreach(lib ${MERGE_PACKAGE_LIBS})
  string(REPLACE "merge_" "" short ${lib})
  add_library(MergeStudio::${short} ALIAS ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${short})
  target_compile_features(${lib} PUBLIC cxx_std_20)  # the public headers are C++20
  if(MERGE_STUDIO_SANITIZE)  # an instrumented static library needs the sanitizer runtimes
    target_link_options(${lib} INTERFACE $<INSTALL_INTERFACE:-fsanitize=address,undefined>)
  endif()
endforeach()

set(MERGE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/MergeStudio)
install(TARGETS ${MERGE_PACKAGE_LIBS} EXPORT MergeStudioTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/include/merge
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(EXPORT MergeStudioTargets NAMESPACE MergeStudio:: DESTINATION ${MERGE_CMAKE_DIR}
        COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/MergeStudioConfig.cmake.in
  ${PROJECT_BINARY_DIR}/MergeStudioConfig.cmake INSTALL_DESTINATION ${MERGE_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/MergeStudioConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)  # 0.x: a minor version may change the API
install(FILES ${PROJECT_BINARY_DIR}/MergeStudioConfig.cmake
              ${PROJECT_BINARY_DIR}/MergeStudioConfigVersion.cmake
        DESTINATION ${MERGE_CMAKE_DIR} COMPONENT dev)

if(TARGET merge-studio)
  install(TARGETS merge-studio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT app)
  # The program looks for <bin>/../share/merge-studio/assets (app/assets/asset_dir.hpp).
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/
          DESTINATION ${CMAKE_INSTALL_DATADIR}/merge-studio/assets COMPONENT app
          PATTERN "README.md" EXCLUDE)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/
          DESTINATION ${CMAKE_INSTALL_DATADIR}/merge-studio/scenarios COMPONENT app)
  install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/merge-studio COMPONENT app)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/merge-studio COMPONENT app)
endif()
if(TARGET merge-studio-sumo-worker)
  # The SUMO worker (docs/sumo.md): run by merge-studio, found from its bin/ folder
  # (core/src/sumo/world.cpp), so in libexec/ rather than on the user's PATH.
  install(TARGETS merge-studio-sumo-worker
          RUNTIME DESTINATION ${MERGE_SUMO_WORKER_INSTALL_DIR} COMPONENT app)
endif()

# ---- Debian packages: cpack -G DEB (scripts/package.sh) ----------------------------------------
set(MERGE_STUDIO_MAINTAINER "Merge Studio maintainers <merge-studio@localhost>"
    CACHE STRING "Maintainer field of the Debian packages")
set(CPACK_PACKAGE_NAME merge-studio)
set(CPACK_PACKAGE_VENDOR "Merge Studio")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Automated highway merging: a DMDP speed planner, an IDM baseline, a simulator and an editor")
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL app dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER ${MERGE_STUDIO_MAINTAINER})
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_APP_PACKAGE_NAME merge-studio)
set(CPACK_DEBIAN_APP_PACKAGE_SHLIBDEPS ON)  # libglfw3, libosmesa6, libfontconfig1, libstb0, ...
set(CPACK_DEBIAN_APP_PACKAGE_DEPENDS "fonts-dejavu-core")  # assets/fonts.json's font
if(TARGET merge-studio-sumo-worker)
  # The worker links libsumocpp.so and runs netconvert, both of the package sumo. That library
  # has no versioned soname and the package no shlibs file (dpkg-shlibdeps finds nothing), so
  # the dependency is explicit, on the SUMO release the worker was built against.
  execute_process(COMMAND dpkg-query -W "-f=\${Version}" sumo OUTPUT_VARIABLE merge_sumo_deb_version
                  RESULT_VARIABLE merge_sumo_query ERROR_QUIET)
  if(merge_sumo_query EQUAL 0 AND merge_sumo_deb_version MATCHES "^([0-9]+)\\.([0-9]+)")
    math(EXPR merge_sumo_next_minor "${CMAKE_MATCH_2} + 1")
    string(APPEND CPACK_DEBIAN_APP_PACKAGE_DEPENDS ", sumo (>= ${CMAKE_MATCH_1}.${CMAKE_MATCH_2}~),"
           " sumo (<< ${CMAKE_MATCH_1}.${merge_sumo_next_minor}~)")
  else()
    string(APPEND CPACK_DEBIAN_APP_PACKAGE_DEPENDS ", sumo")
  endif()
endif()
set(CPACK_DEBIAN_APP_PACKAGE_SUGGESTS "ffmpeg")  # MP4 export of the presentation mode
set(CPACK_DEBIAN_APP_DESCRIPTION
    "Automated highway merging: the merge-studio program\n The DMDP speed planner of Goto, Toda and Kumano (SICE 2023), an IDM baseline, a\n closed-loop simulator, headless figures and a Dear ImGui editor, with the paper's\n scenarios.")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME merge-studio-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "nlohmann-json3-dev (>= 3.10)")
set(CPACK_DEBIAN_DEV_DESCRIPTION
    "Automated highway merging: the Merge Studio libraries\n Static libraries, headers and the CMake package (find_package(MergeStudio)) of the\n DMDP speed planner, the scenario files and the closed-loop simulator.")
include(CPack)
