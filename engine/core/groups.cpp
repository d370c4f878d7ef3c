#include "core/groups.hpp"

#include "core/error.hpp"

namespace talus {

int GroupNames::bit(std::string_view name) {
  if (auto b = find(name)) return *b;
  if (name.empty()) throw Error("group: a group name must not be empty");
  if (static_cast<int>(names_.size()) >= kMax)
    throw Error("group: cannot create group '" + std::string(name) + "': at most " +
                std::to_string(kMax) + " group names per model");
  names_.emplace_back(name);
  return static_cast<int>(names_.size()) - 1;
}

std::optional<int> GroupNames::find(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  return std::nullopt;
}

std::vector<std::string> GroupNames::names_in(GroupMask m) const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (m & (GroupMask{1} << i)) out.push_back(names_[i]);
  return out;
}

}  // namespace talus
