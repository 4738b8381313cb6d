# cmake -DNPM=... -DNODE=... -DDIR=build/viewer -P bundle_three.cmake
# `npm ci` (versions of viewer/package-lock.json) and esbuild's bundle of three_entry.js into
# DIR/three.min.js. When the registry cannot be reached the build goes on with an empty bundle
# (flapbody view then says it has none); delete DIR/three.min.js to try again.
execute_process(COMMAND ${NPM} ci --ignore-scripts --no-audit --no-fund --loglevel=error
                WORKING_DIRECTORY ${DIR} RESULT_VARIABLE npm_status)
if(npm_status EQUAL 0)
  execute_process(COMMAND ${NODE} node_modules/esbuild/bin/esbuild three_entry.js --bundle --minify
                          --format=iife --global-name=THREE --log-level=warning
                          --outfile=three.min.js.tmp
                  WORKING_DIRECTORY ${DIR} RESULT_VARIABLE esbuild_status)
endif()
if(npm_status EQUAL 0 AND esbuild_status EQUAL 0)
  file(RENAME ${DIR}/three.min.js.tmp ${DIR}/three.min.js)
else()
  message(WARNING "three.js could not be fetched or bundled (npm ci: ${npm_status}): "
                  "flapbody view will not work; delete ${DIR}/three.min.js to try again")
  file(WRITE ${DIR}/three.min.js "")
endif()
