// Demand-driven work (actor.work: demand): the learner hands out draws of one sequence, each
// draw a (task, initial state, noise seed) fixed by the actor seed and the draw's number alone,
// so any number of actors, joining and leaving, fill a step without rolling one twice.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/messages.hpp"

namespace lfh::work {

// What one draw rolls: indices into the suite's tasks and initial states, and the noise seed.
struct Draw {
  size_t task = 0;
  int initial_state = 0;
  uint64_t noise_seed = 0;
};

Draw draw(uint64_t seed, uint64_t number, size_t tasks, int initial_states);

// The draws of learner step s are s * kDrawsPerStep + 0, 1, ...: unique across steps, and the
// same again when a resumed learner repeats a step.
inline constexpr uint64_t kDrawsPerStep = 1u << 20;
inline uint64_t first_draw(uint64_t step) { return step * kDrawsPerStep; }

// "<actor_id>-s<seed>-v<version>-d<draw>", and the draw back from it (nullopt for a group id
// of another form, e.g. one from an actor that does not run on demand).
std::string group_id(const std::string& actor_id, uint64_t seed, uint64_t version, uint64_t draw);
std::optional<uint64_t> draw_of(const std::string& group_id);

// The draws `order` gives `actor_id`, in order (empty when none).
std::vector<uint64_t> draws_for(const WorkOrder& order, const std::string& actor_id);

// Spreads `draws` over `actors` round-robin from actors[first % size] on, appending to what
// `items` already holds for each (an actor missing from `items` gets an item). Nothing when
// `actors` is empty. A caller that moves `first` on by the draws it dealt deals every actor the
// same share over time, whatever their number and names.
void assign(std::vector<WorkItem>& items, const std::vector<uint64_t>& draws, const std::vector<std::string>& actors,
            size_t first = 0);

}  // namespace lfh::work
