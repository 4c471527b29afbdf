// Steps a checkpointed bed from C++ alone, for profilers: build with
//   cmake -S engine -B /tmp/vtap-prof -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVTAP_ENGINE_BENCH=ON
//   cmake --build /tmp/vtap-prof --target profile_step
//   perf record -g /tmp/vtap-prof/profile_step build/bench-cache/mono_10000.vtap 500 1
// (the Python module is stripped, so perf sees no symbols there).
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "vtap/world.hpp"

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: %s CHECKPOINT STEPS [THREADS]\n", argv[0]);
        return 2;
    }
    auto world = vtap::World::load(argv[1]);
    const long steps = std::atol(argv[2]);
    world->set_threads(argc > 3 ? std::atoi(argv[3]) : 1);
    world->step(20);  // first build and force evaluation, as in bench_engine.py
    const auto t0 = std::chrono::steady_clock::now();
    world->step(static_cast<std::uint64_t>(steps));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%zu grains, %ld steps: %.1f ns per particle-step\n", world->n_particles(), steps,
                s / static_cast<double>(steps) / static_cast<double>(world->n_particles()) * 1e9);
}
