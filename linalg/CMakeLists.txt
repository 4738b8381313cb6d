# linalg: Eigen only. Small pieces of linear algebra that the math cores and the commands share
# (eigenvalue error bounds, minimum-cost assignment, power-law fits of observed orders); it knows
# neither averaging nor Floquet.
file(GLOB FLAPBODY_LINALG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(flapbody_linalg ${FLAPBODY_LINALG_SOURCES})
add_library(flapbody::linalg ALIAS flapbody_linalg)
set_target_properties(flapbody_linalg PROPERTIES EXPORT_NAME linalg)
target_include_directories(flapbody_linalg PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/flapbody>)
target_link_libraries(flapbody_linalg PUBLIC flapbody_options Eigen3::Eigen)
install(TARGETS flapbody_linalg EXPORT flapbodyTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES eigenvalue_bounds.h assignment.h power_law_fit.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flapbody/linalg)
