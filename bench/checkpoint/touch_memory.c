/* First-touch cost of fresh anonymous memory (the cost of every new large buffer a checkpoint
 * write or read allocates): mmap MB megabytes, memset them twice, print MB/s of each pass.
 *   touch_memory MB [thp]     thp = 1: madvise(MADV_HUGEPAGE) first (as glibc.malloc.hugetlb=1)
 * Output: one line "touch MB thp first_MBps second_MBps us_per_4k_page". */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

int main(int argc, char** argv) {
  const size_t mb = argc > 1 ? (size_t)atol(argv[1]) : 512;
  const int thp = argc > 2 ? atoi(argv[2]) : 0;
  const size_t n = mb << 20;
  char* p = mmap(NULL, n, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return 1;
  if (thp) madvise(p, n, MADV_HUGEPAGE);
  const double t0 = now();
  memset(p, 1, n);
  const double t1 = now();
  memset(p, 2, n);
  const double t2 = now();
  printf("touch %zu %d %.0f %.0f %.1f\n", mb, thp, (double)n / 1e6 / (t1 - t0),
         (double)n / 1e6 / (t2 - t1), (t1 - t0) / (double)(n / 4096) * 1e6);
  return 0;
}
