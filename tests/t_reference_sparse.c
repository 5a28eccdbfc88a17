/* ranks: 1 */
/* t_reference_sparse.c - the reference encoders/decoder and the random
 * image generator against hand-built byte streams (the 68-byte classic
 * example of src/include/IceTDevImage.h and a 95-byte layered one among
 * them). */

#include "harness.h"
#include "reference.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Hand-building byte streams. */
typedef struct { unsigned char b[512]; size_t n; } stream;
static void s_u32(stream *s, unsigned int v)
{
    IceTUnsignedInt32 x = v;
    memcpy(s->b + s->n, &x, 4);
    s->n += 4;
}
static void s_f(stream *s, float v) { memcpy(s->b + s->n, &v, 4); s->n += 4; }
static void s_bytes(stream *s, const void *p, size_t k)
{
    memcpy(s->b + s->n, p, k);
    s->n += k;
}
static void s_header(stream *s, unsigned magic, unsigned cf, unsigned df,
                     int w, int h, int max, int size)
{
    s->n = 0;
    s_u32(s, magic); s_u32(s, cf); s_u32(s, df);
    s_u32(s, (unsigned)w); s_u32(s, (unsigned)h); s_u32(s, (unsigned)max);
    s_u32(s, (unsigned)size);
}

static void check_classic_examples(void)
{
    unsigned char col[5][4], out[512];
    float dep[5] = {1.0f, 0.5f, 0.25f, 1.0f, 0.75f};
    stream e;
    size_t n;
    int i;

    for (i = 0; i < 5; i++) {
        col[i][0] = (unsigned char)(10 * i + 1);
        col[i][1] = (unsigned char)(10 * i + 2);
        col[i][2] = (unsigned char)(10 * i + 3);
        col[i][3] = (unsigned char)(10 * i + 4);
    }
    th_config("reference encoder: 68-byte example, Z ubyte+depth");
    s_header(&e, 0x004D6000, 0xC001, 0xD001, 5, 1, 5, 68);
    s_u32(&e, 1); s_u32(&e, 2);
    s_bytes(&e, col[1], 4); s_f(&e, 0.5f);
    s_bytes(&e, col[2], 4); s_f(&e, 0.25f);
    s_u32(&e, 1); s_u32(&e, 1);
    s_bytes(&e, col[4], 4); s_f(&e, 0.75f);
    n = ref_encode_sparse(ICET_COMPOSITE_MODE_Z_BUFFER,
                          ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_FLOAT,
                          5, 1, 5, col, dep, out, sizeof(out));
    TH_CHECK_INT(n, 68);
    TH_CHECK_INT(e.n, 68);
    TH_CHECK_BYTES(out, e.b, 68);
    TH_CHECK_INT(ref_encode_sparse(ICET_COMPOSITE_MODE_Z_BUFFER,
                                   ICET_IMAGE_COLOR_RGBA_UBYTE,
                                   ICET_IMAGE_DEPTH_FLOAT, 5, 1, 5, col, dep,
                                   out, 67), 0);
    th_config_end();

    th_config("reference encoder: BLEND ubyte, colour-only records");
    {
        unsigned char c[4][4] = {{1, 2, 3, 0}, {5, 6, 7, 8}, {9, 9, 9, 0},
                                 {0, 0, 0, 0}};
        s_header(&e, 0x004D6000, 0xC001, 0xD000, 4, 1, 9, 48);
        s_u32(&e, 1); s_u32(&e, 1); s_bytes(&e, c[1], 4);
        s_u32(&e, 2); s_u32(&e, 0);
        n = ref_encode_sparse(ICET_COMPOSITE_MODE_BLEND,
                              ICET_IMAGE_COLOR_RGBA_UBYTE,
                              ICET_IMAGE_DEPTH_FLOAT, 4, 1, 9, c, NULL, out,
                              sizeof(out));
        TH_CHECK_INT(n, 48);
        TH_CHECK_BYTES(out, e.b, 48);
    }
    th_config_end();

    th_config("reference encoder: BLEND float, -0 alpha is inactive");
    {
        float c[3][4] = {{0.5f, 0, 0, 0.5f}, {0.1f, 0.2f, 0.3f, -0.0f},
                         {0, 0, 0, 1e-30f}};
        s_header(&e, 0x004D6000, 0xC002, 0xD000, 1, 3, 3, 76);
        s_u32(&e, 0); s_u32(&e, 1); s_bytes(&e, c[0], 16);
        s_u32(&e, 1); s_u32(&e, 1); s_bytes(&e, c[2], 16);
        n = ref_encode_sparse(ICET_COMPOSITE_MODE_BLEND,
                              ICET_IMAGE_COLOR_RGBA_FLOAT,
                              ICET_IMAGE_DEPTH_NONE, 1, 3, 3, c, NULL, out,
                              sizeof(out));
        TH_CHECK_INT(n, 76);
        TH_CHECK_BYTES(out, e.b, 76);
    }
    th_config_end();

    th_config("reference encoder: Z_BUFFER rgb float (16) and depth only (4)");
    {
        float c[3][3] = {{.1f, .2f, .3f}, {.4f, .5f, .6f}, {.7f, .8f, .9f}};
        float d[3] = {0.0f, 1.0f, 0.999f};
        s_header(&e, 0x004D6000, 0xC003, 0xD001, 3, 1, 3, 76);
        s_u32(&e, 0); s_u32(&e, 1); s_bytes(&e, c[0], 12); s_f(&e, 0.0f);
        s_u32(&e, 1); s_u32(&e, 1); s_bytes(&e, c[2], 12); s_f(&e, 0.999f);
        n = ref_encode_sparse(ICET_COMPOSITE_MODE_Z_BUFFER,
                              ICET_IMAGE_COLOR_RGB_FLOAT,
                              ICET_IMAGE_DEPTH_FLOAT, 3, 1, 3, c, d, out,
                              sizeof(out));
        TH_CHECK_INT(n, 76);
        TH_CHECK_BYTES(out, e.b, 76);
        s_header(&e, 0x004D6000, 0xC000, 0xD001, 3, 1, 3, 52);
        s_u32(&e, 0); s_u32(&e, 1); s_f(&e, 0.0f);
        s_u32(&e, 1); s_u32(&e, 1); s_f(&e, 0.999f);
        n = ref_encode_sparse(ICET_COMPOSITE_MODE_Z_BUFFER,
                              ICET_IMAGE_COLOR_NONE, ICET_IMAGE_DEPTH_FLOAT,
                              3, 1, 3, NULL, d, out, sizeof(out));
        TH_CHECK_INT(n, 52);
        TH_CHECK_BYTES(out, e.b, 52);
    }
    th_config_end();

    th_config("reference encoder: empty and 0-pixel images; invalid input");
    {
        float d[4] = {1.0f, 1.5f, 1.0f, 1.0f};
        unsigned char c[16] = {0};
        s_header(&e, 0x004D6000, 0xC001, 0xD001, 2, 2, 4, 36);
        s_u32(&e, 4); s_u32(&e, 0);
        n = ref_encode_sparse(ICET_COMPOSITE_MODE_Z_BUFFER,
                              ICET_IMAGE_COLOR_RGBA_UBYTE,
                              ICET_IMAGE_DEPTH_FLOAT, 2, 2, 4, c, d, out,
                              sizeof(out));
        TH_CHECK_INT(n, 36);
        TH_CHECK_BYTES(out, e.b, 36);
        s_header(&e, 0x004D6000, 0xC001, 0xD001, 0, 3, 0, 28);
        n = ref_encode_sparse(ICET_COMPOSITE_MODE_Z_BUFFER,
                              ICET_IMAGE_COLOR_RGBA_UBYTE,
                              ICET_IMAGE_DEPTH_FLOAT, 0, 3, 0, c, d, out,
                              sizeof(out));
        TH_CHECK_INT(n, 28);
        TH_CHECK_BYTES(out, e.b, 28);
        TH_CHECK_INT(ref_encode_sparse(ICET_COMPOSITE_MODE_BLEND,
                                       ICET_IMAGE_COLOR_RGB_FLOAT,
                                       ICET_IMAGE_DEPTH_NONE, 1, 1, 1, c, d,
                                       out, sizeof(out)), 0);
        TH_CHECK_INT(ref_encode_sparse(ICET_COMPOSITE_MODE_Z_BUFFER,
                                       ICET_IMAGE_COLOR_RGBA_UBYTE,
                                       ICET_IMAGE_DEPTH_NONE, 1, 1, 1, c, d,
                                       out, sizeof(out)), 0);
        TH_CHECK_INT(ref_sparse_bound(8, 0), 36);
        TH_CHECK_INT(ref_sparse_bound(4, 5), 28 + 8 + 20 + 4 * 3);
        TH_CHECK_INT(ref_sparse_bound(20, 3), 28 + 8 + 60);
        TH_CHECK_INT(ref_sparse_bound(7, 4), 28 + 8 + 28 + 2);
    }
    th_config_end();
}

static void check_decoder(void)
{
    unsigned char col[5][4] = {{0}}, out[512];
    float dep[5] = {1.0f, 0.5f, 0.25f, 1.0f, 0.75f};
    static const unsigned char flags[5] = {0, 1, 1, 0, 1};
    double bg[4] = {0.25, 0.5, 0.75, 1.0};
    ref_sparse s;
    ref_image img;
    const char *why = "";
    stream e;
    size_t n;
    int i, ok;

    for (i = 0; i < 5; i++) col[i][0] = (unsigned char)(50 * i + 1);
    th_config("reference decoder: round trip, zero-length runs, rejects");
    n = ref_encode_sparse(ICET_COMPOSITE_MODE_Z_BUFFER,
                          ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_FLOAT,
                          5, 1, 5, col, dep, out, sizeof(out));
    ok = ref_decode_sparse(out, n, &s, &why);
    TH_CHECK(ok, "decode failed: %s", why);
    if (ok) {
        TH_CHECK_INT(s.num_runs, 2);
        TH_CHECK_BYTES(s.active, flags, 5);
        TH_CHECK(s.color[4] == 51 && s.color[16] == 201 && s.depth[2] == 0.25f
                 && s.depth[0] == 1.0f, "decoded records");
        ref_image_init(&img, 5, 1);
        ref_sparse_to_image(&s, bg, &img);
        TH_CHECK(img.color[0] == 0.25 && img.color[3] == 1.0 &&
                 img.color[4] == 51 / 255.0 && img.depth[1] == 0.5 &&
                 img.depth[3] == 1.0, "to_image");
        ref_image_free(&img);
        ref_sparse_free(&s);
    }

    /* (0,0)(1,2)(0,0)(1,1)(0,0): legal, same pixels */
    s_header(&e, 0x004D6000, 0xC001, 0xD001, 5, 1, 5, 92);
    s_u32(&e, 0); s_u32(&e, 0);
    s_u32(&e, 1); s_u32(&e, 2);
    s_bytes(&e, col[1], 4); s_f(&e, 0.5f);
    s_bytes(&e, col[2], 4); s_f(&e, 0.25f);
    s_u32(&e, 0); s_u32(&e, 0);
    s_u32(&e, 1); s_u32(&e, 1); s_bytes(&e, col[4], 4); s_f(&e, 0.75f);
    s_u32(&e, 0); s_u32(&e, 0);
    TH_CHECK_INT(e.n, 92);
    ok = ref_decode_sparse(e.b, e.n, &s, &why);
    TH_CHECK(ok, "zero-length runs rejected: %s", why);
    if (ok) {
        TH_CHECK_INT(s.num_runs, 5);
        TH_CHECK_BYTES(s.active, flags, 5);
        ref_sparse_free(&s);
    }
    /* malformed variants */
    TH_CHECK(!ref_decode_sparse(e.b, e.n - 1, &s, &why), "size > buffer");
    memcpy(out, e.b, e.n);
    out[0] ^= 1;
    TH_CHECK(!ref_decode_sparse(out, e.n, &s, &why), "bad magic accepted");
    memcpy(out, e.b, e.n);
    out[36] = 2;   /* second run: 2 inactive -> 6 pixels */
    TH_CHECK(!ref_decode_sparse(out, e.n, &s, &why), "6 of 5 pixels");
    memcpy(out, e.b, e.n);
    out[24] = 83;  /* drop the last zero run and one record byte */
    TH_CHECK(!ref_decode_sparse(out, e.n, &s, &why), "truncated record");
    out[24] = 68;  /* runs 1-3 only: 3 of 5 pixels */
    TH_CHECK(!ref_decode_sparse(out, e.n, &s, &why), "fewer pixels");
    th_config_end();
}

static void check_layered(void)
{
    unsigned char col[4][2][4], out[512];
    float dep[4][2];
    static const int counts[4] = {2, 0, 1, 2};
    size_t cnt = sizeof(IceTLayerCount);
    IceTLayerCount one = 1, two = 2;
    stream e;
    size_t n;
    int p, l;

    memset(col, 0, sizeof(col));
    for (p = 0; p < 4; p++) {
        for (l = 0; l < 2; l++) {
            dep[p][l] = 1.0f;
            if (l < counts[p]) {
                col[p][l][0] = (unsigned char)(16 * p + 4 * l + 1);
                col[p][l][3] = (unsigned char)(16 * p + 4 * l + 4);
                dep[p][l] = 0.125f * (float)(p + l);
            }
        }
    }
    th_config("reference layered encoder: 4-pixel example (95 bytes with "
              "1-byte counts)");
    s_header(&e, 0x004D6001, 0xC001, 0xD001, 4, 1, 4,
             (int)(92 + 3 * cnt));
    s_u32(&e, 0); s_u32(&e, 1); s_u32(&e, 2);
    s_bytes(&e, &two, cnt);
    s_bytes(&e, col[0][0], 4); s_f(&e, dep[0][0]);
    s_bytes(&e, col[0][1], 4); s_f(&e, dep[0][1]);
    s_u32(&e, 1); s_u32(&e, 2); s_u32(&e, 3);
    s_bytes(&e, &one, cnt);
    s_bytes(&e, col[2][0], 4); s_f(&e, dep[2][0]);
    s_bytes(&e, &two, cnt);
    s_bytes(&e, col[3][0], 4); s_f(&e, dep[3][0]);
    s_bytes(&e, col[3][1], 4); s_f(&e, dep[3][1]);
    n = ref_encode_sparse_layered(ICET_IMAGE_COLOR_RGBA_UBYTE, 4, 1, 2, 4,
                                  col, dep[0], out, sizeof(out));
    TH_CHECK_INT(n, 92 + 3 * cnt);
    TH_CHECK_INT(e.n, 92 + 3 * cnt);
    if (cnt == 1) {
        TH_CHECK_INT(n, 95);
    }
    TH_CHECK_BYTES(out, e.b, e.n);
    {
        ref_sparse_layered d;
        const char *why = "";
        int ok = ref_decode_sparse_layered(e.b, e.n, &d, &why);
        TH_CHECK(ok, "layered decode: %s", why);
        if (ok) {
            TH_CHECK_INT(d.num_runs, 2);
            TH_CHECK_INT(d.num_fragments, 5);
            for (p = 0; p < 4; p++) {
                TH_CHECK_INT(d.counts[p], counts[p]);
            }
            TH_CHECK_BYTES(d.color + 4 * d.first[3], col[3][0], 8);
            TH_CHECK(d.depth[d.first[2]] == dep[2][0], "decoded depth");
            ref_sparse_layered_free(&d);
        }
        memcpy(out, e.b, e.n);
        out[28 + 8] = 3;    /* first run claims 3 fragments, holds 2 */
        TH_CHECK(!ref_decode_sparse_layered(out, e.n, &d, &why),
                 "wrong fragment total accepted");
        TH_CHECK(!ref_decode_sparse_layered(e.b, e.n - 1, &d, &why),
                 "size beyond the buffer accepted");
    }
    th_config_end();

    th_config("reference layered encoder: stops at the first empty "
              "fragment; cleared = 40 bytes");
    {
        float c[3][4] = {{.5f, 0, 0, .5f}, {0, 0, 0, 0}, {0, .5f, 0, .5f}};
        float d[3] = {0.1f, 0.2f, 0.3f};
        float ce[3][3][4];
        float de[3][3];
        s_header(&e, 0x004D6001, 0xC002, 0xD001, 1, 1, 1,
                 (int)(28 + 12 + cnt + 20));
        s_u32(&e, 0); s_u32(&e, 1); s_u32(&e, 1);
        s_bytes(&e, &one, cnt);
        s_bytes(&e, c[0], 16); s_f(&e, 0.1f);
        n = ref_encode_sparse_layered(ICET_IMAGE_COLOR_RGBA_FLOAT, 1, 1, 3, 1,
                                      c, d, out, sizeof(out));
        TH_CHECK_INT(n, 28 + 12 + cnt + 20);
        TH_CHECK_BYTES(out, e.b, e.n);

        memset(ce, 0, sizeof(ce));
        memset(de, 0, sizeof(de));
        s_header(&e, 0x004D6001, 0xC002, 0xD001, 3, 1, 7, 40);
        s_u32(&e, 3); s_u32(&e, 0); s_u32(&e, 0);
        n = ref_encode_sparse_layered(ICET_IMAGE_COLOR_RGBA_FLOAT, 3, 1, 3, 7,
                                      ce, de[0], out, sizeof(out));
        TH_CHECK_INT(n, 40);
        TH_CHECK_BYTES(out, e.b, 40);
        TH_CHECK_INT(ref_encode_sparse_layered(ICET_IMAGE_COLOR_RGB_FLOAT, 3,
                                               1, 3, 7, ce, de[0], out,
                                               sizeof(out)), 0);
    }
    th_config_end();
}

/* Generator: deterministic, exact in its format, premultiplied, and the
 * density it was asked for; reference encode/decode loses nothing. */
static void check_random(void)
{
    static const IceTEnum formats[3] = {ICET_IMAGE_COLOR_RGBA_UBYTE,
        ICET_IMAGE_COLOR_RGBA_FLOAT, ICET_IMAGE_COLOR_RGB_FLOAT};
    static const double densities[4] = {0.0, 0.3, 0.9, 1.0};
    int f, di, m;

    for (m = 0; m < 2; m++) {
        for (f = 0; f < 3; f++) {
            for (di = 0; di < 4; di++) {
                IceTEnum mode = m ? ICET_COMPOSITE_MODE_BLEND
                                  : ICET_COMPOSITE_MODE_Z_BUFFER;
                ref_random_spec spec;
                ref_image a, b, back;
                th_rng r1, r2;
                int p, n, active = 0, exact = 1, premult = 1, same;
                size_t bytes, cb = ref_color_bytes(formats[f]);
                unsigned char *raw, *enc;
                float *z;
                ref_sparse s;
                const char *why = "";
                double zero[4] = {0, 0, 0, 0};

                if (m && formats[f] == ICET_IMAGE_COLOR_RGB_FLOAT) continue;
                th_config("reference random: %s %s density %.1f",
                          m ? "BLEND" : "Z_BUFFER",
                          f == 0 ? "ubyte" : f == 1 ? "float" : "rgb float",
                          densities[di]);
                spec.mode = mode;
                spec.color_format = formats[f];
                spec.depth_format = m ? ICET_IMAGE_DEPTH_NONE
                                      : ICET_IMAGE_DEPTH_FLOAT;
                spec.density = densities[di];
                spec.run_length = 7;
                spec.depth_levels = 0;
                spec.garbage = 1;
                ref_image_init(&a, 100, 50);
                ref_image_init(&b, 100, 50);
                ref_image_init(&back, 100, 50);
                th_rng_seed(&r1, 77 + (unsigned)di);
                th_rng_seed(&r2, 77 + (unsigned)di);
                ref_random_image(&r1, &spec, &a);
                ref_random_image(&r2, &spec, &b);
                n = ref_num_pixels(&a);
                same = ref_max_color_diff(&a, &b) == 0.0 &&
                       ref_max_depth_diff(&a, &b) == 0.0;
                TH_CHECK(same, "same seed gave different images");
                for (p = 0; p < n; p++) {
                    const double *c = a.color + 4 * p;
                    int k, act = m ? c[3] != 0.0 : a.depth[p] < 1.0;
                    active += act;
                    for (k = 0; k < 4; k++) {
                        double v = c[k];
                        if (f == 0) exact &= floor(v * 255.0) == v * 255.0;
                        else exact &= (double)(float)v == v;
                        if (k < 3 && f != 2) premult &= v <= c[3];
                    }
                    if (!m && act) exact &= a.depth[p] >= 0.0;
                }
                TH_CHECK(exact, "values not exact in the format");
                TH_CHECK(premult, "colour above alpha");
                TH_CHECK(fabs(active / (double)n - densities[di]) < 0.1,
                         "density %.3f, asked %.1f", active / (double)n,
                         densities[di]);

                raw = (unsigned char *)malloc((size_t)n * 16);
                z = (float *)malloc((size_t)n * sizeof(float));
                bytes = (size_t)ref_sparse_bound(cb + (m ? 0 : 4), n);
                enc = (unsigned char *)malloc(bytes);
                ref_image_export(&a, formats[f], spec.depth_format, raw, z);
                bytes = ref_encode_sparse(mode, formats[f], spec.depth_format,
                                          100, 50, n, raw, z, enc, bytes);
                TH_CHECK(bytes > 0, "encoding exceeded the bound");
                if (bytes > 0 && ref_decode_sparse(enc, bytes, &s, &why)) {
                    ref_image expect;
                    ref_image_copy(&expect, &a);
                    if (m == 0) ref_fill_empty(&expect, zero);
                    ref_sparse_to_image(&s, zero, &back);
                    TH_CHECK(ref_max_color_diff(&back, &expect) == 0.0,
                             "round trip changed colours");
                    if (m == 0) {
                        TH_CHECK(ref_max_depth_diff(&back, &expect) == 0.0,
                                 "round trip changed depths");
                    }
                    ref_image_free(&expect);
                    ref_sparse_free(&s);
                } else if (bytes > 0) {
                    TH_CHECK(0, "decode: %s", why);
                }
                free(raw);
                free(z);
                free(enc);
                ref_image_free(&a);
                ref_image_free(&b);
                ref_image_free(&back);
                th_config_end();
            }
        }
    }
}

/* Is the alpha of a raw fragment colour (ubyte if !is_float) nonzero? */
static int frag_alpha(int is_float, const unsigned char *c)
{
    float a;
    if (!is_float) return c[3] != 0;
    memcpy(&a, c + 12, sizeof(a));
    return a != 0.0f;
}

/* ref_random_layers: valid fragment buffers (active fragments first,
 * front to back, empty slots zero with depth 1) that survive the layered
 * encode/decode round trip. */
static void check_random_layers(void)
{
    enum { W = 30, H = 20, L = 4, N = W * H };
    static const IceTEnum formats[2] = {ICET_IMAGE_COLOR_RGBA_UBYTE,
                                        ICET_IMAGE_COLOR_RGBA_FLOAT};
    int f;

    for (f = 0; f < 2; f++) {
        size_t cb = ref_color_bytes(formats[f]);
        unsigned char *col = (unsigned char *)malloc(N * L * cb);
        float *dep = (float *)malloc(N * L * sizeof(float));
        size_t cap = 28 + 12 * (N + 1) + N * (sizeof(IceTLayerCount) +
                                             L * (cb + 4));
        unsigned char *enc = (unsigned char *)malloc(cap);
        int p, l, used = 0, valid = 1, bad_p = -1, order_ok = 1;
        size_t n;
        ref_sparse_layered d;
        const char *why = "";
        th_rng rng;

        th_config("reference random layers %s %dx%d x%d",
                  f ? "float" : "ubyte", W, H, L);
        th_rng_seed(&rng, 4242 + (unsigned)f);
        ref_random_layers(&rng, formats[f], W, H, L, 0.6, col, dep);
        for (p = 0; p < N; p++) {
            int k = 0;
            while (k < L && frag_alpha(f, col + (p * L + k) * cb)) {
                k++;
            }
            used += k > 0;
            for (l = 0; l < L; l++) {
                const unsigned char *c = col + (p * L + l) * cb;
                size_t i;
                if (l < k) {
                    if (dep[p * L + l] < 0.0f || dep[p * L + l] >= 1.0f ||
                        (l > 0 && dep[p * L + l] < dep[p * L + l - 1])) {
                        valid = 0;
                    }
                } else {
                    for (i = 0; i < cb; i++) valid &= c[i] == 0;
                    valid &= dep[p * L + l] == 1.0f;
                }
            }
            if (!valid && bad_p < 0) bad_p = p;
        }
        TH_CHECK(valid, "pixel %d is not a valid fragment list", bad_p);
        TH_CHECK(used > N / 2 && used < N * 7 / 10, "%d of %d pixels used",
                 used, N);

        n = ref_encode_sparse_layered(formats[f], W, H, L, N, col, dep, enc,
                                      cap);
        TH_CHECK(n > 0, "layered encoding failed");
        if (n > 0 && TH_CHECK(ref_decode_sparse_layered(enc, n, &d, &why),
                              "decode: %s", why)) {
            int same = 1;
            for (p = 0; p < N; p++) {
                int k = d.counts[p];
                same &= k <= L;
                if (k > L) break;
                same &= memcmp(d.color + (size_t)d.first[p] * cb,
                               col + (size_t)p * L * cb, (size_t)k * cb) == 0;
                same &= memcmp(d.depth + d.first[p], dep + p * L,
                               (size_t)k * sizeof(float)) == 0;
                /* the fragment after the last copied one is empty */
                same &= k == L || !frag_alpha(f, col + (p * L + k) * cb);
            }
            TH_CHECK(same, "layered round trip changed fragments");
            ref_sparse_layered_free(&d);
        }

        /* the blender sorts: reversing a pixel's fragments changes nothing */
        for (p = 0; p < N; p++) {
            unsigned char rc[L * 16];
            float rd[L];
            double a[4], b[4], zero[4] = {0, 0, 0, 1};
            int k = 0;
            while (k < L && dep[p * L + k] < 1.0f) k++;
            for (l = 0; l < k; l++) {
                memcpy(rc + l * cb, col + (p * L + k - 1 - l) * cb, cb);
                rd[l] = dep[p * L + k - 1 - l];
            }
            ref_blend_fragments(formats[f], col + p * L * cb, dep + p * L, k,
                                zero, a);
            ref_blend_fragments(formats[f], rc, rd, k, zero, b);
            order_ok &= a[0] == b[0] && a[1] == b[1] && a[2] == b[2] &&
                        a[3] == b[3];
        }
        TH_CHECK(order_ok, "fragment blend depends on input order");
        free(col);
        free(dep);
        free(enc);
        th_config_end();
    }
}

int t_reference_sparse(void)
{
    check_classic_examples();
    check_decoder();
    check_layered();
    check_random();
    check_random_layers();
    return 0;
}
