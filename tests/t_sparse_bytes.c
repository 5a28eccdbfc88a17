/* ranks: 1 */
/* t_sparse_bytes.c - the active-pixel encoding byte for byte (the format
 * of src/include/IceTDevImage.h, written into the expected streams below by
 * hand): that header's 68-byte example, all-active, all-inactive and
 * 0-pixel images, BLEND colour-only records, sub-image and region
 * compression (also from an image of pointers), decompression round trips
 * with background (and true background) handling, and the rejection of
 * corrupt runs. */

#include "harness.h"
#include "sparse_util.h"

#include <IceTDevImage.h>

#include <string.h>

#define MAGIC 0x004D6000

static const IceTFloat no_f[4] = {0, 0, 0, 0};

/* RGBA_UBYTE colour of pixel i in the tests: distinct bytes. */
static void ub_color(int i, IceTUByte c[4])
{
    c[0] = (IceTUByte)(10*i + 1);
    c[1] = (IceTUByte)(10*i + 2);
    c[2] = (IceTUByte)(10*i + 3);
    c[3] = (IceTUByte)(10*i + 4);
}

/* A w x h RGBA_UBYTE + DEPTH_FLOAT image with ub_color and given depths. */
static IceTImage z_ubyte_image(int w, int h, const float *depths)
{
    IceTImage image = su_image(w, h);
    IceTUByte *c = icetImageGetColorub(image);
    IceTFloat *d = icetImageGetDepthf(image);
    int i;
    for (i = 0; i < w*h; i++) {
        ub_color(i, c + 4*i);
        d[i] = depths[i];
    }
    return image;
}

/* Record of pixel i: colour bytes then the depth float. */
static void z_record(su_bytes *s, int i, float depth)
{
    IceTUByte c[4];
    ub_color(i, c);
    su_raw(s, c, 4);
    su_f32(s, depth);
}

static const float example_depths[5] = {1.0f, 0.5f, 0.25f, 1.0f, 0.75f};

static void example_68(void)
{
    su_bytes e;
    IceTImage image;
    IceTSparseImage sparse;
    th_config("section 10 example: Z ubyte+depth 5 pixels -> 68 bytes");
    su_begin(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    image = z_ubyte_image(5, 1, example_depths);
    sparse = su_sparse(5, 1);
    icetCompressImage(image, sparse);
    TH_CHECK_NO_ICET_ERROR();
    /* (1,2)[p1][p2] (1,1)[p4] */
    su_header(&e, MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_FLOAT,
              5, 1, 5);
    su_u32(&e, 1); su_u32(&e, 2);
    z_record(&e, 1, 0.5f); z_record(&e, 2, 0.25f);
    su_u32(&e, 1); su_u32(&e, 1);
    z_record(&e, 4, 0.75f);
    su_finish(&e);
    TH_CHECK_INT(e.n, 68);
    SU_CHECK_SPARSE(sparse, &e);
    su_end();
    th_config_end();
}

static void all_active_inactive_empty(void)
{
    static const float active3[3] = {0.1f, 0.2f, 0.3f};
    static const float inactive8[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    su_bytes e;
    IceTSparseImage sparse;
    IceTImage image;
    int i;

    th_config("all active, all inactive, 0 pixels");
    su_begin(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    /* All active: one run (0,3), 28 + 8 + 24 = 60 bytes. */
    image = z_ubyte_image(3, 1, active3);
    sparse = su_sparse(3, 1);
    icetCompressImage(image, sparse);
    su_header(&e, MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_FLOAT,
              3, 1, 3);
    su_u32(&e, 0); su_u32(&e, 3);
    for (i = 0; i < 3; i++) z_record(&e, i, active3[i]);
    su_finish(&e);
    TH_CHECK_INT(e.n, 60);
    SU_CHECK_SPARSE(sparse, &e);

    /* All inactive: one run (8,0), 36 bytes. */
    image = z_ubyte_image(4, 2, inactive8);
    sparse = su_sparse(4, 2);
    icetCompressImage(image, sparse);
    su_header(&e, MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_FLOAT,
              4, 2, 8);
    su_u32(&e, 8); su_u32(&e, 0);
    su_finish(&e);
    TH_CHECK_INT(e.n, 36);
    SU_CHECK_SPARSE(sparse, &e);

    /* 0 pixels: no runs at all, 28 bytes (the buffer was made for 8). */
    image = su_image(0, 0);
    icetCompressImage(image, sparse);
    su_header(&e, MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_FLOAT,
              0, 0, 8);
    su_finish(&e);
    TH_CHECK_INT(e.n, 28);
    SU_CHECK_SPARSE(sparse, &e);
    TH_CHECK_NO_ICET_ERROR();
    su_end();
    th_config_end();
}

static void blend_colour_only(void)
{
    static const IceTUByte ub[4][4] = {
        {9, 9, 9, 0}, {1, 2, 3, 255}, {4, 5, 6, 128}, {7, 7, 7, 0}};
    static const IceTFloat fl[3][4] = {
        {0.25f, 0.5f, 0.125f, 0.5f}, {0.5f, 0.5f, 0.5f, 0.0f},
        {1.0f, 0.0f, 0.0f, 1.0f}};
    su_bytes e;
    IceTImage image;
    IceTSparseImage sparse;

    th_config("BLEND colour-only records, UBYTE and FLOAT, depth ignored");
    /* The state carries DEPTH_FLOAT; BLEND records still hold colour only
     * and the sparse image says DEPTH_NONE. */
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    image = su_image(4, 1);
    memcpy(icetImageGetColorub(image), ub, sizeof(ub));
    sparse = su_sparse(4, 1);
    icetCompressImage(image, sparse);
    TH_CHECK_NO_ICET_ERROR();
    /* alpha 0,255,128,0: (1,2)[p1][p2] (1,0) = 28+8+8+8 = 52 */
    su_header(&e, MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_NONE,
              4, 1, 4);
    su_u32(&e, 1); su_u32(&e, 2);
    su_raw(&e, ub[1], 4); su_raw(&e, ub[2], 4);
    su_u32(&e, 1); su_u32(&e, 0);
    su_finish(&e);
    TH_CHECK_INT(e.n, 52);
    SU_CHECK_SPARSE(sparse, &e);

    su_formats(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_FLOAT,
               ICET_IMAGE_DEPTH_NONE);
    image = su_image(3, 1);
    memcpy(icetImageGetColorf(image), fl, sizeof(fl));
    sparse = su_sparse(3, 1);
    icetCompressImage(image, sparse);
    TH_CHECK_NO_ICET_ERROR();
    /* alpha .5, 0, 1: (0,1)[p0] (1,1)[p2] = 28+8+16+8+16 = 76 */
    su_header(&e, MAGIC, ICET_IMAGE_COLOR_RGBA_FLOAT, ICET_IMAGE_DEPTH_NONE,
              3, 1, 3);
    su_u32(&e, 0); su_u32(&e, 1); su_raw(&e, fl[0], 16);
    su_u32(&e, 1); su_u32(&e, 1); su_raw(&e, fl[2], 16);
    su_finish(&e);
    TH_CHECK_INT(e.n, 76);
    SU_CHECK_SPARSE(sparse, &e);

    /* RGB_FLOAT cannot blend: ICET_INVALID_VALUE and a cleared image. */
    icetDiagnostics(ICET_DIAG_OFF);
    su_formats(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGB_FLOAT,
               ICET_IMAGE_DEPTH_NONE);
    image = su_image(3, 1);
    sparse = su_sparse(3, 1);
    icetCompressImage(image, sparse);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    su_header(&e, MAGIC, ICET_IMAGE_COLOR_RGB_FLOAT, ICET_IMAGE_DEPTH_NONE,
              3, 1, 3);
    su_u32(&e, 3); su_u32(&e, 0);
    su_finish(&e);
    SU_CHECK_SPARSE(sparse, &e);

    /* Z_BUFFER without a depth buffer: ICET_INVALID_OPERATION. */
    su_formats(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
               ICET_IMAGE_DEPTH_NONE);
    image = su_image(2, 1);
    sparse = su_sparse(2, 1);
    icetCompressImage(image, sparse);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    su_end();
    th_config_end();
}

static void sub_image_and_region(void)
{
    /* Source 3x2 (pixel index y*3+x), all at depth .5 but (2,1). */
    static const float src_depths[6] = {0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 1.0f};
    IceTInt source_viewport[4] = {1, 0, 2, 2};
    IceTInt target_viewport[4] = {1, 1, 2, 2};
    su_bytes e, region;
    IceTImage image, pointers;
    IceTSparseImage sparse;
    void *pointer_buffer;

    th_config("sub-image and region compression");
    su_begin(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    /* Pixels [1,4) of the 68-byte example: depths .5,.25,1 ->
     * (0,2)[p1][p2] (1,0) = 28+8+16+8 = 60, a 3x1 image. */
    image = z_ubyte_image(5, 1, example_depths);
    sparse = su_sparse(5, 1);
    icetCompressSubImage(image, 1, 3, sparse);
    TH_CHECK_NO_ICET_ERROR();
    su_header(&e, MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_FLOAT,
              3, 1, 5);
    su_u32(&e, 0); su_u32(&e, 2);
    z_record(&e, 1, 0.5f); z_record(&e, 2, 0.25f);
    su_u32(&e, 1); su_u32(&e, 0);
    su_finish(&e);
    SU_CHECK_SPARSE(sparse, &e);

    /* Source columns 1-2 of the 3x2 image at (1,1) of a 4x3 target:
     *   row 0: 4 inactive; row 1: x=0 inactive, x=1,2 <- s1, s2, x=3 inact.
     *   row 2: x=0 inactive, x=1 <- s4, x=2 <- s5 (depth 1), x=3 inactive
     * -> (5,2)[s1][s2] (2,1)[s4] (2,0) = 28+24+16+8 = 76 bytes. */
    image = z_ubyte_image(3, 2, src_depths);
    sparse = su_sparse(4, 3);
    icetCompressImageRegion(image, source_viewport, target_viewport, 4, 3,
                            sparse);
    TH_CHECK_NO_ICET_ERROR();
    su_header(&region, MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE,
              ICET_IMAGE_DEPTH_FLOAT, 4, 3, 12);
    su_u32(&region, 5); su_u32(&region, 2);
    z_record(&region, 1, 0.5f); z_record(&region, 2, 0.5f);
    su_u32(&region, 2); su_u32(&region, 1);
    z_record(&region, 4, 0.5f);
    su_u32(&region, 2); su_u32(&region, 0);
    su_finish(&region);
    TH_CHECK_INT(region.n, 76);
    SU_CHECK_SPARSE(sparse, &region);

    /* The same from an image of pointers to the same arrays. */
    pointer_buffer = su_alloc((size_t)icetImagePointerBufferSize());
    pointers = icetImagePointerAssignBuffer(pointer_buffer, 3, 2,
                                            icetImageGetColorub(image),
                                            icetImageGetDepthf(image));
    sparse = su_sparse(4, 3);
    icetCompressImageRegion(pointers, source_viewport, target_viewport, 4, 3,
                            sparse);
    TH_CHECK_NO_ICET_ERROR();
    SU_CHECK_SPARSE(sparse, &region);

    /* A viewport that leaves its image: ICET_INVALID_VALUE. */
    icetDiagnostics(ICET_DIAG_OFF);
    source_viewport[0] = 2;
    icetCompressImageRegion(image, source_viewport, target_viewport, 4, 3,
                            sparse);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetCompressSubImage(image, 4, 3, sparse);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    su_end();
    th_config_end();
}

/* Compress + decompress of a random image gives back the image with
 * inactive pixels as background (depth 1). */
static void round_trip(IceTEnum mode, IceTEnum color, IceTEnum depth,
                       const char *name)
{
    static const IceTUByte bg_ub[4] = {10, 20, 30, 40};
    static const IceTFloat bg_f[4] = {0.25f, 0.5f, 0.75f, 1.0f};
    const int w = 13, h = 7, n = w*h;
    IceTImage image, out;
    IceTSparseImage sparse;
    IceTSizeType cb;
    const unsigned char *c;
    const unsigned char *oc;
    const float *d = NULL, *od = NULL;
    th_rng rng;
    int i, bad = -1;

    th_config("round trip %s 13x7", name);
    su_begin(mode, color, depth);
    su_background(bg_ub, bg_f);
    th_rng_seed(&rng, 77);
    image = su_image(w, h);
    c = (const unsigned char *)icetImageGetColorVoid(image, &cb);
    for (i = 0; i < n; i++) {
        int active = th_rng_range(&rng, 0, 2) != 0;
        unsigned char *p = (unsigned char *)c + i*cb;
        if (color == ICET_IMAGE_COLOR_RGBA_UBYTE) {
            int k;
            for (k = 0; k < 4; k++) p[k] = (unsigned char)th_rng_range(&rng, 1, 255);
            if (mode == ICET_COMPOSITE_MODE_BLEND && !active) p[3] = 0;
        } else if (cb > 0) {
            float f[4];
            int k;
            for (k = 0; k < 4; k++) f[k] = (float)th_rng_unit(&rng) + 0.01f;
            if (mode == ICET_COMPOSITE_MODE_BLEND && !active) f[3] = 0;
            memcpy(p, f, (size_t)cb);
        }
        if (depth == ICET_IMAGE_DEPTH_FLOAT) {
            icetImageGetDepthf(image)[i] =
                mode == ICET_COMPOSITE_MODE_Z_BUFFER && !active
                ? 1.0f : (float)th_rng_unit(&rng)*0.99f;
        }
    }
    sparse = su_sparse(w, h);
    icetCompressImage(image, sparse);
    out = su_image(w, h);
    icetDecompressImage(sparse, out);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_INT(icetImageGetWidth(out), w);
    TH_CHECK_INT(icetImageGetHeight(out), h);
    oc = (const unsigned char *)icetImageGetColorConstVoid(out, NULL);
    if (depth == ICET_IMAGE_DEPTH_FLOAT) {
        d = icetImageGetDepthcf(image);
        od = icetImageGetDepthcf(out);
    }
    for (i = 0; i < n && bad < 0; i++) {
        int active;
        const void *want;
        if (mode == ICET_COMPOSITE_MODE_Z_BUFFER) {
            active = d[i] < 1.0f;
        } else if (color == ICET_IMAGE_COLOR_RGBA_UBYTE) {
            active = c[4*i + 3] != 0;
        } else {
            float a;
            memcpy(&a, c + 16*i + 12, 4);
            active = a != 0.0f;
        }
        want = active ? (const void *)(c + i*cb)
             : color == ICET_IMAGE_COLOR_RGBA_UBYTE ? (const void *)bg_ub
             : (const void *)bg_f;
        if (memcmp(oc + i*cb, want, (size_t)cb) != 0) bad = i;
        if (od != NULL) {
            float want_d = mode == ICET_COMPOSITE_MODE_Z_BUFFER && active
                         ? d[i] : 1.0f;
            if (od[i] != want_d) bad = i;
        }
    }
    TH_CHECK(bad < 0, "pixel %d differs after the round trip", bad);
    su_end();
    th_config_end();
}

static void decompress_variants(void)
{
    static const IceTUByte bg_ub[4] = {5, 6, 7, 8};
    static const IceTUByte true_ub[4] = {0, 255, 0, 255};
    static const IceTUByte px[3][4] = {
        {100, 50, 0, 128}, {0, 0, 0, 0}, {200, 10, 10, 100}};
    su_bytes e;
    IceTImage image, out;
    IceTSparseImage sparse;
    const IceTUByte *o;
    const IceTFloat *od;
    th_config("decompress sub-image and correct-background variants");
    su_begin(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    su_background(bg_ub, no_f);
    su_true_background(true_ub, no_f);
    image = su_image(3, 1);
    memcpy(icetImageGetColorub(image), px, sizeof(px));
    sparse = su_sparse(3, 1);
    icetCompressImage(image, sparse);

    /* Into pixels 2..4 of a 6-pixel image; others untouched (zero). */
    out = su_image(6, 1);
    icetDecompressSubImage(sparse, 2, out);
    TH_CHECK_NO_ICET_ERROR();
    o = icetImageGetColorcub(out);
    od = icetImageGetDepthcf(out);
    {
        static const IceTUByte want[6][4] = {
            {0, 0, 0, 0}, {0, 0, 0, 0}, {100, 50, 0, 128}, {5, 6, 7, 8},
            {200, 10, 10, 100}, {0, 0, 0, 0}};
        TH_CHECK_BYTES(o, want, sizeof(want));
        TH_CHECK(od[2] == 1.0f && od[3] == 1.0f && od[4] == 1.0f
                 && od[0] == 0.0f, "depths %g %g %g %g", od[0], od[2], od[3],
                 od[4]);
    }

    /* Correct background: active = pixel over (0,255,0,255) rounded to
     * nearest and clamped; inactive = the true background.
     *   (100,50,0,128): 100 + round(0*127/255) = 100,
     *                   50 + round(255*127/255) = 177, 0, 128+127 = 255
     *   (200,10,10,100): 200 + 0, 10 + round(255*155/255) = 165, 10,
     *                   100 + 155 = 255 */
    out = su_image(3, 1);
    icetDecompressImageCorrectBackground(sparse, out);
    TH_CHECK_NO_ICET_ERROR();
    {
        static const IceTUByte want[3][4] = {
            {100, 177, 0, 255}, {0, 255, 0, 255}, {200, 165, 10, 255}};
        TH_CHECK_BYTES(icetImageGetColorcub(out), want, sizeof(want));
    }
    out = su_image(4, 1);
    icetDecompressSubImageCorrectBackground(sparse, 1, out);
    TH_CHECK_NO_ICET_ERROR();
    {
        static const IceTUByte want[4][4] = {
            {0, 0, 0, 0}, {100, 177, 0, 255}, {0, 255, 0, 255},
            {200, 165, 10, 255}};
        TH_CHECK_BYTES(icetImageGetColorcub(out), want, sizeof(want));
    }

    /* Zero-length runs anywhere are accepted:
     * (0,0)(1,1)[p0](0,0)(0,0)(1,0) over 3 pixels, hand-written. */
    su_header(&e, MAGIC, ICET_IMAGE_COLOR_RGBA_UBYTE, ICET_IMAGE_DEPTH_NONE,
              3, 1, 3);
    su_u32(&e, 0); su_u32(&e, 0);
    su_u32(&e, 1); su_u32(&e, 1); su_raw(&e, px[0], 4);
    su_u32(&e, 0); su_u32(&e, 0);
    su_u32(&e, 0); su_u32(&e, 0);
    su_u32(&e, 1); su_u32(&e, 0);
    su_finish(&e);
    sparse = icetSparseImageNull();
    {
        void *buffer = su_alloc(e.n);
        memcpy(buffer, e.b, e.n);
        sparse.opaque_internals = buffer;
    }
    out = su_image(3, 1);
    icetDecompressImage(sparse, out);
    TH_CHECK_NO_ICET_ERROR();
    {
        static const IceTUByte want[3][4] = {
            {5, 6, 7, 8}, {100, 50, 0, 128}, {5, 6, 7, 8}};
        TH_CHECK_BYTES(icetImageGetColorcub(out), want, sizeof(want));
    }
    su_end();
    th_config_end();
}

/* Each corruption of the 68-byte example must raise ICET_INVALID_VALUE and
 * never read or write out of bounds (the sanitizer build checks that). */
static void corrupt_runs(void)
{
    struct { int offset; IceTInt value; const char *what; } cases[] = {
        {28, 6, "first inactive count past the pixel count"},
        {32, 5, "first active count past the pixel count"},
        {52, 0x7FFFFFFF, "second inactive count huge"},
        {56, 2, "second active count past the used bytes"},
        {24, 60, "used size cuts the last record"},
        {24, 56, "used size cuts the last run header"},
        {24, 30, "used size inside the first run header"},
    };
    size_t k;
    th_config("corrupt runs are rejected with ICET_INVALID_VALUE");
    su_begin(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
             ICET_IMAGE_DEPTH_FLOAT);
    icetDiagnostics(ICET_DIAG_OFF);
    for (k = 0; k < sizeof(cases)/sizeof(cases[0]); k++) {
        IceTImage image = z_ubyte_image(5, 1, example_depths);
        IceTSparseImage sparse = su_sparse(5, 1);
        IceTSparseImage part = su_sparse(5, 1);
        IceTImage out = su_image(5, 1);
        unsigned char *bytes = (unsigned char *)sparse.opaque_internals;
        icetCompressImage(image, sparse);
        TH_CHECK_INT(icetSparseImageGetCompressedBufferSize(sparse), 68);
        memcpy(bytes + cases[k].offset, &cases[k].value, 4);
        icetDecompressImage(sparse, out);
        TH_CHECK(icetGetError() == ICET_INVALID_VALUE,
                 "decompress accepted: %s", cases[k].what);
        icetSparseImageCopyPixels(sparse, 1, 4, part);
        TH_CHECK(icetGetError() == ICET_INVALID_VALUE,
                 "copy pixels accepted: %s", cases[k].what);
        icetCompressedComposite(out, sparse, 1);
        TH_CHECK(icetGetError() == ICET_INVALID_VALUE,
                 "composite accepted: %s", cases[k].what);
    }
    su_end();
    th_config_end();
}

int t_sparse_bytes(void)
{
    example_68();
    all_active_inactive_empty();
    blend_colour_only();
    sub_image_and_region();
    round_trip(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
               ICET_IMAGE_DEPTH_FLOAT, "Z ubyte+depth");
    round_trip(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_FLOAT,
               ICET_IMAGE_DEPTH_FLOAT, "Z float+depth");
    round_trip(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGB_FLOAT,
               ICET_IMAGE_DEPTH_FLOAT, "Z rgb-float+depth");
    round_trip(ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_NONE,
               ICET_IMAGE_DEPTH_FLOAT, "Z depth only");
    round_trip(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_UBYTE,
               ICET_IMAGE_DEPTH_NONE, "BLEND ubyte");
    round_trip(ICET_COMPOSITE_MODE_BLEND, ICET_IMAGE_COLOR_RGBA_FLOAT,
               ICET_IMAGE_DEPTH_FLOAT, "BLEND float (+ ignored depth)");
    decompress_variants();
    corrupt_runs();
    return th_failures() == 0 ? 0 : 1;
}
