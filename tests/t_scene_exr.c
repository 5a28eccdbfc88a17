/* ranks: 1 */
/* t_scene_exr.c - OpenEXR files of the scene (apps/scene/exr_io): a deep
 * scanline round trip through the C API returns every fragment bit for bit
 * (including a rendered layered image), a flat scanline round trip returns
 * every pixel, and bad files are refused. */
#include "harness.h"

#include "scene/exr_io.h"
#include "scene_fixture.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void temp_path(char *buf, size_t n, const char *what)
{
    snprintf(buf, n, "/tmp/t_scene_exr_%ld_%s.exr", (long)getpid(), what);
}

/* Same active fragments per pixel (bitwise); a file keeps no empty slots,
 * so the layer count read back is the largest fragment count, which a
 * render may exceed when a crossed block gave a ray no opacity. */
static int same_fragments(const scene_layered *a, const scene_layered *b, int exact_layers)
{
    size_t p, pixels;
    int bad = 0;
    if (a->width != b->width || a->height != b->height || b->num_layers > a->num_layers
        || (exact_layers && a->num_layers != b->num_layers))
        return TH_CHECK(0, "size %dx%dx%d vs %dx%dx%d", a->width, a->height, a->num_layers,
                        b->width, b->height, b->num_layers);
    pixels = (size_t)a->width * a->height;
    for (p = 0; p < pixels && !bad; p++) {
        int l;
        for (l = 0; l < a->num_layers; l++) {
            const float *ca = a->color + (p * a->num_layers + l) * 4;
            float za = a->depth[p * a->num_layers + l];
            const float *cb = l < b->num_layers ? b->color + (p * b->num_layers + l) * 4 : NULL;
            float zb = l < b->num_layers ? b->depth[p * b->num_layers + l] : 1.0f;
            static const float empty[4] = {0.0f, 0.0f, 0.0f, 0.0f};
            if (!cb) cb = empty;
            if (ca[3] == 0.0f) {
                if (memcmp(cb, empty, sizeof(empty)) || zb != 1.0f) bad = 1;
                break;
            }
            if (memcmp(ca, cb, 4 * sizeof(float)) || memcmp(&za, &zb, sizeof(float))) bad = 1;
        }
    }
    return TH_CHECK(!bad, "pixel %zu differs after the round trip", p - 1);
}

static void deep_handmade(void)
{
    char path[256];
    scene_layered img, back;
    th_rng rng;
    const int W = 7, H = 5, L = 3;
    size_t p, slots = (size_t)W * H * L;
    int l, counts_seen[4] = {0, 0, 0, 0};

    th_config("scene exr: deep scanline round trip of a hand-made layered image");
    th_rng_seed(&rng, 42);
    img.width = W; img.height = H; img.num_layers = L;
    img.color = (float *)calloc(slots * 4, sizeof(float));
    img.depth = (float *)malloc(slots * sizeof(float));
    for (p = 0; p < slots; p++) img.depth[p] = 1.0f;
    /* Pixel p gets (p*5 mod 4 capped at L) fragments - 0, 1, 2 and 3 occur -
     * with odd values: tiny, exact powers of two, alpha exactly 1. */
    for (p = 0; p < (size_t)W * H; p++) {
        int n = (int)((p * 5) % 4);
        float z = 0.0f;
        if (n > L) n = L;
        counts_seen[n]++;
        for (l = 0; l < n; l++) {
            float *c = img.color + (p * L + l) * 4;
            float a = l == 0 && p == 3 ? 1.0f : (float)(0.01 + 0.98 * th_rng_unit(&rng));
            c[3] = a;
            c[0] = a * (float)th_rng_unit(&rng);
            c[1] = a * 0.25f;
            c[2] = p == 7 ? 1e-38f : a * (float)th_rng_unit(&rng);
            z += (float)(0.001 + 0.3 * th_rng_unit(&rng));
            img.depth[p * L + l] = l == 2 && p == 11 ? 0.99999994f : z;
        }
    }
    TH_CHECK(counts_seen[0] && counts_seen[1] && counts_seen[2] && counts_seen[3],
             "test image lacks some fragment count");
    temp_path(path, sizeof(path), "deep");
    TH_CHECK(scene_exr_write_deep(path, &img) == 0, "write deep");
    TH_CHECK(scene_exr_read_deep(path, &back) == 0, "read deep");
    same_fragments(&img, &back, 1);
    scene_layered_free(&back);
    /* No fragment anywhere: zero layers back. */
    memset(img.color, 0, slots * 4 * sizeof(float));
    for (p = 0; p < slots; p++) img.depth[p] = 1.0f;
    TH_CHECK(scene_exr_write_deep(path, &img) == 0, "write empty deep");
    TH_CHECK(scene_exr_read_deep(path, &back) == 0, "read empty deep");
    TH_CHECK(back.num_layers == 0 && back.width == W && back.height == H,
             "empty deep file read as %dx%dx%d", back.width, back.height, back.num_layers);
    scene_layered_free(&back);
    remove(path);
    scene_layered_free(&img);
    th_config_end();
}

static void deep_rendered(void)
{
    char path[256];
    scene_layered img, back;
    long frags = 0;
    size_t p;

    th_config("scene exr: deep round trip of a rendered rank");
    scene_fixture_render(&img);
    for (p = 0; p < (size_t)64 * 40 * (size_t)img.num_layers; p++) frags += img.color[p * 4 + 3] != 0.0f;
    TH_CHECK(frags > 100, "only %ld fragments", frags);
    temp_path(path, sizeof(path), "rank");
    TH_CHECK(scene_exr_write_deep(path, &img) == 0, "write");
    TH_CHECK(scene_exr_read_deep(path, &back) == 0, "read");
    same_fragments(&img, &back, 0);
    remove(path);
    scene_layered_free(&img);
    scene_layered_free(&back);
    th_config_end();
}

static void flat_round_trip(void)
{
    char path[256];
    th_rng rng;
    /* 37 rows: more than one 16-row ZIP chunk, the last one partial. */
    const int W = 13, H = 37;
    size_t p, n = (size_t)W * H;
    float *rgba = (float *)malloc(n * 4 * sizeof(float)), *z = (float *)malloc(n * sizeof(float));
    float *back = NULL, *zback = NULL;
    int w = 0, h = 0;

    th_config("scene exr: flat scanline round trip, with and without Z");
    th_rng_seed(&rng, 7);
    for (p = 0; p < n * 4; p++) rgba[p] = (float)th_rng_unit(&rng);
    for (p = 0; p < n; p++) z[p] = (float)th_rng_unit(&rng);
    rgba[5] = 0.0f;
    rgba[9] = 1e-40f;      /* denormal */
    temp_path(path, sizeof(path), "flat");
    TH_CHECK(scene_exr_write_rgba(path, W, H, rgba, z) == 0, "write");
    TH_CHECK(scene_exr_read_rgba(path, &w, &h, &back, &zback) == 0, "read");
    TH_CHECK(w == W && h == H, "size %dx%d", w, h);
    if (back && zback && w == W && h == H) {
        TH_CHECK_BYTES(back, rgba, n * 4 * sizeof(float));
        TH_CHECK_BYTES(zback, z, n * sizeof(float));
    }
    free(back); free(zback);
    back = zback = NULL;
    TH_CHECK(scene_exr_write_rgba(path, W, H, rgba, NULL) == 0, "write without Z");
    TH_CHECK(scene_exr_read_rgba(path, &w, &h, &back, &zback) == 0, "read without Z");
    TH_CHECK(zback == NULL, "a depth buffer appeared");
    if (back) TH_CHECK_BYTES(back, rgba, n * 4 * sizeof(float));
    free(back);
    /* A flat file is not a deep file and vice versa. */
    {
        scene_layered none;
        fprintf(stderr, "(two expected exr_io errors follow)\n");
        TH_CHECK(scene_exr_read_deep(path, &none) == -1 && none.color == NULL,
                 "flat file read as deep");
        remove(path);
        TH_CHECK(scene_exr_read_rgba(path, &w, &h, &back, NULL) == -1 && back == NULL,
                 "a missing file was read");
    }
    TH_CHECK(scene_exr_write_rgba(path, 0, H, rgba, NULL) == -1, "width 0 accepted");
    free(rgba);
    free(z);
    th_config_end();
}

int t_scene_exr(void)
{
    deep_handmade();
    deep_rendered();
    flat_round_trip();
    return 0;
}
