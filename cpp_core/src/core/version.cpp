#include "rovis/core/version.hpp"

namespace rovis {
std::string_view version() noexcept { return ROVIS_VERSION_STRING; }
}  // namespace rovis
