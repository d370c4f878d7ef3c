#include "core/suggest.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace talus {

namespace {
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

std::vector<std::string> close_matches(std::string_view key,
                                       const std::vector<std::string>& options) {
  std::vector<std::pair<std::size_t, std::string>> scored;
  const std::size_t limit = std::max<std::size_t>(2, key.size() / 3);
  for (const auto& o : options) {
    std::size_t d = edit_distance(key, o);
    if (d <= limit) scored.emplace_back(d, o);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::string> out;
  for (std::size_t i = 0; i < scored.size() && i < 3; ++i) out.push_back(scored[i].second);
  return out;
}

void throw_unknown(std::string_view what, std::string_view key, std::string_view where,
                   const std::vector<std::string>& options) {
  std::string msg = "unknown " + std::string(what) + " '" + std::string(key) + "'";
  if (!where.empty()) msg += " for " + std::string(where);
  auto near = close_matches(key, options);
  if (!near.empty()) {
    msg += "; did you mean ";
    for (std::size_t i = 0; i < near.size(); ++i)
      msg += (i ? (i + 1 == near.size() ? " or '" : ", '") : "'") + near[i] + "'";
    msg += "?";
  } else if (!options.empty()) {
    msg += "; known: ";
    for (std::size_t i = 0; i < options.size(); ++i) msg += (i ? ", " : "") + options[i];
  }
  throw Error(msg);
}

}  // namespace talus
