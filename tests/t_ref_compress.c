/* ranks: 1 */
/* t_ref_compress.c - icetCompressImage / icetCompressSubImage against the
 * reference encoder, byte for byte, on random images of every format and
 * mode; decompression must give back the image (inactive pixels as
 * background) and every size must respect icetSparseImageBufferSize. */

#include "harness.h"
#include "refcheck.h"

#include <IceTDevImage.h>

#include <stdlib.h>
#include <string.h>

typedef struct { int w, h; } size2;

static const size2 sizes[] = {{0, 0}, {1, 1}, {7, 3}, {1, 33}, {64, 64},
                              {251, 13}};
static const double densities[] = {0.0, 0.05, 0.5, 0.95, 1.0};
static const int run_lengths[] = {1, 12};

static void one_config(const rc_format *f, size2 sz, double density,
                       int run_length, unsigned long long seed)
{
    static const double bg[4] = {0.0, 1.0, 0.0, 1.0};
    int n = sz.w * sz.h;
    size_t cb = ref_color_bytes(f->color_format);
    size_t rec = cb + (f->mode == ICET_COMPOSITE_MODE_Z_BUFFER
                       ? ref_depth_bytes(f->depth_format) : 0);
    ref_random_spec spec;
    ref_image src, back, expect;
    rc_image full, out;
    rc_sparse sparse;
    unsigned char *raw = NULL, *enc = NULL;
    float *z = NULL;
    size_t enc_cap, enc_size;
    IceTSizeType lib_size;
    const unsigned char *lib;
    th_rng rng;

    memset(&full, 0, sizeof(full));
    memset(&out, 0, sizeof(out));
    memset(&sparse, 0, sizeof(sparse));
    th_config("compress %s %dx%d density %.2f runs %d", f->name, sz.w, sz.h,
              density, run_length);
    rc_use_format(f);
    rc_set_background(bg, 0);
    spec.mode = f->mode;
    spec.color_format = f->color_format;
    spec.depth_format = f->depth_format;
    spec.density = density;
    spec.run_length = run_length;
    spec.depth_levels = 0;
    spec.garbage = 1;
    th_rng_seed(&rng, seed);
    ref_image_init(&src, sz.w, sz.h);
    ref_image_init(&back, sz.w, sz.h);
    ref_random_image(&rng, &spec, &src);

    if (!rc_image_new(&full, sz.w, sz.h) || !rc_sparse_new(&sparse, sz.w, sz.h)
        || !rc_image_new(&out, sz.w, sz.h)) {
        TH_CHECK(0, "could not make the library images");
        goto done;
    }
    TH_CHECK_INT(icetImageBufferSize(sz.w, sz.h),
                 28 + n * (long long)(cb + ref_depth_bytes(f->depth_format)));
    TH_CHECK_INT(icetSparseImageBufferSize(sz.w, sz.h),
                 ref_sparse_bound(rec, n));
    rc_image_fill(&full, &src);

    /* Reference bytes from the exact arrays the library got. */
    raw = (unsigned char *)malloc((size_t)n * 16 + 1);
    z = (float *)malloc(((size_t)n + 1) * sizeof(float));
    enc_cap = (size_t)ref_sparse_bound(rec, n);
    enc = (unsigned char *)malloc(enc_cap);
    ref_image_export(&src, f->color_format, f->depth_format, raw, z);
    enc_size = ref_encode_sparse(f->mode, f->color_format, f->depth_format,
                                 sz.w, sz.h, n, raw, z, enc, enc_cap);
    TH_CHECK(enc_size > 0, "reference encoding exceeded the bound");

    /* a freshly assigned sparse image is one inactive run */
    lib = rc_sparse_bytes(&sparse, &lib_size);
    TH_CHECK_INT(lib_size, 36);

    icetCompressImage(full.image, sparse.image);
    TH_CHECK_NO_ICET_ERROR();
    lib = rc_sparse_bytes(&sparse, &lib_size);
    TH_CHECK_INT(icetSparseImageGetCompressedBufferSize(sparse.image),
                 lib_size);
    TH_CHECK(lib_size <= icetSparseImageBufferSize(sz.w, sz.h),
             "%d bytes used, bound %d", (int)lib_size,
             (int)icetSparseImageBufferSize(sz.w, sz.h));
    if (TH_CHECK_INT(lib_size, enc_size) && lib) {
        TH_CHECK_BYTES(lib, enc, enc_size);
    }

    /* decompress gives the image back, empty pixels as background */
    icetDecompressImage(sparse.image, out.image);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_INT(icetImageGetWidth(out.image), sz.w);
    TH_CHECK_INT(icetImageGetHeight(out.image), sz.h);
    rc_image_read(&out, &back);
    ref_image_copy(&expect, &src);
    rc_expect_decompressed(&expect, f->mode, bg);
    RC_CHECK_COLORS(&back, &expect, f->color_format, 0);
    if (f->mode == ICET_COMPOSITE_MODE_Z_BUFFER) {
        RC_CHECK_DEPTHS(&back, &expect);
    }
    ref_image_free(&expect);

    /* a sub range: same runs as encoding those pixels alone */
    if (n > 2) {
        int off = n / 3, len = n / 2;
        size_t sub = ref_encode_sparse(f->mode, f->color_format,
                                       f->depth_format, len, 1, n,
                                       raw + cb * (size_t)off, z + off, enc,
                                       enc_cap);
        icetCompressSubImage(full.image, off, len, sparse.image);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK_INT(icetSparseImageGetNumPixels(sparse.image), len);
        lib = rc_sparse_bytes(&sparse, &lib_size);
        if (TH_CHECK_INT(lib_size, sub) && lib && sub > 28) {
            /* header fields 0-2 and 6, then the runs */
            TH_CHECK_BYTES(lib, enc, 12);
            TH_CHECK_BYTES(lib + 24, enc + 24, sub - 24);
        }
    }

done:
    free(raw);
    free(z);
    free(enc);
    rc_image_free(&full);
    rc_image_free(&out);
    rc_sparse_free(&sparse);
    ref_image_free(&src);
    ref_image_free(&back);
    th_config_end();
}

int t_ref_compress(void)
{
    IceTContext ctx = icetCreateContext(th_comm());
    unsigned long long seed = 1000;
    int f, s, d, r;

    for (f = 0; f < rc_num_formats; f++) {
        for (s = 0; s < (int)(sizeof(sizes) / sizeof(sizes[0])); s++) {
            for (d = 0; d < (int)(sizeof(densities) / sizeof(densities[0]));
                 d++) {
                for (r = 0; r < 2; r++) {
                    /* tiny images: one run length is enough */
                    if (r == 1 && sizes[s].w * sizes[s].h < 4) continue;
                    one_config(&rc_formats[f], sizes[s], densities[d],
                               run_lengths[r], seed++);
                }
            }
        }
    }
    icetDestroyContext(ctx);
    return 0;
}
