#pragma once
// Group labels. Each model keeps a table of up to 64 group names; a ball or wall carries
// a 64-bit mask of the groups it belongs to, so rule matching is a bit test.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace talus {

using GroupMask = std::uint64_t;

class GroupNames {
 public:
  static constexpr int kMax = 64;
  // The bit of `name`, created on first use.
  int bit(std::string_view name);
  std::optional<int> find(std::string_view name) const;
  GroupMask mask(std::string_view name) { return GroupMask{1} << bit(name); }
  const std::vector<std::string>& names() const { return names_; }
  // Names set in `m`, in bit order.
  std::vector<std::string> names_in(GroupMask m) const;
  void assign(std::vector<std::string> names) { names_ = std::move(names); }

 private:
  std::vector<std::string> names_;
};

}  // namespace talus
