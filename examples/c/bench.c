/*
 * Benchmark of sf_locate_batch from C: the same camera and pixel grid as
 * crates/shorefix-ffi/examples/bench_rust.rs (the Rust API), so the two
 * ns/pixel figures differ only by the cost of the C ABI.
 *
 * Usage: bench-static [REPS]; prints "c_abi sf_locate_batch: min X ns/pixel,
 * median Y ns/pixel (N pixels x REPS)".
 */
#define _POSIX_C_SOURCE 199309L /* clock_gettime under -std=c11 */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "shorefix.h"

#define NU 192
#define NV 108
#define N (NU * NV)

static double now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 15;
    if (reps < 1 || reps > 1000)
        reps = 15;
    SfCameraConfig c;
    sf_camera_config_default(&c);
    c.lens.width = 1920;
    c.lens.height = 1080;
    c.lens.fx = 2201.5;
    c.lens.fy = 2198.25;
    c.lens.cx = 961.25;
    c.lens.cy = 538.75;
    c.lens.distortion[0] = -0.12;
    c.lens.distortion[1] = 0.03;
    c.lens.distortion[2] = 1e-4;
    c.lens.distortion[3] = -2e-4;
    c.pose.camera = (SfGeodetic){54.5330, 18.5630, 73.0};
    c.pose.target = (SfGeodetic){54.5420, 18.5900, 31.4};
    c.surface.refraction = 0.13;
    SfCamera cam;
    SfStatus s = sf_camera_init(&cam, &c);
    if (s != SF_STATUS_OK) {
        fprintf(stderr, "camera: %s\n", sf_status_str(s));
        return 1;
    }
    static SfPixel px[N];
    static SfFix fixes[N];
    static SfStatus st[N];
    for (int j = 0; j < NV; j++)
        for (int i = 0; i < NU; i++)
            px[j * NU + i] = (SfPixel){10.0 * i + 0.25, 10.0 * j + 0.75};

    double *t = malloc(sizeof(double) * (size_t)reps);
    if (t == NULL)
        return 1;
    size_t ok = 0;
    for (int r = -1; r < reps; r++) { /* r = -1: warm-up */
        double t0 = now_ns();
        s = sf_locate_batch(&cam, px, N, fixes, N, st, N);
        double t1 = now_ns();
        if (s != SF_STATUS_OK) {
            fprintf(stderr, "batch: %s\n", sf_status_str(s));
            return 1;
        }
        if (r >= 0)
            t[r] = (t1 - t0) / N;
    }
    for (int k = 0; k < N; k++)
        ok += st[k] == SF_STATUS_OK;
    qsort(t, (size_t)reps, sizeof t[0], cmp);
    printf("c_abi sf_locate_batch: min %.1f ns/pixel, median %.1f ns/pixel (%d pixels, %zu on "
           "the water, x %d)\n",
           t[0], t[reps / 2], N, ok, reps);
    free(t);
    return 0;
}
