/* ranks: 1 */
/* t_image.c - IceTImage buffers: header bytes, sizes, accessors and their
 * errors, pointer images, dimensions, pixel copies, clears, packaging,
 * background correction and output adjustment.  Expected sizes and header
 * fields are written out by hand from the documented layout. */

#include "harness.h"

#include <IceT.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>

#include <stdlib.h>
#include <string.h>

#define MAGIC_IMAGE    0x004D5000
#define MAGIC_POINTERS 0x004D5100
#define UB   ICET_IMAGE_COLOR_RGBA_UBYTE
#define RGBA ICET_IMAGE_COLOR_RGBA_FLOAT
#define RGB  ICET_IMAGE_COLOR_RGB_FLOAT
#define CNONE ICET_IMAGE_COLOR_NONE
#define DF   ICET_IMAGE_DEPTH_FLOAT
#define DNONE ICET_IMAGE_DEPTH_NONE

static void set_formats(IceTEnum color, IceTEnum depth)
{
    icetSetColorFormat(color);
    icetSetDepthFormat(depth);
}

/* The 7 header fields as the documented layout says they must be. */
static void check_header(const void *buffer, IceTInt magic, IceTEnum color,
                         IceTEnum depth, IceTInt w, IceTInt h, IceTInt max,
                         IceTInt bytes)
{
    IceTInt expected[7];
    expected[0] = magic;
    expected[1] = (IceTInt)color;
    expected[2] = (IceTInt)depth;
    expected[3] = w;
    expected[4] = h;
    expected[5] = max;
    expected[6] = bytes;
    TH_CHECK_BYTES(buffer, expected, sizeof(expected));
}

static void null_image(void)
{
    IceTImage image = icetImageNull();
    IceTSizeType ps = 99;

    th_config("image: null image getters and accessors");
    TH_CHECK(icetImageIsNull(image), "null image is not null");
    TH_CHECK_INT(icetImageGetColorFormat(image), CNONE);
    TH_CHECK_INT(icetImageGetDepthFormat(image), DNONE);
    TH_CHECK_INT(icetImageGetWidth(image), 0);
    TH_CHECK_INT(icetImageGetHeight(image), 0);
    TH_CHECK_INT(icetImageGetNumPixels(image), 0);
    TH_CHECK(icetImageEqual(image, icetImageNull()), "null != null");
    TH_CHECK(icetImageGetColorConstVoid(image, &ps) == NULL, "colour of null");
    TH_CHECK_INT(ps, 0);
    ps = 99;
    TH_CHECK(icetImageGetDepthConstVoid(image, &ps) == NULL, "depth of null");
    TH_CHECK_INT(ps, 0);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(icetImageGetColorub(image) == NULL, "ub of null");
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(icetImageGetColorcf(image) == NULL, "cf of null");
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(icetImageGetDepthcf(image) == NULL, "depth cf of null");
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    th_config_end();
}

static void buffer_sizes(void)
{
    th_config("image: buffer sizes, overflow and invalid formats");
    /* 28 + w*h*(colour + depth bytes), 3x2 = 6 pixels */
    TH_CHECK_INT(icetImageBufferSizeType(UB, DF, 3, 2), 76);
    TH_CHECK_INT(icetImageBufferSizeType(RGBA, DF, 3, 2), 148);
    TH_CHECK_INT(icetImageBufferSizeType(RGB, DF, 3, 2), 124);
    TH_CHECK_INT(icetImageBufferSizeType(RGB, DNONE, 3, 2), 100);
    TH_CHECK_INT(icetImageBufferSizeType(UB, DNONE, 3, 2), 52);
    TH_CHECK_INT(icetImageBufferSizeType(CNONE, DF, 3, 2), 52);
    TH_CHECK_INT(icetImageBufferSizeType(CNONE, DNONE, 3, 2), 28);
    TH_CHECK_INT(icetImageBufferSizeType(RGBA, DF, 0, 7), 28);
    /* 10000^2 * 8 + 28 still fits an int32 */
    TH_CHECK_INT(icetImageBufferSizeType(UB, DF, 10000, 10000), 800000028);
    TH_CHECK_NO_ICET_ERROR();
    set_formats(RGBA, DNONE);
    TH_CHECK_INT(icetImageBufferSize(3, 2), 124);
    set_formats(UB, DF);
    TH_CHECK_INT(icetImageBufferSize(3, 2), 76);
    TH_CHECK_NO_ICET_ERROR();

    icetDiagnostics(ICET_DIAG_OFF);
    TH_CHECK_INT(icetImageBufferSizeType(UB, DF, 20000, 20000), 0);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(icetImageBufferSizeType(UB, DF, 65536, 65536), 0);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(icetImageBufferSizeType(UB, DF, -1, 2), 0);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    /* an unknown format counts as NONE */
    TH_CHECK_INT(icetImageBufferSizeType(0xC004, DF, 2, 2), 44);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    TH_CHECK_INT(icetImageBufferSizeType(UB, 0xD002, 2, 2), 44);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    th_config_end();
}

static void assign_and_accessors(void)
{
    IceTInt storage[64];
    unsigned char *buf = (unsigned char *)storage;
    IceTImage image;
    IceTSizeType ps;

    th_config("image: assign buffer header and RGBA_UBYTE accessors");
    set_formats(UB, DF);
    memset(storage, 0xAB, sizeof(storage));
    image = icetImageAssignBuffer(storage, 3, 2);
    TH_CHECK(!icetImageIsNull(image), "assign gave the null image");
    check_header(buf, MAGIC_IMAGE, UB, DF, 3, 2, 6, 76);
    TH_CHECK_INT(icetImageGetWidth(image), 3);
    TH_CHECK_INT(icetImageGetHeight(image), 2);
    TH_CHECK_INT(icetImageGetNumPixels(image), 6);
    TH_CHECK_INT(icetImageGetColorFormat(image), UB);
    TH_CHECK_INT(icetImageGetDepthFormat(image), DF);
    TH_CHECK((unsigned char *)icetImageGetColorub(image) == buf + 28,
             "colour not at byte 28");
    TH_CHECK((unsigned char *)icetImageGetColorui(image) == buf + 28, "ui");
    TH_CHECK((const unsigned char *)icetImageGetColorcub(image) == buf + 28,
             "cub");
    TH_CHECK((const unsigned char *)icetImageGetColorcui(image) == buf + 28,
             "cui");
    TH_CHECK((unsigned char *)icetImageGetDepthf(image) == buf + 28 + 24,
             "depth not right after the colour");
    TH_CHECK((const unsigned char *)icetImageGetDepthcf(image) == buf + 52,
             "depth cf");
    ps = 0;
    TH_CHECK((unsigned char *)icetImageGetColorVoid(image, &ps) == buf + 28,
             "colour void");
    TH_CHECK_INT(ps, 4);
    ps = 0;
    TH_CHECK((unsigned char *)icetImageGetDepthVoid(image, &ps) == buf + 52,
             "depth void");
    TH_CHECK_INT(ps, 4);
    TH_CHECK(icetImageGetColorConstVoid(image, NULL) == buf + 28, "NULL ps");
    TH_CHECK(icetImageGetDepthConstVoid(image, NULL) == buf + 52, "NULL ps");
    TH_CHECK_NO_ICET_ERROR();
    icetDiagnostics(ICET_DIAG_OFF);
    TH_CHECK(icetImageGetColorf(image) == NULL, "float view of ubyte");
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(icetImageGetColorcf(image) == NULL, "const float view of ubyte");
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    TH_CHECK(icetImageEqual(image, icetImageAssignBuffer(storage, 1, 1)),
             "images on one buffer differ");
    th_config_end();

    th_config("image: float formats, NONE formats and their accessors");
    set_formats(RGBA, DNONE);
    image = icetImageAssignBuffer(storage, 2, 2);
    check_header(buf, MAGIC_IMAGE, RGBA, DNONE, 2, 2, 4, 92);
    TH_CHECK((unsigned char *)icetImageGetColorf(image) == buf + 28, "f");
    icetImageGetColorConstVoid(image, &ps);
    TH_CHECK_INT(ps, 16);
    icetImageGetDepthConstVoid(image, &ps);
    TH_CHECK_INT(ps, 0);
    icetDiagnostics(ICET_DIAG_OFF);
    TH_CHECK(icetImageGetColorub(image) == NULL, "ub view of float");
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(icetImageGetColorcui(image) == NULL, "cui view of float");
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(icetImageGetDepthf(image) == NULL, "depth of depth NONE");
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    set_formats(RGB, DF);
    image = icetImageAssignBuffer(storage, 2, 2);
    check_header(buf, MAGIC_IMAGE, RGB, DF, 2, 2, 4, 92);
    TH_CHECK((const unsigned char *)icetImageGetColorcf(image) == buf + 28,
             "cf");
    TH_CHECK((unsigned char *)icetImageGetDepthf(image) == buf + 28 + 48,
             "RGB depth");
    icetImageGetColorConstVoid(image, &ps);
    TH_CHECK_INT(ps, 12);
    set_formats(CNONE, DF);
    image = icetImageAssignBuffer(storage, 2, 2);
    check_header(buf, MAGIC_IMAGE, CNONE, DF, 2, 2, 4, 44);
    TH_CHECK((unsigned char *)icetImageGetDepthf(image) == buf + 28,
             "depth-only image's depth");
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("image: assign buffer errors");
    icetDiagnostics(ICET_DIAG_OFF);
    set_formats(UB, DF);
    image = icetImageAssignBuffer(NULL, 2, 2);
    TH_CHECK(icetImageIsNull(image), "NULL buffer gave an image");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    memset(storage, 0xAB, sizeof(storage));
    image = icetImageAssignBuffer(storage, -2, 2);
    TH_CHECK(icetImageIsNull(image), "negative width gave an image");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_INT(storage[0], (IceTInt)0xABABABAB);
    /* An invalid format in state is stamped as NONE. */
    icetStateSetInteger(ICET_COLOR_FORMAT, 0x1234);
    image = icetImageAssignBuffer(storage, 2, 2);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    check_header(buf, MAGIC_IMAGE, CNONE, DF, 2, 2, 4, 44);
    icetStateSetInteger(ICET_DEPTH_FORMAT, 0x4321);
    icetStateSetInteger(ICET_COLOR_FORMAT, (IceTInt)UB);
    image = icetImageAssignBuffer(storage, 2, 2);
    TH_CHECK_ICET_ERROR(ICET_INVALID_ENUM);
    check_header(buf, MAGIC_IMAGE, UB, DNONE, 2, 2, 4, 44);
    set_formats(UB, DF);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    th_config_end();
}

static void state_images(void)
{
    IceTImage image, again;
    IceTUByte color[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    IceTFloat depth[2] = {0.5f, 0.25f};

    th_config("image: state buffer images and retrieval");
    set_formats(UB, DF);
    image = icetGetStateBufferImage(ICET_STRATEGY_BUFFER_0, 5, 4);
    check_header(image.opaque_internals, MAGIC_IMAGE, UB, DF, 5, 4, 20,
                 28 + 20*8);
    TH_CHECK(icetStateGetNumEntries(ICET_STRATEGY_BUFFER_0) >= 188,
             "state buffer smaller than the image");
    again = icetRetrieveStateImage(ICET_STRATEGY_BUFFER_0);
    TH_CHECK(icetImageEqual(image, again), "retrieved another image");
    TH_CHECK_INT(icetImageGetWidth(again), 5);
    icetImageSetDimensions(image, 2, 3);
    again = icetRetrieveStateImage(ICET_STRATEGY_BUFFER_0);
    TH_CHECK(icetImageEqual(image, again), "retrieved after resize");
    TH_CHECK_INT(icetImageGetNumPixels(again), 6);
    image = icetGetStatePointerImage(ICET_STRATEGY_BUFFER_1, 2, 1,
                                     color, depth);
    again = icetRetrieveStateImage(ICET_STRATEGY_BUFFER_1);
    TH_CHECK(icetImageEqual(image, again), "retrieved pointer image");
    TH_CHECK(icetImageGetColorcub(again) == color, "retrieved pointers");
    TH_CHECK_NO_ICET_ERROR();
    icetDiagnostics(ICET_DIAG_OFF);
    again = icetRetrieveStateImage(ICET_COLOR_FORMAT);
    TH_CHECK(icetImageIsNull(again), "retrieved an image from an int");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    again = icetRetrieveStateImage(ICET_STRATEGY_BUFFER_5);
    TH_CHECK(icetImageIsNull(again), "retrieved an image from unset state");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    memset(icetGetStateBuffer(ICET_STRATEGY_BUFFER_2, 64), 0, 64);
    again = icetRetrieveStateImage(ICET_STRATEGY_BUFFER_2);
    TH_CHECK(icetImageIsNull(again), "retrieved an image from zeros");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    th_config_end();
}

static void pointer_images(void)
{
    IceTInt storage[16];
    IceTUInt color_words[6];   /* keeps the colour IceTUInt-aligned */
    IceTUByte *color = (IceTUByte *)color_words;
    IceTUByte color_copy[6*4];
    IceTFloat depth[6] = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 1.0f};
    IceTFloat fcolor[6*4];
    IceTInt out_storage[64];
    IceTImage image, out;
    IceTSizeType ps;
    void *packed;
    int i;

    for (i = 0; i < 24; i++) color[i] = (IceTUByte)(10 + i);
    memcpy(color_copy, color, sizeof(color_copy));

    th_config("image: pointer image layout and read-only accessors");
    /* Header then two pointers: 28 + 2*8 on LP64, 28 + 2*4 on ILP32. */
    TH_CHECK_INT(icetImagePointerBufferSize(), sizeof(void *) == 8 ? 44 : 36);
    set_formats(UB, DF);
    image = icetImagePointerAssignBuffer(storage, 3, 2, color, depth);
    TH_CHECK(!icetImageIsNull(image), "pointer image is null");
    check_header(storage, MAGIC_POINTERS, UB, DF, 3, 2, 6, -1);
    TH_CHECK(icetImageGetColorcub(image) == color, "cub");
    TH_CHECK(icetImageGetColorcui(image) == color_words, "cui");
    TH_CHECK(icetImageGetDepthcf(image) == depth, "depth cf");
    TH_CHECK(icetImageGetColorConstVoid(image, &ps) == color, "const void");
    TH_CHECK_INT(ps, 4);
    TH_CHECK(icetImageGetDepthConstVoid(image, &ps) == depth, "depth void");
    TH_CHECK_INT(ps, 4);
    TH_CHECK_NO_ICET_ERROR();

    icetDiagnostics(ICET_DIAG_OFF);
    TH_CHECK(icetImageGetColorub(image) == NULL, "writable ub");
    TH_CHECK_ICET_ERROR(ICET_SANITY_CHECK_FAIL);
    TH_CHECK(icetImageGetColorui(image) == NULL, "writable ui");
    TH_CHECK_ICET_ERROR(ICET_SANITY_CHECK_FAIL);
    TH_CHECK(icetImageGetDepthf(image) == NULL, "writable depth");
    TH_CHECK_ICET_ERROR(ICET_SANITY_CHECK_FAIL);
    TH_CHECK(icetImageGetColorVoid(image, NULL) == NULL, "writable void");
    TH_CHECK_ICET_ERROR(ICET_SANITY_CHECK_FAIL);
    TH_CHECK(icetImageGetDepthVoid(image, NULL) == NULL, "writable dvoid");
    TH_CHECK_ICET_ERROR(ICET_SANITY_CHECK_FAIL);
    icetClearImage(image);
    TH_CHECK_ICET_ERROR(ICET_SANITY_CHECK_FAIL);
    icetImageCorrectBackground(image);
    TH_CHECK_ICET_ERROR(ICET_SANITY_CHECK_FAIL);
    icetImageSetDimensions(image, 1, 1);
    TH_CHECK_ICET_ERROR(ICET_SANITY_CHECK_FAIL);
    TH_CHECK_INT(icetImageGetNumPixels(image), 6);
    out = icetImageAssignBuffer(out_storage, 3, 2);
    icetImageCopyPixels(out, 0, image, 0, 6);
    TH_CHECK_ICET_ERROR(ICET_SANITY_CHECK_FAIL);
    icetImagePackageForSend(image, &packed, &ps);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    TH_CHECK(packed == NULL && ps == 0, "packaged a pointer image");
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    TH_CHECK_BYTES(color, color_copy, sizeof(color_copy));

    /* Reading from a pointer image works. */
    icetImageCopyPixels(image, 1, out, 0, 5);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_BYTES(icetImageGetColorcub(out), color + 4, 5*4);
    TH_CHECK_BYTES(icetImageGetDepthcf(out), depth + 1, 5*sizeof(IceTFloat));
    th_config_end();

    th_config("image: pointer image NULL buffers");
    icetDiagnostics(ICET_DIAG_OFF);
    image = icetImagePointerAssignBuffer(storage, 3, 2, NULL, depth);
    TH_CHECK(icetImageIsNull(image), "NULL colour accepted");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    image = icetImagePointerAssignBuffer(storage, 3, 2, color, NULL);
    TH_CHECK(icetImageIsNull(image), "NULL depth accepted");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    image = icetImagePointerAssignBuffer(NULL, 3, 2, color, depth);
    TH_CHECK(icetImageIsNull(image), "NULL buffer accepted");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    set_formats(CNONE, DF);
    image = icetImagePointerAssignBuffer(storage, 3, 2, NULL, depth);
    TH_CHECK(!icetImageIsNull(image), "colour NONE needs no colour buffer");
    TH_CHECK(icetImageGetDepthcf(image) == depth, "depth of NONE image");
    set_formats(RGBA, DNONE);
    image = icetGetStatePointerImage(ICET_STRATEGY_BUFFER_3, 3, 2,
                                     fcolor, NULL);
    TH_CHECK(!icetImageIsNull(image), "depth NONE needs no depth buffer");
    TH_CHECK(icetImageGetColorcf(image) == fcolor, "float pointer");
    TH_CHECK_NO_ICET_ERROR();
    set_formats(UB, DF);
    th_config_end();
}

static void set_dimensions(void)
{
    IceTInt storage[64];
    IceTImage image;

    th_config("image: set dimensions within the creation pixel count");
    set_formats(UB, DF);
    image = icetImageAssignBuffer(storage, 4, 3);
    icetImageSetDimensions(image, 2, 2);
    TH_CHECK_NO_ICET_ERROR();
    check_header(storage, MAGIC_IMAGE, UB, DF, 2, 2, 12, 28 + 4*8);
    TH_CHECK((unsigned char *)icetImageGetDepthf(image)
             == (unsigned char *)storage + 28 + 16, "depth after resize");
    icetImageSetDimensions(image, 3, 4);
    TH_CHECK_NO_ICET_ERROR();
    check_header(storage, MAGIC_IMAGE, UB, DF, 3, 4, 12, 28 + 12*8);
    icetImageSetDimensions(image, 0, 5);
    check_header(storage, MAGIC_IMAGE, UB, DF, 0, 5, 12, 28);
    icetDiagnostics(ICET_DIAG_OFF);
    icetImageSetDimensions(image, 13, 1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetImageSetDimensions(image, 5, 3);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetImageSetDimensions(image, -1, -1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetImageSetDimensions(image, 65536, 65536);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    check_header(storage, MAGIC_IMAGE, UB, DF, 0, 5, 12, 28);
    icetImageSetDimensions(icetImageNull(), 1, 1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    th_config_end();
}

/* Pixel i of a UBYTE+depth image gets colour bytes base+4i.. and depth
 * base/100 + i/1000. */
static void fill_ub(IceTImage image, int base)
{
    IceTUByte *c = icetImageGetColorub(image);
    IceTFloat *d = icetImageGetDepthf(image);
    IceTSizeType i, n = icetImageGetNumPixels(image);
    for (i = 0; i < 4*n; i++) c[i] = (IceTUByte)(base + i);
    for (i = 0; i < n; i++) d[i] = (IceTFloat)base/100.0f + (IceTFloat)i/1000.0f;
}

static void copy_pixels(void)
{
    IceTInt in_storage[64], out_storage[64];
    IceTImage in, out;
    IceTUByte expected_c[4*4];
    IceTFloat expected_d[4];

    th_config("image: copy pixels");
    set_formats(UB, DF);
    in = icetImageAssignBuffer(in_storage, 4, 1);
    out = icetImageAssignBuffer(out_storage, 2, 2);
    fill_ub(in, 0);
    fill_ub(out, 100);
    memcpy(expected_c, icetImageGetColorcub(out), sizeof(expected_c));
    memcpy(expected_d, icetImageGetDepthcf(out), sizeof(expected_d));
    /* in pixels 1,2 -> out pixels 2,3 */
    memcpy(expected_c + 8, icetImageGetColorcub(in) + 4, 8);
    memcpy(expected_d + 2, icetImageGetDepthcf(in) + 1, 8);
    icetImageCopyPixels(in, 1, out, 2, 2);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_BYTES(icetImageGetColorcub(out), expected_c, sizeof(expected_c));
    TH_CHECK_BYTES(icetImageGetDepthcf(out), expected_d, sizeof(expected_d));
    TH_CHECK_INT(icetImageGetColorcub(out)[8], 4);
    TH_CHECK_INT(icetImageGetColorcub(out)[0], 100);

    /* Overlapping copy inside one image. */
    fill_ub(in, 0);
    icetImageCopyPixels(in, 0, in, 1, 3);
    TH_CHECK_INT(icetImageGetColorcub(in)[4], 0);
    TH_CHECK_INT(icetImageGetColorcub(in)[15], 11);
    TH_CHECK(icetImageGetDepthcf(in)[3] == 0.002f, "overlapping depth");

    icetDiagnostics(ICET_DIAG_OFF);
    icetImageCopyPixels(in, 3, out, 0, 2);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetImageCopyPixels(in, 0, out, 3, 2);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetImageCopyPixels(in, -1, out, 0, 1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetImageCopyPixels(in, 0, out, 0, -1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK_BYTES(icetImageGetColorcub(out), expected_c, sizeof(expected_c));
    set_formats(UB, DNONE);
    out = icetImageAssignBuffer(out_storage, 2, 2);
    icetImageCopyPixels(in, 0, out, 0, 1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    set_formats(RGBA, DF);
    out = icetImageAssignBuffer(out_storage, 2, 2);
    icetImageCopyPixels(in, 0, out, 0, 1);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    set_formats(UB, DF);
    th_config_end();

    th_config("image: copy pixels of float colour");
    set_formats(RGB, DNONE);
    in = icetImageAssignBuffer(in_storage, 3, 1);
    out = icetImageAssignBuffer(out_storage, 3, 1);
    {
        IceTFloat *f = icetImageGetColorf(in);
        IceTFloat *g = icetImageGetColorf(out);
        int i;
        for (i = 0; i < 9; i++) { f[i] = 0.5f*(IceTFloat)i; g[i] = -1.0f; }
        icetImageCopyPixels(in, 2, out, 0, 1);
        TH_CHECK(g[0] == 3.0f && g[1] == 3.5f && g[2] == 4.0f && g[3] == -1.0f,
                 "RGB float copy: %g %g %g %g", g[0], g[1], g[2], g[3]);
    }
    TH_CHECK_NO_ICET_ERROR();
    set_formats(UB, DF);
    th_config_end();
}

static void copy_region(void)
{
    IceTInt in_storage[128], out_storage[128];
    IceTImage in, out;
    const IceTInt in_vp[4] = {1, 1, 2, 2};
    const IceTInt out_vp[4] = {0, 1, 2, 2};
    const IceTInt bad_size[4] = {0, 0, 2, 1};
    const IceTInt outside[4] = {2, 2, 2, 2};
    int x, y, ok = 1;

    th_config("image: copy region");
    set_formats(UB, DF);
    in = icetImageAssignBuffer(in_storage, 4, 3);
    out = icetImageAssignBuffer(out_storage, 3, 3);
    fill_ub(in, 0);
    fill_ub(out, 100);
    icetImageCopyRegion(in, in_vp, out, out_vp);
    TH_CHECK_NO_ICET_ERROR();
    for (y = 0; y < 3; y++) {
        for (x = 0; x < 3; x++) {
            int o = y*3 + x;
            int copied = y >= 1 && x < 2;
            int src = copied ? (y*4 + x + 1) : -1;
            IceTUByte want = copied ? (IceTUByte)(4*src) : (IceTUByte)(100 + 4*o);
            IceTFloat want_d = copied ? (IceTFloat)src/1000.0f
                                      : 1.0f + (IceTFloat)o/1000.0f;
            ok &= TH_CHECK(icetImageGetColorcub(out)[4*o] == want,
                           "pixel %d,%d colour %d, expected %d", x, y,
                           icetImageGetColorcub(out)[4*o], want);
            ok &= TH_CHECK(icetImageGetDepthcf(out)[o] == want_d,
                           "pixel %d,%d depth %g, expected %g", x, y,
                           icetImageGetDepthcf(out)[o], want_d);
        }
    }
    (void)ok;
    icetDiagnostics(ICET_DIAG_OFF);
    icetImageCopyRegion(in, in_vp, out, bad_size);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetImageCopyRegion(in, outside, out, outside);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetImageCopyRegion(in, NULL, out, out_vp);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    set_formats(UB, DNONE);
    out = icetImageAssignBuffer(out_storage, 3, 3);
    icetImageCopyRegion(in, in_vp, out, out_vp);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    set_formats(UB, DF);
    th_config_end();
}

/* Background (0, 0.5, 1, 0.25) and its word: bytes 0, 127, 255, 63. */
static void set_background(IceTEnum color_pname, IceTEnum word_pname)
{
    const IceTFloat bg[4] = {0.0f, 0.5f, 1.0f, 0.25f};
    const IceTUByte bytes[4] = {0, 127, 255, 63};
    IceTInt word;
    memcpy(&word, bytes, 4);
    icetStateSetFloatv(color_pname, 4, bg);
    icetStateSetInteger(word_pname, word);
}

static void clears(void)
{
    IceTInt storage[128];
    IceTImage image;
    const IceTUByte bg_bytes[4] = {0, 127, 255, 63};
    const IceTFloat bg[4] = {0.0f, 0.5f, 1.0f, 0.25f};
    const IceTInt region[4] = {1, 1, 2, 1};
    const IceTInt clipped[4] = {2, 1, 10, 10};
    const IceTInt empty[4] = {1, 1, 0, 2};
    IceTSizeType i;
    int ok;

    th_config("image: clear to the background, depth 1");
    set_background(ICET_BACKGROUND_COLOR, ICET_BACKGROUND_COLOR_WORD);
    set_formats(UB, DF);
    image = icetImageAssignBuffer(storage, 3, 2);
    fill_ub(image, 7);
    icetClearImage(image);
    for (i = 0; i < 6; i++) {
        TH_CHECK_BYTES(icetImageGetColorcub(image) + 4*i, bg_bytes, 4);
        TH_CHECK(icetImageGetDepthcf(image)[i] == 1.0f, "depth %d", (int)i);
    }
    set_formats(RGBA, DF);
    image = icetImageAssignBuffer(storage, 3, 2);
    memset(icetImageGetColorf(image), 0x55, 6*16);
    icetClearImage(image);
    for (i = 0; i < 6; i++) {
        TH_CHECK_BYTES(icetImageGetColorcf(image) + 4*i, bg, 16);
        TH_CHECK(icetImageGetDepthcf(image)[i] == 1.0f, "depth %d", (int)i);
    }
    set_formats(RGB, DNONE);
    image = icetImageAssignBuffer(storage, 3, 2);
    icetClearImage(image);
    for (i = 0; i < 6; i++) {
        TH_CHECK_BYTES(icetImageGetColorcf(image) + 3*i, bg, 12);
    }
    set_formats(CNONE, DF);
    image = icetImageAssignBuffer(storage, 3, 2);
    icetClearImage(image);
    for (i = 0; i < 6; i++) {
        TH_CHECK(icetImageGetDepthcf(image)[i] == 1.0f, "depth %d", (int)i);
    }
    icetClearImage(icetImageNull());
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();

    th_config("image: clear around a region");
    set_formats(UB, DF);
    image = icetImageAssignBuffer(storage, 4, 3);
    fill_ub(image, 0);
    icetImageClearAroundRegion(image, region); /* under test */
    ok = 1;
    for (i = 0; i < 12; i++) {
        int kept = i == 5 || i == 6;   /* (1,1) and (2,1) */
        IceTUByte want[4] = {(IceTUByte)(4*i), (IceTUByte)(4*i + 1),
                             (IceTUByte)(4*i + 2), (IceTUByte)(4*i + 3)};
        ok &= TH_CHECK_BYTES(icetImageGetColorcub(image) + 4*i,
                             kept ? want : bg_bytes, 4);
        ok &= TH_CHECK(icetImageGetDepthcf(image)[i]
                       == (kept ? (IceTFloat)i/1000.0f : 1.0f),
                       "depth of pixel %d", (int)i);
    }
    fill_ub(image, 0);
    icetImageClearAroundRegion(image, clipped);
    for (i = 0; i < 12; i++) {
        int kept = (i % 4) >= 2 && i >= 4;
        TH_CHECK(icetImageGetDepthcf(image)[i]
                 == (kept ? (IceTFloat)i/1000.0f : 1.0f),
                 "clipped region: depth of pixel %d", (int)i);
    }
    fill_ub(image, 0);
    icetImageClearAroundRegion(image, empty);
    for (i = 0; i < 12; i++) {
        TH_CHECK(icetImageGetDepthcf(image)[i] == 1.0f,
                 "empty region: depth of pixel %d", (int)i);
    }
    TH_CHECK_NO_ICET_ERROR();
    (void)ok;
    th_config_end();

    th_config("image: clear to the true background");
    set_background(ICET_TRUE_BACKGROUND_COLOR,
                   ICET_TRUE_BACKGROUND_COLOR_WORD);
    icetStateSetFloatv(ICET_BACKGROUND_COLOR, 4, bg);
    icetStateSetInteger(ICET_BACKGROUND_COLOR_WORD, 0); /* transparent */
    image = icetImageAssignBuffer(storage, 2, 1);
    fill_ub(image, 9);
    icetClearImageTrueBackground(image);
    TH_CHECK_BYTES(icetImageGetColorcub(image), bg_bytes, 4);
    TH_CHECK_BYTES(icetImageGetColorcub(image) + 4, bg_bytes, 4);
    TH_CHECK(icetImageGetDepthcf(image)[1] == 1.0f, "true bg depth");
    TH_CHECK_NO_ICET_ERROR();
    th_config_end();
}

static void package(void)
{
    IceTInt storage[64];
    IceTInt *copy;
    IceTInt saved[7];
    IceTImage image, got;
    void *buffer;
    IceTSizeType size;
    int corruption;

    th_config("image: package for send and unpackage round trip");
    set_formats(UB, DF);
    image = icetImageAssignBuffer(storage, 4, 3);
    icetImageSetDimensions(image, 3, 2);
    fill_ub(image, 20);
    icetImagePackageForSend(image, &buffer, &size);
    TH_CHECK(buffer == (void *)storage, "package copied the image");
    TH_CHECK_INT(size, 76);
    copy = (IceTInt *)malloc(76);
    memcpy(copy, buffer, 76);
    got = icetImageUnpackageFromReceive(copy);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK(got.opaque_internals == (void *)copy, "unpackage moved");
    /* Capacity becomes the received pixel count (was 12). */
    check_header(copy, MAGIC_IMAGE, UB, DF, 3, 2, 6, 76);
    TH_CHECK_BYTES(icetImageGetColorcub(got), icetImageGetColorcub(image), 24);
    TH_CHECK_BYTES(icetImageGetDepthcf(got), icetImageGetDepthcf(image), 24);
    th_config_end();

    th_config("image: unpackage rejects corrupted headers");
    icetDiagnostics(ICET_DIAG_OFF);
    memcpy(saved, copy, sizeof(saved));
    for (corruption = 0; corruption < 9; corruption++) {
        memcpy(copy, saved, sizeof(saved));
        switch (corruption) {
          case 0: copy[0] = 0x004D6000; break;       /* sparse magic */
          case 1: copy[0] = MAGIC_POINTERS; break;   /* pointers never travel */
          case 2: copy[0] = 0x12345678; break;
          case 3: copy[1] = 0xC004; break;
          case 4: copy[2] = 0xD002; break;
          case 5: copy[3] = -3; break;
          case 6: copy[6] = 75; break;               /* size disagrees */
          case 7: copy[4] = 3; break;                /* 9 pixels, 76 bytes */
          case 8: copy[3] = 65536; copy[4] = 65536; break;
        }
        {
            IceTInt before[7];
            memcpy(before, copy, sizeof(before));
            got = icetImageUnpackageFromReceive(copy);
            TH_CHECK(icetImageIsNull(got), "corruption %d accepted",
                     corruption);
            TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
            TH_CHECK_BYTES(copy, before, sizeof(before));
        }
    }
    got = icetImageUnpackageFromReceive(NULL);
    TH_CHECK(icetImageIsNull(got), "NULL accepted");
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    icetImagePackageForSend(icetImageNull(), &buffer, &size);
    TH_CHECK_ICET_ERROR(ICET_INVALID_VALUE);
    TH_CHECK(buffer == NULL && size == 0, "packaged the null image");
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    free(copy);
    th_config_end();
}

static void correct_background(void)
{
    IceTInt storage[64];
    IceTImage image;
    IceTUByte *c;
    IceTFloat *f;
    /* true background (0, 128, 255, 255) / (0, .5, 1, 1) */
    const IceTFloat bgf[4] = {0.0f, 0.5f, 1.0f, 1.0f};
    const IceTUByte bgb[4] = {0, 128, 255, 255};
    const IceTUByte in[16] = {100, 50, 0, 128,  0, 0, 0, 0,
                              10, 20, 30, 255,  200, 200, 200, 0};
    /* front + round(back*(255 - front.alpha)/255), clamped:
     * G of pixel 0: 50 + round(128*127/255 = 63.75) = 114;
     * B of pixel 0: 0 + round(255*127/255) = 127;
     * pixel 3 is not premultiplied: 200 + 128 and 200 + 255 clamp. */
    const IceTUByte want[16] = {100, 114, 127, 255,  0, 128, 255, 255,
                                10, 20, 30, 255,  200, 255, 255, 255};
    const IceTFloat inf[8] = {0.25f, 0.125f, 0.0f, 0.5f,  0, 0, 0, 0};
    const IceTFloat wantf[8] = {0.25f, 0.375f, 0.5f, 1.0f,
                                0.0f, 0.5f, 1.0f, 1.0f};
    const IceTFloat inrgb[6] = {0.25f, 0.5f, 0.75f, 0.0f, 0.0f, 0.0f};
    IceTInt word;

    th_config("image: correct background, RGBA_UBYTE");
    memcpy(&word, bgb, 4);
    icetStateSetFloatv(ICET_TRUE_BACKGROUND_COLOR, 4, bgf);
    icetStateSetInteger(ICET_TRUE_BACKGROUND_COLOR_WORD, word);
    set_formats(UB, DF);
    image = icetImageAssignBuffer(storage, 4, 1);
    c = icetImageGetColorub(image);
    memcpy(c, in, 16);
    icetImageGetDepthf(image)[0] = 0.5f;
    icetImageCorrectBackground(image);
    TH_CHECK_NO_ICET_ERROR();
    TH_CHECK_BYTES(c, want, 16);
    TH_CHECK(icetImageGetDepthcf(image)[0] == 0.5f, "depth changed");
    th_config_end();

    th_config("image: correct background, float formats");
    set_formats(RGBA, DNONE);
    image = icetImageAssignBuffer(storage, 2, 1);
    f = icetImageGetColorf(image);
    memcpy(f, inf, sizeof(inf));
    icetImageCorrectBackground(image);
    TH_CHECK_BYTES(f, wantf, sizeof(wantf));
    set_formats(RGB, DNONE);
    image = icetImageAssignBuffer(storage, 2, 1);
    f = icetImageGetColorf(image);
    memcpy(f, inrgb, sizeof(inrgb));
    icetImageCorrectBackground(image);
    TH_CHECK_BYTES(f, inrgb, sizeof(inrgb));
    TH_CHECK_NO_ICET_ERROR();
    set_formats(UB, DF);
    th_config_end();
}

static void adjust(void)
{
    IceTInt storage[64];
    IceTImage image;
    IceTUByte *c;

    th_config("image: adjust for output and input");
    set_formats(UB, DF);
    TH_CHECK(icetIsEnabled(ICET_COMPOSITE_ONE_BUFFER), "ONE_BUFFER default");
    image = icetImageAssignBuffer(storage, 3, 2);
    fill_ub(image, 1);
    c = icetImageGetColorub(image);
    storage[0] |= 1;   /* as if layered */
    icetImageAdjustForOutput(image);
    check_header(storage, MAGIC_IMAGE, UB, DNONE, 3, 2, 6, 28 + 24);
    TH_CHECK(icetImageGetColorub(image) == c, "colour moved");
    TH_CHECK_INT(c[23], 24);
    icetDiagnostics(ICET_DIAG_OFF);
    TH_CHECK(icetImageGetDepthf(image) == NULL, "depth after output");
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    icetImageAdjustForInput(image);
    check_header(storage, MAGIC_IMAGE, UB, DF, 3, 2, 6, 76);
    TH_CHECK(icetImageGetDepthcf(image)[5] == 0.01f + 0.005f, "depth kept");

    icetDisable(ICET_COMPOSITE_ONE_BUFFER);
    icetImageAdjustForOutput(image);
    check_header(storage, MAGIC_IMAGE, UB, DF, 3, 2, 6, 76);
    icetEnable(ICET_COMPOSITE_ONE_BUFFER);
    set_formats(CNONE, DF);
    image = icetImageAssignBuffer(storage, 3, 2);
    icetImageAdjustForOutput(image);
    check_header(storage, MAGIC_IMAGE, CNONE, DF, 3, 2, 6, 52);
    icetImageAdjustForOutput(icetImageNull());
    TH_CHECK_NO_ICET_ERROR();

    /* Input under another colour format is refused. */
    set_formats(RGBA, DF);
    icetDiagnostics(ICET_DIAG_OFF);
    icetImageAdjustForInput(image);
    TH_CHECK_ICET_ERROR(ICET_INVALID_OPERATION);
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    check_header(storage, MAGIC_IMAGE, CNONE, DF, 3, 2, 6, 52);
    set_formats(UB, DF);
    th_config_end();
}

int t_image(void)
{
    IceTContext context = icetCreateContext(th_comm());
    icetDiagnostics(ICET_DIAG_WARNINGS | ICET_DIAG_ALL_NODES);
    null_image();
    buffer_sizes();
    assign_and_accessors();
    state_images();
    pointer_images();
    set_dimensions();
    copy_pixels();
    copy_region();
    clears();
    package();
    correct_background();
    adjust();
    icetDestroyContext(context);
    return th_failures() == 0 ? 0 : 1;
}
