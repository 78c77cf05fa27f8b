#include "common/work.hpp"

#include <algorithm>
#include <charconv>

namespace lfh::work {
namespace {

// splitmix64: a good 64-bit mix, so that neighbouring draw numbers give unrelated draws.
uint64_t mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

Draw draw(uint64_t seed, uint64_t number, size_t tasks, int initial_states) {
  const uint64_t base = mix(mix(seed) ^ number);
  Draw d;
  d.task = tasks ? static_cast<size_t>(mix(base ^ 1) % tasks) : 0;
  d.initial_state = initial_states > 0 ? static_cast<int>(mix(base ^ 2) % static_cast<uint64_t>(initial_states)) : 0;
  d.noise_seed = mix(base ^ 3);
  return d;
}

std::string group_id(const std::string& actor_id, uint64_t seed, uint64_t version, uint64_t draw) {
  return actor_id + "-s" + std::to_string(seed) + "-v" + std::to_string(version) + "-d" + std::to_string(draw);
}

std::optional<uint64_t> draw_of(const std::string& group_id) {
  const size_t at = group_id.rfind("-d");
  if (at == std::string::npos || at + 2 >= group_id.size()) return std::nullopt;
  uint64_t v = 0;
  const char* first = group_id.data() + at + 2;
  const char* last = group_id.data() + group_id.size();
  const auto [end, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || end != last) return std::nullopt;
  return v;
}

std::vector<uint64_t> draws_for(const WorkOrder& order, const std::string& actor_id) {
  for (const auto& item : order.items)
    if (item.actor_id == actor_id) return item.draws;
  return {};
}

void assign(std::vector<WorkItem>& items, const std::vector<uint64_t>& draws, const std::vector<std::string>& actors,
            size_t first) {
  if (actors.empty()) return;
  const auto find = [&](const std::string& a) {
    return std::find_if(items.begin(), items.end(), [&](const WorkItem& w) { return w.actor_id == a; });
  };
  for (const auto& a : actors)
    if (find(a) == items.end()) items.push_back(WorkItem{a, {}});
  for (size_t i = 0; i < draws.size(); ++i) find(actors[(first + i) % actors.size()])->draws.push_back(draws[i]);
}

}  // namespace lfh::work
