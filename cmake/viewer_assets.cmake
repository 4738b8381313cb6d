# The viewer's files embedded in the flapbody binary (apps/viewer_assets.h).
# three.js comes from the npm registry at the version pinned in viewer/package-lock.json:
# `npm ci` into the build folder (node_modules never enters the source tree), then esbuild, also
# pinned there, bundles viewer/three_entry.js into one classic script, three.min.js
# (cmake/bundle_three.cmake). Without npm and node, or without the registry, the build still
# succeeds, with an empty bundle: `flapbody view` then says so.
find_program(FLAPBODY_NPM npm)
find_program(FLAPBODY_NODE NAMES node nodejs)
set(viewer_src ${PROJECT_SOURCE_DIR}/viewer)
set(viewer_bin ${CMAKE_BINARY_DIR}/viewer)
file(READ ${viewer_src}/package.json viewer_package)
string(REGEX MATCH "\"three\": \"([0-9.]+)\"" _ "${viewer_package}")
set(FLAPBODY_THREE_VERSION ${CMAKE_MATCH_1})
set(three_bundle "")
if(FLAPBODY_NPM AND FLAPBODY_NODE)
  set(three_bundle ${viewer_bin}/three.min.js)
  file(MAKE_DIRECTORY ${viewer_bin})
  add_custom_command(
    OUTPUT ${three_bundle}
    COMMAND ${CMAKE_COMMAND} -E copy ${viewer_src}/package.json ${viewer_src}/package-lock.json
            ${viewer_src}/three_entry.js ${viewer_bin}
    COMMAND ${CMAKE_COMMAND} -DNPM=${FLAPBODY_NPM} -DNODE=${FLAPBODY_NODE} -DDIR=${viewer_bin}
            -P ${PROJECT_SOURCE_DIR}/cmake/bundle_three.cmake
    DEPENDS ${viewer_src}/package.json ${viewer_src}/package-lock.json ${viewer_src}/three_entry.js
            ${PROJECT_SOURCE_DIR}/cmake/bundle_three.cmake
    COMMENT "three.js ${FLAPBODY_THREE_VERSION} from npm, bundled for the viewer"
    VERBATIM)
else()
  message(WARNING "npm or node not found: flapbody view will not work (scripts/install_deps.sh)")
  set(FLAPBODY_THREE_VERSION "")
endif()
set(FLAPBODY_VIEWER_ASSETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp)
add_custom_command(
  OUTPUT ${FLAPBODY_VIEWER_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${FLAPBODY_VIEWER_ASSETS_CPP}
          -DTHREE_VERSION=${FLAPBODY_THREE_VERSION}
          "-DFILES=index.html=${viewer_src}/index.html|viewer.js=${viewer_src}/viewer.js|three.min.js=${three_bundle}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${viewer_src}/index.html ${viewer_src}/viewer.js ${three_bundle}
          ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "embedding the viewer's files"
  VERBATIM)
