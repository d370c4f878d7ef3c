#pragma once
// "Did you mean" suggestions for misspelt names (properties, models, groups).
#include <string>
#include <string_view>
#include <vector>

namespace talus {

// The options closest to `key` by edit distance (at most 3, best first).
std::vector<std::string> close_matches(std::string_view key,
                                       const std::vector<std::string>& options);

// "unknown property 'fj_tne' for flatjoint; did you mean 'fj_ten'?"
[[noreturn]] void throw_unknown(std::string_view what, std::string_view key,
                                std::string_view where, const std::vector<std::string>& options);

}  // namespace talus
