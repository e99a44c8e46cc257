/* STREAM-like memory bandwidth test (copy, scale, add, triad over arrays much
   larger than the caches); best of NTIMES repeats, in GB/s (1e9 bytes/s).
   Bytes counted as in STREAM: copy/scale 2 x 8 B per element, add/triad 3 x 8 B.
     cc -O3 -fopenmp bench/stream.c -o /tmp/stream && OMP_NUM_THREADS=1 /tmp/stream   */
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>

#define N (20 * 1000 * 1000) /* 160 MB per array */
#define NTIMES 10

static double now(void) { return omp_get_wtime(); }

int main(void)
{
  double *a = malloc(sizeof(double) * N), *b = malloc(sizeof(double) * N),
         *c = malloc(sizeof(double) * N);
#pragma omp parallel for
  for (long i = 0; i < N; i++) { a[i] = 1.0; b[i] = 2.0; c[i] = 0.0; }
  double best[4] = {1e30, 1e30, 1e30, 1e30};
  const double q = 3.0;
  for (int k = 0; k < NTIMES; k++) {
    double t = now();
#pragma omp parallel for
    for (long i = 0; i < N; i++) c[i] = a[i];
    t = now() - t; if (t < best[0]) best[0] = t;
    t = now();
#pragma omp parallel for
    for (long i = 0; i < N; i++) b[i] = q * c[i];
    t = now() - t; if (t < best[1]) best[1] = t;
    t = now();
#pragma omp parallel for
    for (long i = 0; i < N; i++) c[i] = a[i] + b[i];
    t = now() - t; if (t < best[2]) best[2] = t;
    t = now();
#pragma omp parallel for
    for (long i = 0; i < N; i++) a[i] = b[i] + q * c[i];
    t = now() - t; if (t < best[3]) best[3] = t;
  }
  const char *name[4] = {"copy", "scale", "add", "triad"};
  const double bytes[4] = {16.0 * N, 16.0 * N, 24.0 * N, 24.0 * N};
  printf("threads %d\n", omp_get_max_threads());
  for (int k = 0; k < 4; k++) printf("%-6s %8.2f GB/s\n", name[k], bytes[k] / best[k] / 1e9);
  printf("check %g\n", a[N / 2]);
  return 0;
}
