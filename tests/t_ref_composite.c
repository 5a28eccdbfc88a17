/* ranks: 1 */
/* t_ref_composite.c - icetCompressedCompressedComposite,
 * icetCompressedComposite and icetComposite against the reference
 * compositor (reference.h) on random pairs and sequences, in Z_BUFFER
 * (exact: the winner's bytes) and BLEND (RGBA_UBYTE within 1/255 per blend
 * step, floats within 1e-6 per step), plus background correction.
 *
 * Tie rule (src/ice-t/composite.c): in Z_BUFFER a pixel replaces another
 * only if strictly nearer; ties keep the FRONT image of a sparse-with-sparse
 * composite and the DESTINATION of a composite into a full image.  Ties
 * only occur in the configurations named "ties"; elsewhere depths are
 * 24-bit random, so the order-independence of Z_BUFFER holds exactly. */

#include "harness.h"
#include "refcheck.h"

#include <IceTDevImage.h>

#include <stdlib.h>
#include <string.h>

static const double zero4[4] = {0.0, 0.0, 0.0, 0.0};

static void random_ref(th_rng *rng, const rc_format *f, double density,
                       int depth_levels, int garbage, ref_image *img)
{
    ref_random_spec spec;
    spec.mode = f->mode;
    spec.color_format = f->color_format;
    spec.depth_format = f->depth_format;
    spec.density = density;
    spec.run_length = 1 + th_rng_range(rng, 0, 9);
    spec.depth_levels = depth_levels;
    spec.garbage = garbage;
    ref_random_image(rng, &spec, img);
}

/* Library sparse image of a reference image (current formats). */
static int to_sparse(const ref_image *src, rc_sparse *out)
{
    rc_image full;
    int ok = rc_image_new(&full, src->width, src->height) &&
             rc_sparse_new(out, src->width, src->height);
    if (ok) {
        rc_image_fill(&full, src);
        icetCompressImage(full.image, out->image);
    }
    rc_image_free(&full);
    return ok;
}

/* Decodes a library sparse image; checks it is well formed and what it
 * claims to be; img gets its pixels (inactive: transparent black). */
static int read_sparse(const rc_sparse *s, const rc_format *f,
                       ref_image *img, ref_sparse *dec)
{
    IceTSizeType size;
    const unsigned char *bytes = rc_sparse_bytes(s, &size);
    const char *why = "";
    IceTEnum want_depth = f->mode == ICET_COMPOSITE_MODE_BLEND
                        ? ICET_IMAGE_DEPTH_NONE : f->depth_format;
    if (!TH_CHECK(bytes && ref_decode_sparse(bytes, (size_t)size, dec, &why),
                  "library sparse image is malformed: %s", why)) {
        return 0;
    }
    TH_CHECK_INT(dec->width, img->width);
    TH_CHECK_INT(dec->height, img->height);
    TH_CHECK_INT(dec->color_format, f->color_format);
    TH_CHECK_INT(dec->depth_format, want_depth);
    TH_CHECK(size <= icetSparseImageBufferSize(img->width, img->height),
             "%d bytes exceed the bound", (int)size);
    ref_sparse_to_image(dec, zero4, img);
    return 1;
}

/* Active flags of the composite of two images: either input active. */
static void check_union_flags(const ref_sparse *dec, const ref_image *a,
                              const ref_image *b, IceTEnum mode)
{
    int p, n = ref_num_pixels(a), bad = -1;
    for (p = 0; p < n && bad < 0; p++) {
        int want = rc_active(a, p, mode) || rc_active(b, p, mode);
        if ((dec->active[p] != 0) != want) bad = p;
    }
    TH_CHECK(bad < 0, "pixel %d active flag differs from the union", bad);
}

static void pair_config(const rc_format *f, int w, int h, double da,
                        double db, int ties, unsigned long long seed)
{
    int zmode = f->mode == ICET_COMPOSITE_MODE_Z_BUFFER;
    ref_image a, b, e, got;
    rc_sparse sa, sb, sd;
    rc_image dest, srcfull;
    ref_sparse dec;
    th_rng rng;
    int on_top;

    memset(&sa, 0, sizeof(sa)); memset(&sb, 0, sizeof(sb));
    memset(&sd, 0, sizeof(sd)); memset(&dest, 0, sizeof(dest));
    memset(&srcfull, 0, sizeof(srcfull));
    th_config("composite pair %s %dx%d densities %.1f/%.1f%s", f->name, w, h,
              da, db, ties ? " ties (front / destination kept)" : "");
    rc_use_format(f);
    rc_set_background(zero4, 0);
    th_rng_seed(&rng, seed);
    ref_image_init(&a, w, h);
    ref_image_init(&b, w, h);
    ref_image_init(&e, w, h);
    ref_image_init(&got, w, h);
    random_ref(&rng, f, da, ties ? 3 : 0, 1, &a);
    random_ref(&rng, f, db, ties ? 3 : 0, 1, &b);

    /* compressed-compressed: a in front of b */
    if (!TH_CHECK(to_sparse(&a, &sa) && to_sparse(&b, &sb) &&
                  rc_sparse_new(&sd, w, h), "could not make images")) {
        goto done;
    }
    icetCompressedCompressedComposite(sa.image, sb.image, sd.image);
    TH_CHECK_NO_ICET_ERROR();
    if (read_sparse(&sd, f, &got, &dec)) {
        check_union_flags(&dec, &a, &b, f->mode);
        ref_sparse_free(&dec);
        if (zmode) {
            ref_z_composite(&a, &b, &e);    /* ties keep the front image */
            rc_expect_decompressed(&e, f->mode, zero4);
            RC_CHECK_COLORS(&got, &e, f->color_format, 0);
            RC_CHECK_DEPTHS(&got, &e);
        } else {
            ref_blend_composite(&a, &b, &e);
            RC_CHECK_COLORS(&got, &e, f->color_format, 1);
        }
    }

    /* compressed into full, and full into full, both stacking orders */
    for (on_top = 0; on_top < 2; on_top++) {
        int pass;
        for (pass = 0; pass < 2; pass++) {
            if (!TH_CHECK(rc_image_new(&dest, w, h), "no image")) goto done;
            rc_image_fill(&dest, &b);
            if (pass == 0) {
                icetCompressedComposite(dest.image, sa.image, on_top);
            } else {
                if (!TH_CHECK(rc_image_new(&srcfull, w, h), "no image")) {
                    goto done;
                }
                rc_image_fill(&srcfull, &a);
                icetComposite(dest.image, srcfull.image, on_top);
                rc_image_free(&srcfull);
            }
            TH_CHECK_NO_ICET_ERROR();
            rc_image_read(&dest, &got);
            if (zmode) {
                ref_z_composite(&b, &a, &e);   /* destination kept on ties */
                RC_CHECK_COLORS(&got, &e, f->color_format, 0);
                RC_CHECK_DEPTHS(&got, &e);
            } else {
                if (on_top) ref_blend_composite(&a, &b, &e);
                else ref_blend_composite(&b, &a, &e);
                RC_CHECK_COLORS(&got, &e, f->color_format, 1);
            }
            rc_image_free(&dest);
        }
    }

done:
    rc_sparse_free(&sa);
    rc_sparse_free(&sb);
    rc_sparse_free(&sd);
    rc_image_free(&dest);
    rc_image_free(&srcfull);
    ref_image_free(&a);
    ref_image_free(&b);
    ref_image_free(&e);
    ref_image_free(&got);
    th_config_end();
}

/* n images in a random visibility order, composited three ways. */
static void sequence_config(const rc_format *f, int w, int h, int n,
                            unsigned long long seed)
{
    int zmode = f->mode == ICET_COMPOSITE_MODE_Z_BUFFER;
    ref_image imgs[8], e, got;
    rc_sparse sp[8], acc[2];
    rc_image dest;
    ref_sparse dec;
    int order[8], i, k, cur, ok = 1, way;
    th_rng rng;

    memset(sp, 0, sizeof(sp));
    memset(acc, 0, sizeof(acc));
    memset(&dest, 0, sizeof(dest));
    th_config("composite sequence %s %dx%d of %d images", f->name, w, h, n);
    rc_use_format(f);
    rc_set_background(zero4, 0);
    th_rng_seed(&rng, seed);
    for (i = 0; i < n; i++) {
        order[i] = i;
    }
    for (i = n - 1; i > 0; i--) {       /* Fisher-Yates */
        int j = th_rng_range(&rng, 0, i), t = order[i];
        order[i] = order[j];
        order[j] = t;
    }
    for (i = 0; i < n; i++) {
        ref_image_init(&imgs[i], w, h);
        /* no garbage: empty pixels agree whichever image they come from */
        random_ref(&rng, f, 0.2 + 0.6 * th_rng_unit(&rng), 0, 0, &imgs[i]);
        ok &= to_sparse(&imgs[i], &sp[i]);
    }
    ref_image_init(&e, w, h);
    ref_image_init(&got, w, h);
    ok &= rc_sparse_new(&acc[0], w, h) && rc_sparse_new(&acc[1], w, h);
    if (!TH_CHECK(ok, "could not make images")) goto done;
    if (zmode) {
        ref_z_ordered(imgs, order, n, &e);
        rc_expect_decompressed(&e, f->mode, zero4);
    } else {
        ref_blend_ordered(imgs, order, n, &e);
    }

    /* way 0: front to back (acc in front); way 1: back to front */
    for (way = 0; way < 2; way++) {
        const rc_sparse *prev = way == 0 ? &sp[order[0]] : &sp[order[n - 1]];
        cur = 0;
        for (k = 1; k < n; k++) {
            const rc_sparse *next = way == 0 ? &sp[order[k]]
                                             : &sp[order[n - 1 - k]];
            if (way == 0) {
                icetCompressedCompressedComposite(prev->image, next->image,
                                                  acc[cur].image);
            } else {
                icetCompressedCompressedComposite(next->image, prev->image,
                                                  acc[cur].image);
            }
            prev = &acc[cur];
            cur ^= 1;
        }
        TH_CHECK_NO_ICET_ERROR();
        if (read_sparse(prev, f, &got, &dec)) {
            ref_sparse_free(&dec);
            RC_CHECK_COLORS(&got, &e, f->color_format, zmode ? 0 : n - 1);
            if (zmode) RC_CHECK_DEPTHS(&got, &e);
        }
    }

    /* way 2: into a full image of the back-most, each next one on top */
    if (TH_CHECK(rc_image_new(&dest, w, h), "no image")) {
        rc_image_fill(&dest, &imgs[order[n - 1]]);
        for (k = n - 2; k >= 0; k--) {
            icetCompressedComposite(dest.image, sp[order[k]].image,
                                    ICET_SRC_ON_TOP);
        }
        TH_CHECK_NO_ICET_ERROR();
        rc_image_read(&dest, &got);
        if (zmode) {
            /* pixels empty everywhere keep the back image's (zero) colour */
            RC_CHECK_COLORS(&got, &e, f->color_format, 0);
            RC_CHECK_DEPTHS(&got, &e);
        } else {
            RC_CHECK_COLORS(&got, &e, f->color_format, n - 1);
        }
    }

done:
    for (i = 0; i < n; i++) {
        ref_image_free(&imgs[i]);
        rc_sparse_free(&sp[i]);
    }
    rc_sparse_free(&acc[0]);
    rc_sparse_free(&acc[1]);
    rc_image_free(&dest);
    ref_image_free(&e);
    ref_image_free(&got);
    th_config_end();
}

/* BLEND: icetImageCorrectBackground and the correcting decompression put
 * the true background under the result. */
static void background_config(const rc_format *f, int w, int h,
                              unsigned long long seed)
{
    static const double bg[4] = {64 / 255.0, 128 / 255.0, 0.0, 1.0};
    ref_image a, e, got;
    rc_image img;
    rc_sparse sa;
    th_rng rng;

    memset(&img, 0, sizeof(img));
    memset(&sa, 0, sizeof(sa));
    th_config("background correction %s %dx%d", f->name, w, h);
    rc_use_format(f);
    rc_set_background(zero4, 0);
    rc_set_background(bg, 1);
    th_rng_seed(&rng, seed);
    ref_image_init(&a, w, h);
    ref_image_init(&got, w, h);
    random_ref(&rng, f, 0.6, 0, 0, &a);
    ref_image_copy(&e, &a);
    ref_correct_background(&e, bg);
    if (TH_CHECK(rc_image_new(&img, w, h) && to_sparse(&a, &sa),
                 "could not make images")) {
        rc_image_fill(&img, &a);
        icetImageCorrectBackground(img.image);
        TH_CHECK_NO_ICET_ERROR();
        rc_image_read(&img, &got);
        RC_CHECK_COLORS(&got, &e, f->color_format, 1);

        rc_image_fill(&img, &a);     /* overwritten by the decompression */
        icetDecompressImageCorrectBackground(sa.image, img.image);
        TH_CHECK_NO_ICET_ERROR();
        rc_image_read(&img, &got);
        RC_CHECK_COLORS(&got, &e, f->color_format, 1);
    }
    rc_image_free(&img);
    rc_sparse_free(&sa);
    ref_image_free(&a);
    ref_image_free(&e);
    ref_image_free(&got);
    th_config_end();
}

int t_ref_composite(void)
{
    static const int dims[][2] = {{1, 1}, {13, 7}, {64, 32}};
    static const double dens[][2] = {{0.5, 0.5}, {0.1, 0.9}, {1.0, 1.0},
                                     {0.0, 0.7}};
    static const int counts[] = {2, 3, 5, 8};
    IceTContext ctx = icetCreateContext(th_comm());
    unsigned long long seed = 5000;
    int f, s, d, c;

    for (f = 0; f < rc_num_formats; f++) {
        const rc_format *fm = &rc_formats[f];
        for (s = 0; s < 3; s++) {
            for (d = 0; d < 4; d++) {
                pair_config(fm, dims[s][0], dims[s][1], dens[d][0],
                            dens[d][1], 0, seed++);
            }
        }
        if (fm->mode == ICET_COMPOSITE_MODE_Z_BUFFER) {
            pair_config(fm, 32, 16, 0.8, 0.8, 1, seed++);
        }
        for (c = 0; c < 4; c++) {
            sequence_config(fm, 24, 10, counts[c], seed++);
        }
        if (fm->mode == ICET_COMPOSITE_MODE_BLEND) {
            background_config(fm, 17, 9, seed++);
        }
    }
    icetDestroyContext(ctx);
    return 0;
}
