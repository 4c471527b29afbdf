// Versioned binary checkpoint of a World (World::save / World::load).
//
// Layout: 8-byte magic "VTAPWRLD", uint32 format version, then little-endian fields in a fixed order (see
// checkpoint.cpp). The version is read right after the magic; any other version is refused with a message naming
// both versions, so an old file never loads into a misinterpreted state.
//
// What is stored: every particle field (incl. the forces of the last evaluation, so the first half-kick after a
// load is the one the uninterrupted run would make), materials, walls, trajectory knots, flux planes, the tangential
// springs of touching grain pairs and of wall contacts, time, step count, dt, gravity, the RNG state, the detector
// policy and the run parameters. Not stored: the candidate list itself — after loading the detector rebuilds, and
// because a grain's forces are summed over its touching pairs in partner order (see world.hpp) whatever superset of
// candidates the list holds, the continuation is bit-identical to never stopping.
#pragma once

#include <cstdint>

namespace vtap::checkpoint {

inline constexpr char kMagic[8] = {'V', 'T', 'A', 'P', 'W', 'R', 'L', 'D'};
inline constexpr std::uint32_t kFormatVersion = 1;

}  // namespace vtap::checkpoint
