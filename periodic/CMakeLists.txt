# periodic/core: Eigen only (shooting for periodic orbits, monodromy by finite differences,
# Floquet multipliers, neutral directions, real matrix logarithm). Judged against averaging/,
# never part of it.
file(GLOB FLAPBODY_PERIODIC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
if(FLAPBODY_PERIODIC_CORE_SOURCES)
  add_library(flapbody_periodic_core ${FLAPBODY_PERIODIC_CORE_SOURCES})
  add_library(flapbody::periodic_core ALIAS flapbody_periodic_core)
  set_target_properties(flapbody_periodic_core PROPERTIES EXPORT_NAME periodic_core)
  target_include_directories(flapbody_periodic_core PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/flapbody>)
  target_link_libraries(flapbody_periodic_core PUBLIC flapbody_options flapbody_linalg Eigen3::Eigen)
  install(TARGETS flapbody_periodic_core EXPORT flapbodyTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY core/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flapbody/periodic/core
          FILES_MATCHING PATTERN "*.h")
endif()

# periodic/adapter: the period map of a FlapModel (fixed-step integration with located
# stroke-reversal events) and the hover orbit / Floquet analysis built on periodic/core.
file(GLOB FLAPBODY_PERIODIC_ADAPTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/adapter/*.cpp)
if(FLAPBODY_PERIODIC_ADAPTER_SOURCES AND TARGET flapbody_periodic_core)
  add_library(flapbody_periodic_adapter ${FLAPBODY_PERIODIC_ADAPTER_SOURCES})
  add_library(flapbody::periodic_adapter ALIAS flapbody_periodic_adapter)
  set_target_properties(flapbody_periodic_adapter PROPERTIES EXPORT_NAME periodic_adapter)
  target_link_libraries(flapbody_periodic_adapter PUBLIC flapbody_periodic_core flapbody_plugin)
  install(TARGETS flapbody_periodic_adapter EXPORT flapbodyTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY adapter/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flapbody/periodic/adapter
          FILES_MATCHING PATTERN "*.h")
endif()
