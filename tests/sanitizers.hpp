#pragma once
// Shared by the test suites whose counts are divided when built with the sanitizers (about 10
// times slower): the full counts run in the Release suite.
#include <algorithm>

namespace merge::test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

/// `full`, or `full / divisor` (at least 1) under the sanitizers.
inline int count_for(int full, int divisor) { return kSanitized ? std::max(1, full / divisor) : full; }

}  // namespace merge::test
