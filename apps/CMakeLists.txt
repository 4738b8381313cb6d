# apps: the flapbody command. One file per subcommand (apps/cmd_*.cpp). Everything but main()
# is the library flapbody_cli, which the Python module (python/) links too: it runs the same
# subcommands in-process and takes their --json documents (app_common.h, captures).
file(GLOB FLAPBODY_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM FLAPBODY_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(flapbody_cli STATIC ${FLAPBODY_APP_SOURCES})
target_link_libraries(flapbody_cli PUBLIC flapbody_plugin flapbody_averaging_core
                      $<TARGET_NAME_IF_EXISTS:flapbody_averaging_adapter>
                      $<TARGET_NAME_IF_EXISTS:flapbody_periodic_adapter>
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
add_executable(flapbody main.cpp)
target_link_libraries(flapbody PRIVATE flapbody_cli)
install(TARGETS flapbody RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

include(${PROJECT_SOURCE_DIR}/cmake/viewer_assets.cmake)
# The embedded viewer files belong to the library: `flapbody view` and the report live there.
target_sources(flapbody_cli PRIVATE ${FLAPBODY_VIEWER_ASSETS_CPP})
