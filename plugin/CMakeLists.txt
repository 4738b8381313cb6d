# plugin: the Simbody side (planform, model file, builder, force elements, simulation).
file(GLOB FLAPBODY_PLUGIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(flapbody_plugin ${FLAPBODY_PLUGIN_SOURCES})
add_library(flapbody::plugin ALIAS flapbody_plugin)
set_target_properties(flapbody_plugin PROPERTIES EXPORT_NAME plugin)
target_include_directories(flapbody_plugin PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/flapbody>)
target_include_directories(flapbody_plugin SYSTEM PUBLIC ${Simbody_INCLUDE_DIR})
target_link_libraries(flapbody_plugin
  PUBLIC flapbody_options SimTKsimbody SimTKmath SimTKcommon urdfdom::urdfdom_model Eigen3::Eigen
  PRIVATE tinyxml2::tinyxml2 nlohmann_json::nlohmann_json)
install(TARGETS flapbody_plugin EXPORT flapbodyTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ./ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flapbody/plugin
        FILES_MATCHING PATTERN "*.h")
