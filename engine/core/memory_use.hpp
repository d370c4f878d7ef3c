#pragma once
// What a model's storage holds, part by part, for the benchmarks' bytes per grain and
// for users sizing a run (Model::memory_use). Counts what the containers reserved, so it
// is the engine's share of the process's memory, not its resident size.
#include <cstddef>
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

}  // namespace talus
