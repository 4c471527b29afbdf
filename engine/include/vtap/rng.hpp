// Deterministic, portable random numbers for the whole engine.
//
// xoshiro256** (Blackman & Vigna 2018) seeded through splitmix64. No std::
// distributions are used anywhere, because their algorithms differ between
// standard libraries; with this class a seed gives the same stream on every
// platform (uniform draws bit-identical; normal draws use std::log/sqrt/cos/sin,
// which glibc rounds correctly for these arguments in practice).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace vtap {

// Everything needed to resume a stream exactly (checkpoints): the four state
// words plus the second Box–Muller value waiting to be returned.
struct RngState {
    std::array<std::uint64_t, 4> s{};
    bool has_cached = false;
    double cached = 0.0;
};

class Rng {
public:
    explicit Rng(std::uint64_t seed) {
        std::uint64_t x = seed;
        for (auto& word : s_) word = splitmix64(x);
        // splitmix64 never yields four zero words in a row, so the state is valid.
    }

    std::uint64_t next_u64() {
        const std::uint64_t result = rotl(s_[1] * 5u, 7) * 9u;
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = rotl(s_[3], 45);
        return result;
    }

    // [0, 1) with 53 random bits (every double of the form k * 2^-53).
    double uniform01() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

    // [a, b) for a < b.
    double uniform(double a, double b) { return a + (b - a) * uniform01(); }

    // Standard normal (mean 0, variance 1), Box–Muller; the second value of each
    // pair is cached and is part of the state (see full_state()).
    double normal() {
        if (has_cached_) {
            has_cached_ = false;
            return cached_;
        }
        const double u1 = 1.0 - uniform01();  // (0, 1]: log is finite
        const double u2 = uniform01();
        const double radius = std::sqrt(-2.0 * std::log(u1));
        const double angle = 6.283185307179586476925286766559 * u2;
        cached_ = radius * std::sin(angle);
        has_cached_ = true;
        return radius * std::cos(angle);
    }

    std::array<std::uint64_t, 4> state() const { return s_; }

    // Restores the four state words and drops any cached normal value
    // (use set_full_state to restore that too).
    void set_state(const std::array<std::uint64_t, 4>& s) {
        if (s[0] == 0 && s[1] == 0 && s[2] == 0 && s[3] == 0)
            throw std::invalid_argument(
                "Rng state: all four words are 0, which xoshiro256** cannot leave; allowed: any state with a nonzero word");
        s_ = s;
        has_cached_ = false;
        cached_ = 0.0;
    }

    RngState full_state() const { return RngState{s_, has_cached_, cached_}; }

    void set_full_state(const RngState& st) {
        set_state(st.s);
        has_cached_ = st.has_cached;
        cached_ = st.has_cached ? st.cached : 0.0;
    }

private:
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

    static std::uint64_t splitmix64(std::uint64_t& x) {
        std::uint64_t z = (x += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }

    std::array<std::uint64_t, 4> s_{};
    bool has_cached_ = false;
    double cached_ = 0.0;
};

}  // namespace vtap
