#pragma once
// One time type for the whole core: seconds as double. Frames exist only at the Blender edge.
#include <chrono>

namespace rovis {
using Seconds = std::chrono::duration<double>;
}  // namespace rovis
