#pragma once
// The viewer folder: the geometry and motions of plugin/view_geometry.h as compact JSON inside
// motion.js (a classic script: a page opened from the file system may not fetch() files beside
// it, but it may load scripts), beside index.html, viewer.js and the three.js bundle
// (apps/viewer_assets.h), so the folder opens from file:// with no server.
//
//   ViewerContent c{"urdf/hawkmoth.urdf", geometry, {hover, leading_mode}, model.getTotalMass()
//                   * model.getGravity()};
//   writeViewerFolder("out/view", c);   // out/view/index.html, motion.js, viewer.js, three.min.js
//
// Numbers are rounded to 6 significant digits (a pose to about 1e-6 of the span, far below a
// pixel), which keeps one orbit and a ten-period run near 1 MB.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "plugin/view_geometry.h"

namespace flapbody::app {

struct ViewerContent {
  std::string model;  ///< the model file, for the title
  ViewGeometry geometry;
  std::vector<ViewMotion> motions;  ///< the first plays on opening
  double weight = 0;                ///< m_v g [N]: the force arrows are drawn per weight
};

nlohmann::json viewGeometryJson(const ViewGeometry& g);
nlohmann::json viewMotionJson(const ViewMotion& m);

/// Creates `dir` if needed and writes the folder's files (each atomically, apps/output_file.h).
/// Throws std::runtime_error naming the folder when it cannot be created or is not a folder,
/// and when this build has no three.js bundle (npm was missing when it was configured).
void writeViewerFolder(const std::string& dir, const ViewerContent& content);

/// The files writeViewerFolder writes, for messages and reports.
std::vector<std::string> viewerFolderFiles();

}  // namespace flapbody::app
