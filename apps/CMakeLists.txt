# apps: the flapbody command. One file per subcommand (apps/cmd_*.cpp).
file(GLOB FLAPBODY_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(flapbody ${FLAPBODY_APP_SOURCES})
target_link_libraries(flapbody PRIVATE flapbody_plugin flapbody_averaging_core
                      $<TARGET_NAME_IF_EXISTS:flapbody_averaging_adapter>
                      $<TARGET_NAME_IF_EXISTS:flapbody_periodic_adapter>
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS flapbody RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

include(${PROJECT_SOURCE_DIR}/cmake/viewer_assets.cmake)
target_sources(flapbody PRIVATE ${FLAPBODY_VIEWER_ASSETS_CPP})
