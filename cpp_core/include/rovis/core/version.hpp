#pragma once
#include <string_view>

namespace rovis {
// The project version, fed at build time from bl_info in the add-on (see CMakeLists.txt).
std::string_view version() noexcept;
}  // namespace rovis
