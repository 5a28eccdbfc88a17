/* ranks: 1 */
/* t_sparse_header.c - IceTSparseImage buffers without the encoders: the
 * size bound of icetSparseImageBufferSizeType (formula at struct
 * bound_case) for every format/mode combination, the 36 bytes of a
 * cleared image byte by byte, getters, dimensions, packaging and the
 * validation done on receive.  Every expected value is
 * worked out by hand in the comments. */

#include "harness.h"

#include <IceT.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>

#include <stdlib.h>
#include <string.h>

#define MAGIC_SPARSE 0x004D6000
#define UB    0xC001   /* ICET_IMAGE_COLOR_RGBA_UBYTE */
#define RGBA  0xC002   /* ICET_IMAGE_COLOR_RGBA_FLOAT */
#define RGB   0xC003   /* ICET_IMAGE_COLOR_RGB_FLOAT */
#define CNONE 0xC000   /* ICET_IMAGE_COLOR_NONE */
#define DF    0xD001   /* ICET_IMAGE_DEPTH_FLOAT */
#define DNONE 0xD000   /* ICET_IMAGE_DEPTH_NONE */
#define ZBUF  0x0301   /* ICET_COMPOSITE_MODE_Z_BUFFER */
#define BLEND 0x0302   /* ICET_COMPOSITE_MODE_BLEND */

static void set_state(IceTEnum mode, IceTEnum color, IceTEnum depth)
{
    icetCompositeMode(mode);
    icetSetColorFormat(color);
    icetSetDepthFormat(depth);
}

static void diag_off(void) { icetDiagnostics(ICET_DIAG_OFF); }
static void diag_on(void)
{
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
}

/* The header and (if run_pixels >= 0) the run (run_pixels, 0) of a cleared
 * sparse image, as the documented layout says. */
static void check_sparse(const void *buffer, IceTInt color, IceTInt depth,
                         IceTInt w, IceTInt h, IceTInt max, IceTInt bytes)
{
    IceTInt expected[7];
    expected[0] = MAGIC_SPARSE;
    expected[1] = color;
    expected[2] = depth;
    expected[3] = w;
    expected[4] = h;
    expected[5] = max;
    expected[6] = bytes;
    TH_CHECK_BYTES(buffer, expected, sizeof(expected));
}

/* One row of the bound table: 28 + 8 + n*r + (r < 8 ? (8 - r)*((n+1)/2)),
 * r = colour + depth bytes (colour only in BLEND). */
struct bound_case {
    IceTEnum mode, color, depth;
    IceTSizeType w, h, expected;
};

static void bounds(void)
{
    static const struct bound_case cases[] = {
        /* Z_BUFFER, 3x2 = 6 pixels, (6+1)/2 = 3 half-pairs */
        {ZBUF, UB, DF, 3, 2, 36 + 6*8},                  /* 84 */
        {ZBUF, RGBA, DF, 3, 2, 36 + 6*20},               /* 156 */
        {ZBUF, RGB, DF, 3, 2, 36 + 6*16},                /* 132 */
        {ZBUF, CNONE, DF, 3, 2, 36 + 6*4 + 4*3},         /* 72 */
        {ZBUF, UB, DNONE, 3, 2, 36 + 6*4 + 4*3},         /* 72 */
        {ZBUF, RGBA, DNONE, 3, 2, 36 + 6*16},            /* 132 */
        {ZBUF, RGB, DNONE, 3, 2, 36 + 6*12},             /* 108 */
        {ZBUF, CNONE, DNONE, 3, 2, 36 + 8*3},            /* 60 */
        /* odd pixel count: 5 pixels, (5+1)/2 = 3 */
        {ZBUF, UB, DNONE, 5, 1, 36 + 5*4 + 4*3},         /* 68 */
        {ZBUF, CNONE, DF, 1, 5, 36 + 5*4 + 4*3},         /* 68 */
        {ZBUF, UB, DF, 5, 1, 36 + 5*8},                  /* 76 */
        {ZBUF, CNONE, DNONE, 1, 1, 36 + 8*1},            /* 44 */
        /* BLEND: records hold colour only, even with DEPTH_FLOAT */
        {BLEND, UB, DF, 3, 2, 36 + 6*4 + 4*3},           /* 72 */
        {BLEND, UB, DNONE, 3, 2, 36 + 6*4 + 4*3},        /* 72 */
        {BLEND, RGBA, DF, 3, 2, 36 + 6*16},              /* 132 */
        {BLEND, RGBA, DNONE, 3, 2, 36 + 6*16},           /* 132 */
        {BLEND, RGB, DF, 3, 2, 36 + 6*12},               /* 108 */
        {BLEND, CNONE, DF, 3, 2, 36 + 8*3},              /* 60 */
        /* no pixels: just the header and one run */
        {ZBUF, UB, DF, 0, 0, 36},
        {ZBUF, RGBA, DF, 7, 0, 36},
        {BLEND, UB, DNONE, 0, 0, 36},
        /* large but in range: 16383*16384 = 268419072 pixels */
        {ZBUF, UB, DF, 16383, 16384, 2147352612},        /* 36 + 8n */
        /* 16384^2 = 2^28: 36 + 4*2^28 + 4*2^27 */
        {ZBUF, CNONE, DF, 16384, 16384, 1610612772},
    };
    size_t i;

    th_config("sparse: buffer size bound for every format and mode");
    for (i = 0; i < sizeof(cases)/sizeof(cases[0]); i++) {
        const struct bound_case *c = &cases[i];
        IceTSizeType got;
        set_state(c->mode, c->color, c->depth);
        got = icetSparseImageBufferSizeType(c->color, c->depth, c->w, c->h);
        TH_CHECK(got == c->expected,
                 "case %d: SizeType(0x%X, 0x%X, %d, %d) = %d, expected %d",
                 (int)i, (unsigned)c->color, (unsigned)c->depth, (int)c->w,
                 (int)c->h, (int)got, (int)c->expected);
        got = icetSparseImageBufferSize(c->w, c->h);
        TH_CHECK(got == c->expected, "case %d: BufferSize = %d, expected %d",
                 (int)i, (int)got, (int)c->expected);
    }
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("sparse: buffer size overflow and invalid arguments");
    set_state(ZBUF, UB, DF);
    diag_off();
    /* 16384^2*8 + 36 > 2^31 - 1 */
    TH_CHECK_INT(icetSparseImageBufferSizeType(UB, DF, 16384, 16384), 0);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(icetSparseImageBufferSizeType(UB, DF, 65536, 65536), 0);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(icetSparseImageBufferSize(-1, 4), 0);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(icetSparseImageBufferSizeType(UB, DF, 4, -1), 0);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    /* Unknown formats count as NONE: colour NONE + depth, 2 pixels:
     * 36 + 2*4 + 4*1 = 48; UB + depth NONE the same. */
    TH_CHECK_INT(icetSparseImageBufferSizeType(0xC007, DF, 2, 1), 48);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    TH_CHECK_INT(icetSparseImageBufferSizeType(UB, 0xD005, 2, 1), 48);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    diag_on();
    th_config_end();
}

static void cleared(void)
{
    IceTInt storage[32];
    unsigned char *bytes = (unsigned char *)storage;
    unsigned char expected[36 + 8];
    IceTSparseImage image;
    int i;

    th_config("sparse: cleared image is 36 bytes, checked byte by byte");
    set_state(ZBUF, UB, DF);
    memset(storage, 0xAB, sizeof(storage));
    image = icetSparseImageAssignBuffer(storage, 3, 2);
    TH_CHECK(!icetSparseImageIsNull(image), "assign gave the null image");
    /* Native-endian IceTInt fields; on little-endian machines: */
    {
        const IceTInt fields[9] = {MAGIC_SPARSE, UB, DF, 3, 2, 6, 36, 6, 0};
        memcpy(expected, fields, 36);
        memset(expected + 36, 0xAB, 8);   /* nothing written past byte 36 */
        TH_CHECK_BYTES(bytes, expected, sizeof(expected));
    }
    {
        const unsigned char le[36] = {
            0x00, 0x60, 0x4D, 0x00,   0x01, 0xC0, 0, 0,   0x01, 0xD0, 0, 0,
            3, 0, 0, 0,   2, 0, 0, 0,   6, 0, 0, 0,   36, 0, 0, 0,
            6, 0, 0, 0,   0, 0, 0, 0 };
        const IceTInt one = 1;
        if (*(const unsigned char *)&one == 1) {
            TH_CHECK_BYTES(bytes, le, sizeof(le));
        }
    }
    TH_CHECK_INT(icetSparseImageGetCompressedBufferSize(image), 36);
    TH_CHECK_INT(icetSparseImageGetWidth(image), 3);
    TH_CHECK_INT(icetSparseImageGetHeight(image), 2);
    TH_CHECK_INT(icetSparseImageGetNumPixels(image), 6);
    TH_CHECK_INT(icetSparseImageGetColorFormat(image), UB);
    TH_CHECK_INT(icetSparseImageGetDepthFormat(image), DF);
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("sparse: formats stamped per mode");
    set_state(BLEND, RGBA, DF);
    memset(storage, 0xAB, sizeof(storage));
    image = icetSparseImageAssignBuffer(storage, 4, 1);
    /* BLEND records are colour only, so the depth format is NONE. */
    check_sparse(storage, RGBA, DNONE, 4, 1, 4, 36);
    TH_CHECK_INT(storage[7], 4);
    TH_CHECK_INT(storage[8], 0);
    TH_CHECK_INT(icetSparseImageGetDepthFormat(image), DNONE);
    set_state(ZBUF, CNONE, DF);
    image = icetSparseImageAssignBuffer(storage, 1, 7);
    check_sparse(storage, CNONE, DF, 1, 7, 7, 36);
    TH_CHECK_INT(storage[7], 7);
    set_state(ZBUF, RGB, DNONE);
    image = icetSparseImageAssignBuffer(storage, 0, 0);
    check_sparse(storage, RGB, DNONE, 0, 0, 0, 36);
    TH_CHECK_INT(storage[7], 0);
    TH_CHECK_INT(storage[8], 0);
    TH_CHECK_NO_ICET_ERROR();
    for (i = 9; i < 32; i++) {
        TH_CHECK(storage[i] == (IceTInt)0xABABABAB, "word %d written", i);
    }
    th_config_end();
}

static void null_and_errors(void)
{
    IceTInt storage[32];
    IceTSparseImage image = icetSparseImageNull(), other;

    th_config("sparse: null image, assign errors, equality");
    TH_CHECK(icetSparseImageIsNull(image), "null is not null");
    TH_CHECK_INT(icetSparseImageGetColorFormat(image), CNONE);
    TH_CHECK_INT(icetSparseImageGetDepthFormat(image), DNONE);
    TH_CHECK_INT(icetSparseImageGetWidth(image), 0);
    TH_CHECK_INT(icetSparseImageGetHeight(image), 0);
    TH_CHECK_INT(icetSparseImageGetNumPixels(image), 0);
    TH_CHECK_INT(icetSparseImageGetCompressedBufferSize(image), 0);
    TH_CHECK(icetSparseImageEqual(image, icetSparseImageNull()),
             "null != null");
    icetClearSparseImage(image);
    TH_CHECK_NO_ICET_ERROR();

    set_state(ZBUF, UB, DF);
    diag_off();
    image = icetSparseImageAssignBuffer(NULL, 2, 2);
    TH_CHECK(icetSparseImageIsNull(image), "NULL buffer accepted");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    memset(storage, 0xAB, sizeof(storage));
    image = icetSparseImageAssignBuffer(storage, 2, -2);
    TH_CHECK(icetSparseImageIsNull(image), "negative height accepted");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    image = icetSparseImageAssignBuffer(storage, 65536, 65536);
    TH_CHECK(icetSparseImageIsNull(image), "2^32 pixels accepted");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK(storage[0] == (IceTInt)0xABABABAB, "failed assign wrote");
    icetSparseImageSetDimensions(icetSparseImageNull(), 1, 1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    diag_on();

    image = icetSparseImageAssignBuffer(storage, 2, 2);
    other = icetSparseImageAssignBuffer(storage + 16, 2, 2);
    TH_CHECK(!icetSparseImageEqual(image, other), "different buffers equal");
    TH_CHECK(icetSparseImageEqual(image,
                                  icetSparseImageAssignBuffer(storage, 1, 1)),
             "same buffer not equal");
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();
}

static void dimensions_and_state(void)
{
    IceTInt storage[32];
    IceTSparseImage image;

    th_config("sparse: set dimensions clears and keeps the capacity");
    set_state(ZBUF, UB, DF);
    image = icetSparseImageAssignBuffer(storage, 4, 3);
    /* pretend some encoder wrote runs */
    storage[6] = 60;
    storage[7] = 2;
    storage[8] = 3;
    icetSparseImageSetDimensions(image, 2, 3);
    TH_CHECK_NO_ICET_ERROR();
    check_sparse(storage, UB, DF, 2, 3, 12, 36);
    TH_CHECK_INT(storage[7], 6);
    TH_CHECK_INT(storage[8], 0);
    icetSparseImageSetDimensions(image, 12, 1);
    check_sparse(storage, UB, DF, 12, 1, 12, 36);
    TH_CHECK_INT(storage[7], 12);
    storage[6] = 44;
    storage[7] = 5;
    icetClearSparseImage(image);
    check_sparse(storage, UB, DF, 12, 1, 12, 36);
    TH_CHECK_INT(storage[7], 12);
    TH_CHECK_INT(storage[8], 0);
    diag_off();
    icetSparseImageSetDimensions(image, 13, 1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetSparseImageSetDimensions(image, 4, 4);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetSparseImageSetDimensions(image, -1, 1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetSparseImageSetDimensions(image, 65536, 65536);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    diag_on();
    check_sparse(storage, UB, DF, 12, 1, 12, 36);
    th_config_end();

    th_config("sparse: state buffer images");
    set_state(ZBUF, RGBA, DF);
    image = icetGetStateBufferSparseImage(ICET_STRATEGY_BUFFER_0, 5, 2);
    TH_CHECK(!icetSparseImageIsNull(image), "state sparse image is null");
    check_sparse(image.opaque_internals, RGBA, DF, 5, 2, 10, 36);
    /* bound: 36 + 10*20 = 236 */
    TH_CHECK(icetStateGetNumEntries(ICET_STRATEGY_BUFFER_0) >= 236,
             "state buffer smaller than the bound");
    set_state(BLEND, UB, DF);
    image = icetGetStateBufferSparseImage(ICET_STRATEGY_BUFFER_1, 3, 3);
    check_sparse(image.opaque_internals, UB, DNONE, 3, 3, 9, 36);
    /* bound: 36 + 9*4 + 4*5 = 92 */
    TH_CHECK(icetStateGetNumEntries(ICET_STRATEGY_BUFFER_1) >= 92,
             "BLEND state buffer smaller than the bound");
    TH_CHECK_NO_ICET_ERROR();
    set_state(ZBUF, UB, DF);
    th_config_end();
}

/* The example of IceTDevImage.h's sparse format: Z_BUFFER, RGBA_UBYTE +
 * depth, 5 pixels with depths 1, .5, .25, 1, .75: runs (1,2)[2 records]
 * (1,1)[1 record] = 28 + 8+16 + 8+8 = 68 bytes. */
static void build_example(IceTInt *buf)
{
    const IceTFloat depths[3] = {0.5f, 0.25f, 0.75f};
    unsigned char *b = (unsigned char *)buf;
    IceTUnsignedInt32 run[2];
    IceTInt header[7] = {MAGIC_SPARSE, UB, DF, 5, 1, 99, 68};
    int r;

    memcpy(b, header, 28);
    run[0] = 1; run[1] = 2;
    memcpy(b + 28, run, 8);
    for (r = 0; r < 2; r++) {
        const unsigned char color[4] = {10, 20, 30, 40};
        memcpy(b + 36 + 8*r, color, 4);
        memcpy(b + 40 + 8*r, &depths[r], 4);
    }
    run[0] = 1; run[1] = 1;
    memcpy(b + 52, run, 8);
    memcpy(b + 60, "\x01\x02\x03\x04", 4);
    memcpy(b + 64, &depths[2], 4);
}

static void package(void)
{
    IceTInt storage[32];
    IceTInt *copy;
    IceTInt saved[17];
    IceTSparseImage image, got;
    void *buffer;
    IceTSizeType size;
    int corruption;

    th_config("sparse: package and unpackage a cleared image");
    set_state(ZBUF, UB, DF);
    image = icetSparseImageAssignBuffer(storage, 4, 3);
    icetSparseImageSetDimensions(image, 3, 2);
    icetSparseImagePackageForSend(image, &buffer, &size);
    TH_CHECK(buffer == (void *)storage, "package copied the image");
    TH_CHECK_INT(size, 36);
    copy = (IceTInt *)malloc(68);
    memcpy(copy, buffer, (size_t)size);
    got = icetSparseImageUnpackageFromReceive(copy);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(got.opaque_internals == (void *)copy, "unpackage moved");
    /* field 5 becomes the received 6 pixels (was 12) */
    check_sparse(copy, UB, DF, 3, 2, 6, 36);
    TH_CHECK_INT(copy[7], 6);
    TH_CHECK_INT(copy[8], 0);
    diag_off();
    icetSparseImagePackageForSend(icetSparseImageNull(), &buffer, &size);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK(buffer == NULL && size == 0, "packaged the null image");
    diag_on();
    th_config_end();

    th_config("sparse: unpackage the documented 68-byte example");
    build_example(copy);
    got = icetSparseImageUnpackageFromReceive(copy);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(!icetSparseImageIsNull(got), "example refused");
    check_sparse(copy, UB, DF, 5, 1, 5, 68);
    TH_CHECK_INT(icetSparseImageGetCompressedBufferSize(got), 68);
    TH_CHECK_INT(icetSparseImageGetNumPixels(got), 5);
    /* A 0-pixel image may have no runs at all: 28 bytes. */
    {
        IceTInt empty[7] = {MAGIC_SPARSE, UB, DF, 0, 0, 0, 28};
        got = icetSparseImageUnpackageFromReceive(empty);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK(!icetSparseImageIsNull(got), "empty image refused");
    }
    /* Zero-length runs are legal anywhere: (0,0)(5,0) = 44 bytes. */
    {
        IceTInt zeros[11] = {MAGIC_SPARSE, RGBA, DNONE, 5, 1, 5, 44,
                             0, 0, 5, 0};
        got = icetSparseImageUnpackageFromReceive(zeros);
        TH_CHECK_NO_ICET_ERROR();
        TH_CHECK(!icetSparseImageIsNull(got), "zero-length run refused");
    }
    th_config_end();

    th_config("sparse: unpackage rejects corrupted buffers");
    build_example(copy);
    memcpy(saved, copy, sizeof(saved));
    diag_off();
    for (corruption = 0; corruption < 14; corruption++) {
        IceTInt before[17];
        memcpy(copy, saved, sizeof(saved));
        switch (corruption) {
          case 0: copy[0] = 0x004D5000; break;     /* full image magic */
          case 1: copy[0] = 0x004D5100; break;     /* pointer image magic */
          case 2: copy[0] = 0x12345678; break;
          case 3: copy[1] = 0xC004; break;         /* unknown colour */
          case 4: copy[2] = 0xD002; break;         /* unknown depth */
          case 5: copy[3] = -5; copy[4] = -1; break;
          case 6: copy[3] = 65536; copy[4] = 65536; break;  /* 2^32 */
          case 7: copy[6] = 20; break;             /* less than a header */
          case 8: copy[6] = -1; break;
          /* bound of 5 pixels of 8 bytes is 76 */
          case 9: copy[6] = 77; break;
          case 10: copy[6] = 60; break;            /* cuts the last run */
          case 11: copy[3] = 4; break;             /* runs cover 5 > 4 */
          case 12: copy[3] = 6; break;             /* runs cover 5 < 6 */
          /* record size 4 (depth NONE): runs no longer end at byte 68 */
          case 13: copy[2] = DNONE; break;
        }
        memcpy(before, copy, sizeof(before));
        got = icetSparseImageUnpackageFromReceive(copy);
        TH_CHECK(icetSparseImageIsNull(got), "corruption %d accepted",
                 corruption);
        TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
        TH_CHECK_BYTES(copy, before, sizeof(before));
    }
    got = icetSparseImageUnpackageFromReceive(NULL);
    TH_CHECK(icetSparseImageIsNull(got), "NULL accepted");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    diag_on();
    free(copy);
    th_config_end();
}

int t_sparse_header(void)
{
    IceTContext context = icetCreateContext(th_comm());
    diag_on();
    bounds();
    cleared();
    null_and_errors();
    dimensions_and_state();
    package();
    icetDestroyContext(context);
    return th_failures() == 0 ? 0 : 1;
}
