# averaging/core: Eigen only (vector fields, derivatives, brackets, averaging series).
file(GLOB FLAPBODY_AVERAGING_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_library(flapbody_averaging_core ${FLAPBODY_AVERAGING_CORE_SOURCES})
add_library(flapbody::averaging_core ALIAS flapbody_averaging_core)
set_target_properties(flapbody_averaging_core PROPERTIES EXPORT_NAME averaging_core LINKER_LANGUAGE CXX)
target_include_directories(flapbody_averaging_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/flapbody>)
target_link_libraries(flapbody_averaging_core PUBLIC flapbody_options flapbody_linalg Eigen3::Eigen)
install(TARGETS flapbody_averaging_core EXPORT flapbodyTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY core/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flapbody/averaging/core
        FILES_MATCHING PATTERN "*.h")

# averaging/adapter: the one place where averaging meets Simbody (Z, Y, branch fields of a
# FlapModel as a SwitchedMechanicalSystem).
file(GLOB FLAPBODY_AVERAGING_ADAPTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/adapter/*.cpp)
if(FLAPBODY_AVERAGING_ADAPTER_SOURCES)
  add_library(flapbody_averaging_adapter ${FLAPBODY_AVERAGING_ADAPTER_SOURCES})
  add_library(flapbody::averaging_adapter ALIAS flapbody_averaging_adapter)
  set_target_properties(flapbody_averaging_adapter PROPERTIES EXPORT_NAME averaging_adapter)
  target_link_libraries(flapbody_averaging_adapter PUBLIC flapbody_averaging_core flapbody_plugin)
  install(TARGETS flapbody_averaging_adapter EXPORT flapbodyTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY adapter/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flapbody/averaging/adapter
          FILES_MATCHING PATTERN "*.h")
endif()
