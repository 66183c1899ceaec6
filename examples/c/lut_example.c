/*
 * shorefix C example for lookup maps (docs/map.md): open a map made by
 * `shorefix lut`, sample it at pixel centres and between them, close it.
 *
 *   lut_example MAP.exr
 *
 * Output is one line per sample (numbers with 17 significant digits), the
 * format that scripts/test-ffi.sh compares with the Rust sampler's answers
 * (crates/shorefix-ffi/examples/lut_reference.rs, which picks the same
 * sub-pixels) to 1e-9. Then the same at water levels: at each
 * layer's level, between layers and outside them, with
 * sf_lut_sample_at_level (a map of one surface height has one level).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shorefix.h"

static int print_sample(double u, double v, SfStatus s, const SfLutSample *x)
{
    switch (s) {
    case SF_STATUS_OK:
        printf("sample %.17g %.17g ok %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", u, v,
               x->lat_deg, x->lon_deg, x->h_m, x->east_m, x->north_m, x->range_m,
               x->footprint_along_m, x->footprint_cross_m);
        return 0;
    case SF_STATUS_NO_INTERSECTION: /* at or above the horizon, or within a pixel of it */
    case SF_STATUS_OUTSIDE_IMAGE:   /* outside [-0.5, w - 0.5] x [-0.5, h - 0.5] */
    case SF_STATUS_INVALID_INPUT:   /* NaN/infinite u or v */
    case SF_STATUS_NO_CONVERGENCE:  /* no surface point (not for shorefix maps) */
    case SF_STATUS_LEVEL_OUT_OF_RANGE: /* sf_lut_sample_at_level: outside the layers */
        printf("sample %.17g %.17g %s\n", u, v, sf_status_str(s));
        return 0;
    default:
        fprintf(stderr, "sf_lut_sample: %s\n", sf_status_str(s));
        return 1;
    }
}

/* Water levels: the layers' own, a quarter and half way between neighbours,
 * and a quarter metre outside the layers, on every third pixel of the grid. */
static int level_samples(const SfLut *lut, uint32_t w, uint32_t h)
{
    size_t n = 0;
    if (sf_lut_level_count(lut, &n) != SF_STATUS_OK || n == 0) {
        fprintf(stderr, "sf_lut_level_count failed\n");
        return 1;
    }
    double *levels = malloc(n * sizeof *levels);
    double *at = malloc((3 * n + 1) * sizeof *at);
    int bad = 0;
    if (levels == NULL || at == NULL || sf_lut_levels(lut, levels, n) != SF_STATUS_OK) {
        fprintf(stderr, "sf_lut_levels failed\n");
        free(levels);
        free(at);
        return 1;
    }
    printf("levels %zu", n);
    for (size_t k = 0; k < n; k++)
        printf(" %.17g", levels[k]);
    printf("\n");
    size_t m = 0;
    for (size_t k = 0; k < n; k++)
        at[m++] = levels[k];
    for (size_t k = 0; k + 1 < n; k++) {
        at[m++] = levels[k] + 0.25 * (levels[k + 1] - levels[k]);
        at[m++] = levels[k] + 0.5 * (levels[k + 1] - levels[k]);
    }
    at[m++] = levels[0] - 0.25;
    at[m++] = levels[n - 1] + 0.25;
    for (size_t k = 0; k < m; k++) {
        for (uint32_t b = 0; b < 12; b++) {
            for (uint32_t a = 0; a < 16; a++) {
                if ((a + b) % 3 != 0)
                    continue;
                double u = (double)((a * (w - 1)) / 15), v = (double)((b * (h - 1)) / 11);
                SfLutSample x;
                SfStatus s = sf_lut_sample_at_level(lut, u, v, at[k], &x);
                printf("level %.17g ", at[k]);
                bad |= print_sample(u, v, s, &x);
                s = sf_lut_sample_at_level(lut, u + 0.375, v + 0.625, at[k], &x);
                printf("level %.17g ", at[k]);
                bad |= print_sample(u + 0.375, v + 0.625, s, &x);
            }
        }
    }
    if (n >= 2) {
        /* One grid row half way between the first two layers in one batch
         * call: the same statuses and samples, to the bit. */
        double mid = levels[0] + 0.5 * (levels[1] - levels[0]);
        SfPixel px[16];
        SfLutSample xs[16];
        SfStatus st[16];
        uint32_t row = (8 * (h - 1)) / 11;
        for (uint32_t a = 0; a < 16; a++)
            px[a] = (SfPixel){(double)((a * (w - 1)) / 15), (double)row};
        SfStatus s = sf_lut_sample_at_level_batch(lut, px, 16, mid, xs, 16, st, 16);
        size_t ok = 0;
        if (s != SF_STATUS_OK) {
            fprintf(stderr, "sf_lut_sample_at_level_batch: %s\n", sf_status_str(s));
            bad = 1;
        }
        for (uint32_t a = 0; a < 16 && s == SF_STATUS_OK; a++) {
            SfLutSample one;
            SfStatus s1 = sf_lut_sample_at_level(lut, px[a].u, px[a].v, mid, &one);
            if (s1 != st[a] || (s1 == SF_STATUS_OK && memcmp(&one, &xs[a], sizeof one) != 0)) {
                fprintf(stderr, "level batch and single sample disagree at %u\n", (unsigned)a);
                bad = 1;
            }
            ok += st[a] == SF_STATUS_OK;
        }
        printf("batch level sample 16 ok %zu\n", ok);
    }
    free(levels);
    free(at);
    return bad;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: lut_example MAP.exr\n");
        return 2;
    }
    char message[256];
    SfLut *lut = NULL;
    SfStatus s = sf_lut_open(argv[1], message, sizeof message, &lut);
    if (s != SF_STATUS_OK) {
        fprintf(stderr, "sf_lut_open: %s (%s)\n", message, sf_status_str(s));
        return 1;
    }
    uint32_t w = 0, h = 0;
    SfGeodetic origin;
    int bad = 0;
    if (sf_lut_dimensions(lut, &w, &h) != SF_STATUS_OK ||
        sf_lut_frame_origin(lut, &origin) != SF_STATUS_OK) {
        fprintf(stderr, "sf_lut_dimensions / sf_lut_frame_origin failed\n");
        sf_lut_close(lut);
        return 1;
    }
    printf("dimensions %u %u\n", (unsigned)w, (unsigned)h);
    printf("origin %.17g %.17g %.17g\n", origin.lat_deg, origin.lon_deg, origin.h_m);

    /* A 16 x 12 grid of pixel centres over the whole frame, each also a
     * quarter and five eighths of a pixel further (between centres). */
    for (uint32_t b = 0; b < 12; b++) {
        for (uint32_t a = 0; a < 16; a++) {
            double u = (double)((a * (w - 1)) / 15), v = (double)((b * (h - 1)) / 11);
            SfLutSample x;
            s = sf_lut_sample(lut, u, v, &x);
            bad |= print_sample(u, v, s, &x);
            s = sf_lut_sample(lut, u + 0.375, v + 0.625, &x);
            bad |= print_sample(u + 0.375, v + 0.625, s, &x);
        }
    }
    /* The image's edges and just beyond (a NaN is in status_test.c). */
    const double edge[][2] = {
        {-0.5, -0.5},
        {(double)w - 0.5, (double)h - 0.5},
        {-0.5000001, 10.0},
        {10.0, (double)h - 0.4999},
    };
    for (size_t k = 0; k < sizeof edge / sizeof edge[0]; k++) {
        SfLutSample x;
        s = sf_lut_sample(lut, edge[k][0], edge[k][1], &x);
        bad |= print_sample(edge[k][0], edge[k][1], s, &x);
    }

    /* The same grid row in one batch call: the same statuses and samples. */
    SfPixel px[16];
    SfLutSample xs[16];
    SfStatus st[16];
    uint32_t row = (8 * (h - 1)) / 11;
    for (uint32_t a = 0; a < 16; a++)
        px[a] = (SfPixel){(double)((a * (w - 1)) / 15), (double)row};
    s = sf_lut_sample_batch(lut, px, 16, xs, 16, st, 16);
    if (s != SF_STATUS_OK) {
        fprintf(stderr, "sf_lut_sample_batch: %s\n", sf_status_str(s));
        bad = 1;
    }
    size_t ok = 0;
    for (uint32_t a = 0; a < 16 && s == SF_STATUS_OK; a++) {
        SfLutSample one;
        SfStatus s1 = sf_lut_sample(lut, px[a].u, px[a].v, &one);
        if (s1 != st[a] || (s1 == SF_STATUS_OK && (one.lat_deg != xs[a].lat_deg ||
                                                   one.range_m != xs[a].range_m))) {
            fprintf(stderr, "batch and single sample disagree at %u\n", (unsigned)a);
            bad = 1;
        }
        ok += st[a] == SF_STATUS_OK;
    }
    printf("batch sample 16 ok %zu\n", ok);

    /* The map's own camera: sf_locate at a pixel centre agrees with the map
     * (to the f32 quantisation of east/north: well under a centimetre). */
    SfCamera camera;
    if (sf_lut_camera(lut, &camera) != SF_STATUS_OK) {
        fprintf(stderr, "sf_lut_camera failed\n");
        bad = 1;
    } else {
        for (uint32_t a = 0; a < 16; a++) {
            SfFix f;
            SfLutSample x;
            if (sf_locate(&camera, px[a].u, px[a].v, &f) == SF_STATUS_OK &&
                sf_lut_sample(lut, px[a].u, px[a].v, &x) == SF_STATUS_OK &&
                hypot(f.east_m - x.east_m, f.north_m - x.north_m) > 0.01) {
                fprintf(stderr, "map and camera disagree at (%g, %g)\n", px[a].u, px[a].v);
                bad = 1;
            }
        }
    }
    bad |= level_samples(lut, w, h);
    sf_lut_close(lut);
    sf_lut_close(NULL); /* allowed: does nothing */
    return bad ? EXIT_FAILURE : EXIT_SUCCESS;
}
