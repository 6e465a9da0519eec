// Counters of one render: rays by kind, intersection tests, acceleration-structure nodes
// visited, time per stage and the work the planning pass skipped. Each thread counts into
// its own Stats; they are summed at the end, so counting needs no atomics.
#pragma once

#include <cstdint>

namespace imgtool::render {

// Cache-line aligned: per-thread counters that sit side by side in a vector must not share a
// line (false sharing would serialise the threads on every increment).
struct alignas(64) Stats {
    std::uint64_t primary_rays = 0, shadow_rays = 0, reflection_rays = 0, refraction_rays = 0;
    std::uint64_t intersection_tests = 0;  // ray–primitive tests
    std::uint64_t node_visits = 0;         // BVH / octree nodes whose box was tested
    std::uint64_t total_internal_reflections = 0;
    std::uint64_t weight_cutoffs = 0;      // branches not traced because their weight was small
    std::uint64_t depth_cutoffs = 0;       // branches not traced because max depth was reached
    std::uint64_t adaptive_subdivisions = 0;
    std::uint64_t samples = 0;             // camera samples shaded
    std::uint64_t pixels = 0;
    std::uint64_t packets = 0;             // coherent primary-ray packets traced together
    std::uint64_t packet_rays = 0;         // rays traced in those packets
    std::uint64_t packet_fallback_rays = 0;  // rays that left a diverging packet (single rays on)
    std::uint64_t shadow_packets = 0;      // shadow rays of a primary packet traced together
    std::uint64_t shadow_packet_rays = 0;  // shadow rays traced in those packets

    Stats& operator+=(const Stats& o) {
        primary_rays += o.primary_rays;
        shadow_rays += o.shadow_rays;
        reflection_rays += o.reflection_rays;
        refraction_rays += o.refraction_rays;
        intersection_tests += o.intersection_tests;
        node_visits += o.node_visits;
        total_internal_reflections += o.total_internal_reflections;
        weight_cutoffs += o.weight_cutoffs;
        depth_cutoffs += o.depth_cutoffs;
        adaptive_subdivisions += o.adaptive_subdivisions;
        samples += o.samples;
        pixels += o.pixels;
        packets += o.packets;
        packet_rays += o.packet_rays;
        packet_fallback_rays += o.packet_fallback_rays;
        shadow_packets += o.shadow_packets;
        shadow_packet_rays += o.shadow_packet_rays;
        return *this;
    }
};

// Seconds spent per stage of a render.
struct StageTimes {
    double load_s = 0, build_s = 0, trace_s = 0, write_s = 0;
};

}  // namespace imgtool::render
