# core/: the libraries without any GUI or GL. One sub-folder a layer:
#   dmdp/     the DMDP speed planner (lattice, reachable set, value sweep, plan extraction)
#   scenario/ scenarios and their JSON files        (depends on dmdp)
#   sim/      IDM baseline, closed-loop simulator, metrics (depends on dmdp, scenario)
file(GLOB MERGE_DMDP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/dmdp/*.cpp)
add_library(merge_dmdp STATIC ${MERGE_DMDP_SOURCES})
# Installed consumers (cmake/MergeStudioInstall.cmake) see include/; merge_warnings and the
# header-only Eigen are build-only (PRIVATE to static libraries, so kept out of the export).
set(MERGE_CORE_INCLUDE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(merge_dmdp PUBLIC ${MERGE_CORE_INCLUDE})
target_link_libraries(merge_dmdp PUBLIC Threads::Threads
                                 PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:merge_warnings>)

file(GLOB MERGE_SCENARIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/scenario/*.cpp)
if(MERGE_SCENARIO_SOURCES)
  add_library(merge_scenario STATIC ${MERGE_SCENARIO_SOURCES})
  target_include_directories(merge_scenario PUBLIC ${MERGE_CORE_INCLUDE})
  target_link_libraries(merge_scenario PUBLIC merge_dmdp nlohmann_json::nlohmann_json
                                       PRIVATE $<BUILD_INTERFACE:merge_warnings>)
endif()

file(GLOB MERGE_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/*.cpp)
if(MERGE_SIM_SOURCES)
  add_library(merge_sim STATIC ${MERGE_SIM_SOURCES})
  target_include_directories(merge_sim PUBLIC ${MERGE_CORE_INCLUDE})
  target_link_libraries(merge_sim PUBLIC merge_scenario merge_dmdp
                                  PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:merge_warnings>)
endif()
