#pragma once
// The page's script: web/src bundled by esbuild (web/build.mjs) at build time
// and compiled in, so that a page needs no file beside the program.

#include <cstddef>

namespace clearance::viewer {

/// The bundle's text (JavaScript, no "</script" inside); empty when the
/// program was built without it.
const char* viewer_bundle() noexcept;
/// Its length in bytes; 0 when the program was built without it.
std::size_t viewer_bundle_size() noexcept;

}  // namespace clearance::viewer
