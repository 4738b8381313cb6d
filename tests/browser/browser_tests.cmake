# The viewer and the report's first screen in headless Chromium (tests/browser/run_viewer_test.sh),
# registered when chromium and node are found (scripts/install_deps.sh installs both);
# screenshots in <build>/tests/browser/<mode>/.
find_program(FLAPBODY_CHROMIUM NAMES chromium chromium-browser)
find_program(FLAPBODY_TEST_NODE NAMES node nodejs)
if(FLAPBODY_CHROMIUM AND FLAPBODY_TEST_NODE)
  foreach(mode orbit simulate report)
    add_test(NAME browser.viewer_${mode}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser/run_viewer_test.sh $<TARGET_FILE:flapbody>
                     ${FLAPBODY_CHROMIUM} ${FLAPBODY_TEST_NODE}
                     ${CMAKE_CURRENT_BINARY_DIR}/browser/${mode} ${mode})
    set_tests_properties(browser.viewer_${mode} PROPERTIES TIMEOUT 180)
  endforeach()
else()
  message(WARNING "chromium or node not found: the viewer's browser tests are not registered")
endif()
