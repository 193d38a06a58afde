#include "skein/framework/version.hpp"

namespace skein {

// Compiled into the library, so that it reports the version of the skein that runs,
// not that of the code calling it.
const char* library_version() { return SKEIN_VERSION_STRING; }

}  // namespace skein
