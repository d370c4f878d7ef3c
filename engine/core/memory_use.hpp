#pragma once
// What a model's storage holds, part by part, for the benchmarks' bytes per grain and
// for users sizing a run (Model::memory_use). Counts what the containers reserved, so it
// is the engine's share of the process's memory, not its resident size.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace talus {

struct MemoryPart {
  std::string name;   // "balls", "contacts.flatjoint.state", "pairs", ...
  std::size_t bytes;
};

template <class T>
std::size_t held_bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
template <class T>
std::size_t held_bytes(const std::vector<std::vector<T>>& v) {
  std::size_t n = v.capacity() * sizeof(std::vector<T>);
  for (const auto& x : v) n += held_bytes(x);
  return n;
}
template <class K, class T>
std::size_t held_bytes(const std::map<K, std::vector<T>>& m) {
  std::size_t n = 0;
  for (const auto& [k, v] : m) n += held_bytes(v);
  return n;
}

}  // namespace talus
