# core/: the libraries without any GUI or GL. One sub-folder a layer:
#   dmdp/     the DMDP speed planner (lattice, reachable set, value sweep, plan extraction)
#   scenario/ scenarios and their JSON files        (depends on dmdp)
#   sim/      IDM baseline, closed-loop simulator, metrics (depends on dmdp, scenario)
#   sumo/     SUMO network and route generation, the World that runs SUMO in a child process,
#             the closed loop's world on it (depends on sim; never links libsumo)
#   study/    random scenarios, safety and liveness campaigns, run_planner (depends on sim, sumo)
#   worker/   merge-studio-sumo-worker, the child process: libsumo (only with SUMO)
file(GLOB MERGE_DMDP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/dmdp/*.cpp)
add_library(merge_dmdp STATIC ${MERGE_DMDP_SOURCES})
# Installed consumers (cmake/MergeStudioInstall.cmake) see include/; merge_warnings and the
# header-only Eigen are build-only (PRIVATE to static libraries, so kept out of the export).
set(MERGE_CORE_INCLUDE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(merge_dmdp PUBLIC ${MERGE_CORE_INCLUDE})
target_link_libraries(merge_dmdp PUBLIC Threads::Threads
                                 PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:merge_warnings>)
if(MERGE_STUDIO_SANITIZE)
  # The sanitizer build compiles at -O1 (scripts/test.sh); the planner's sweep stays at -O2 so the
  # closed-loop campaigns run at a usable speed under the sanitizers.
  target_compile_options(merge_dmdp PRIVATE -O2)
endif()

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

# The SUMO layer. merge_sumo_protocol is all the worker needs of it.
add_library(merge_sumo_protocol STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/sumo/protocol.cpp)
target_include_directories(merge_sumo_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(merge_sumo_protocol PRIVATE merge_warnings)

file(GLOB MERGE_SUMO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/sumo/*.cpp)
list(FILTER MERGE_SUMO_SOURCES EXCLUDE REGEX "protocol\\.cpp$")
add_library(merge_sumo STATIC ${MERGE_SUMO_SOURCES})
target_include_directories(merge_sumo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(merge_sumo PUBLIC merge_sim merge_scenario merge_sumo_protocol
                                 PRIVATE merge_warnings)

# study/: random scenarios, safety campaigns, the planners on a scenario in the world its traffic
# block names (depends on sim and sumo)
file(GLOB MERGE_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/study/*.cpp)
add_library(merge_study STATIC ${MERGE_STUDY_SOURCES})
target_include_directories(merge_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(merge_study PUBLIC merge_sim merge_sumo PRIVATE merge_warnings)

if(MERGE_SUMO_ENABLED)
  file(GLOB MERGE_SUMO_WORKER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/worker/*.cpp)
  add_executable(merge-studio-sumo-worker ${MERGE_SUMO_WORKER_SOURCES})
  target_link_libraries(merge-studio-sumo-worker PRIVATE merge_sumo_protocol SUMO::libsumocpp merge_warnings)
  set_target_properties(merge-studio-sumo-worker PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  # Installed, the worker is <prefix>/libexec/merge-studio/ (a program run by merge-studio, not
  # by users: cmake/MergeStudioInstall.cmake); a program finds it from its own bin/ folder.
  set(MERGE_SUMO_WORKER_INSTALL_DIR ${CMAKE_INSTALL_LIBEXECDIR}/merge-studio
      CACHE INTERNAL "where the SUMO worker is installed")
  file(RELATIVE_PATH merge_worker_from_bin ${CMAKE_INSTALL_FULL_BINDIR}
       ${CMAKE_INSTALL_FULL_LIBEXECDIR}/merge-studio)
  target_compile_definitions(merge_sumo PRIVATE MERGE_STUDIO_WITH_SUMO=1
    MERGE_SUMO_WORKER_BUILD_PATH="$<TARGET_FILE:merge-studio-sumo-worker>"
    MERGE_SUMO_WORKER_FROM_BIN="${merge_worker_from_bin}")
endif()
