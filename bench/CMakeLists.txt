find_package(benchmark REQUIRED)
file(GLOB FLAPBODY_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${FLAPBODY_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE flapbody_plugin flapbody_averaging_adapter flapbody_cli
                        $<TARGET_NAME_IF_EXISTS:flapbody_periodic_adapter> benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE FLAPBODY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
