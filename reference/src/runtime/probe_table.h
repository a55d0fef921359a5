// The one hash table of the pipeline: open addressing with linear probing over a power-of-two
// array of slots, emptied in O(1) by a generation count, so that a table kept between batches and
// frames costs nothing to clear. Used by the vertex dedup (pipeline/vertex_stage.cpp) and the
// shared-edge table (pipeline/shared_edges.cpp).
//
// What a table holds never depends on where its slots fall: a caller's results are the same for
// any hash function and capacity, only their speed changes.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace glint::runtime {

// A hash of one 64-bit key whose bits are already spread (a pair of ids): one multiply.
[[nodiscard]] inline std::uint64_t hashKey(std::uint64_t key) {
    const std::uint64_t h = key * 0x9e3779b97f4a7c15u;
    return h ^ (h >> 29);
}

// Slot: trivially copyable, with a `std::uint16_t generation` member that is 0 when
// value-initialized; a slot is in use when its generation is the table's.
template <class Slot> class ProbeTable {
public:
    // Empties the table and gives it at least `minSlots` slots (at least 16, a power of two).
    // The caller keeps the load below one: every probe sequence then ends at an empty slot.
    void reset(std::size_t minSlots) {
        std::size_t capacity = 16;
        while (capacity < minSlots) capacity *= 2;
        if (slots_.size() < capacity || ++generation_ == 0) {
            slots_.assign(std::max(capacity, slots_.size()), Slot{});
            generation_ = 1;
        }
        mask_ = capacity - 1;
    }

    // How many slots find() probes over (a power of two, set by reset()).
    [[nodiscard]] std::size_t capacity() const { return mask_ + 1; }

    struct Found {
        Slot* slot;
        bool fresh;  // the slot was empty: it is now in use, its other members value-initialized
    };
    // The first slot on hash's probe sequence that is in use and `is` accepts, or else the first
    // empty one, which it claims.
    template <class Is> [[nodiscard]] Found find(std::uint64_t hash, Is is) {
        for (std::size_t at = std::size_t(hash) & mask_;; at = (at + 1) & mask_) {
            Slot& slot = slots_[at];
            if (slot.generation != generation_) {
                slot = Slot{};
                slot.generation = generation_;
                return {&slot, true};
            }
            if (is(slot)) return {&slot, false};
        }
    }

    // The first slot on hash's probe sequence that is in use and `is` accepts, or null where an
    // empty slot comes first: find() without the claim, for a table that several threads read.
    template <class Is> [[nodiscard]] const Slot* lookup(std::uint64_t hash, Is is) const {
        for (std::size_t at = std::size_t(hash) & mask_;; at = (at + 1) & mask_) {
            const Slot& slot = slots_[at];
            if (slot.generation != generation_) return nullptr;
            if (is(slot)) return &slot;
        }
    }

    // Asks for the cache line of hash's first slot, for a find() or lookup() soon after.
    void prefetch(std::uint64_t hash) const { __builtin_prefetch(&slots_[std::size_t(hash) & mask_]); }

private:
    std::vector<Slot> slots_;
    std::uint16_t generation_ = 0;
    std::size_t mask_ = 0;
};

// A slot of a table that groups items by value (the vertex dedup): the first item of each value.
struct GroupSlot {
    std::int32_t index = 0;     // the first item of its key
    std::uint16_t tag = 0;      // the high bits of its key's hash, compared before the key
    std::uint16_t generation = 0;
};
}  // namespace glint::runtime
