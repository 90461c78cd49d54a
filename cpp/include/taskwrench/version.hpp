#pragma once

namespace taskwrench {
inline constexpr const char* kVersion = "0.1.0";
}
