#pragma once
// The viewer's static files, embedded in the binary at build time (cmake/viewer_assets.cmake):
// index.html and viewer.js from viewer/, and three.min.js, the three.js release pinned in
// viewer/package-lock.json bundled by esbuild into one classic script (global THREE, with
// OrbitControls). The binary then writes a working viewer wherever it is installed.
#include <string>
#include <vector>

namespace flapbody::app {

struct ViewerAsset {
  std::string name;     ///< file name in the viewer folder
  std::string content;  ///< empty for three.min.js when the build had no npm
};

const std::vector<ViewerAsset>& getViewerAssets();
const char* getThreeVersion();  ///< e.g. "0.187.0", or "" when the bundle is missing

}  // namespace flapbody::app
