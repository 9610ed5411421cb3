// Stall probe: spins for T seconds reading the clock and counts the gaps (> 2 ms) in which the
// process did not run. On an idle core there are none; bench/scaling/stall_probe.sh runs one copy
// alone and then two at once, which shows what the host takes from a vCPU when both are busy.
//   stall_probe SECONDS LABEL   prints: LABEL gaps N stalled S s of T s (F %), longest L ms, and
//                               the gaps by length (2-10, 10-50, 50-150, > 150 ms)
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: stall_probe SECONDS LABEL\n");
    return 2;
  }
  const double seconds = std::atof(argv[1]);
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last = start;
  int gaps = 0;
  double stalled = 0.0, longest = 0.0;
  std::array<int, 4> by_length{};  // 2-10, 10-50, 50-150, > 150 ms
  for (;;) {
    const auto now = Clock::now();
    const double gap = std::chrono::duration<double>(now - last).count();
    last = now;
    if (gap > 0.002) {
      ++gaps, stalled += gap;
      longest = gap > longest ? gap : longest;
      ++by_length[gap < 0.010 ? 0 : gap < 0.050 ? 1 : gap < 0.150 ? 2 : 3];
    }
    if (std::chrono::duration<double>(now - start).count() >= seconds) break;
  }
  std::printf("%-8s gaps %4d  stalled %6.3f s of %.1f s (%5.2f %%)  longest %6.1f ms  by length "
              "2-10/10-50/50-150/>150 ms: %d/%d/%d/%d\n",
              argv[2], gaps, stalled, seconds, 100.0 * stalled / seconds, 1e3 * longest,
              by_length[0], by_length[1], by_length[2], by_length[3]);
  return 0;
}
