// Built when Node or web/node_modules was missing at configure time: no
// bundle, and the page functions say so (scene_page.h: bundle_available).
#include "viewer_bundle.h"

namespace clearance::viewer {

const char* viewer_bundle() noexcept { return ""; }
std::size_t viewer_bundle_size() noexcept { return 0; }

}  // namespace clearance::viewer
