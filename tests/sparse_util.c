/* sparse_util.c - see sparse_util.h. */

#include "sparse_util.h"
#include "harness.h"

#include <IceTDevState.h>

#include <stdlib.h>
#include <string.h>

#define SU_MAX_ALLOCS 256

static void *su_allocs[SU_MAX_ALLOCS];
static int su_num_allocs;
static IceTContext su_context;
static int su_have_context;

void su_reset(su_bytes *s) { s->n = 0; }

void su_raw(su_bytes *s, const void *p, size_t n)
{
    if (s->n + n > sizeof(s->b)) {
        TH_CHECK(0, "expected stream too long");
        return;
    }
    memcpy(s->b + s->n, p, n);
    s->n += n;
}

void su_u32(su_bytes *s, unsigned int v)
{
    IceTUnsignedInt32 w = (IceTUnsignedInt32)v;
    su_raw(s, &w, 4);
}

void su_f32(su_bytes *s, float v) { su_raw(s, &v, 4); }

void su_u8(su_bytes *s, unsigned int v)
{
    unsigned char c = (unsigned char)v;
    su_raw(s, &c, 1);
}

void su_header(su_bytes *s, IceTInt magic, IceTInt color, IceTInt depth,
               IceTInt w, IceTInt h, IceTInt max_pixels)
{
    IceTInt fields[7];
    fields[0] = magic;
    fields[1] = color;
    fields[2] = depth;
    fields[3] = w;
    fields[4] = h;
    fields[5] = max_pixels;
    fields[6] = 0;
    su_reset(s);
    su_raw(s, fields, sizeof(fields));
}

void su_finish(su_bytes *s)
{
    IceTInt n = (IceTInt)s->n;
    memcpy(s->b + 24, &n, 4);
}

void su_formats(IceTEnum mode, IceTEnum color, IceTEnum depth)
{
    icetCompositeMode(mode);
    icetSetColorFormat(color);
    icetSetDepthFormat(depth);
}

void su_begin(IceTEnum mode, IceTEnum color, IceTEnum depth)
{
    su_context = icetCreateContext(th_comm());
    su_have_context = 1;
    su_formats(mode, color, depth);
}

void su_end(void)
{
    int i;
    for (i = 0; i < su_num_allocs; i++) free(su_allocs[i]);
    su_num_allocs = 0;
    if (su_have_context) {
        icetDestroyContext(su_context);
        su_have_context = 0;
    }
}

void *su_alloc(size_t n)
{
    void *p;
    if (su_num_allocs >= SU_MAX_ALLOCS) {
        TH_CHECK(0, "too many test allocations");
        return NULL;
    }
    p = calloc(1, n > 0 ? n : 1);
    su_allocs[su_num_allocs++] = p;
    return p;
}

IceTImage su_image(IceTSizeType w, IceTSizeType h)
{
    return icetImageAssignBuffer(su_alloc((size_t)icetImageBufferSize(w, h)),
                                 w, h);
}

IceTSparseImage su_sparse(IceTSizeType w, IceTSizeType h)
{
    return icetSparseImageAssignBuffer(
        su_alloc((size_t)icetSparseImageBufferSize(w, h)), w, h);
}

static void su_set_bg(IceTEnum color_pname, IceTEnum word_pname,
                      const IceTUByte ub[4], const IceTFloat f[4])
{
    IceTInt word;
    memcpy(&word, ub, 4);
    icetStateSetFloatv(color_pname, 4, f);
    icetStateSetInteger(word_pname, word);
}

void su_background(const IceTUByte ub[4], const IceTFloat f[4])
{
    su_set_bg(ICET_BACKGROUND_COLOR, ICET_BACKGROUND_COLOR_WORD, ub, f);
}

void su_true_background(const IceTUByte ub[4], const IceTFloat f[4])
{
    su_set_bg(ICET_TRUE_BACKGROUND_COLOR, ICET_TRUE_BACKGROUND_COLOR_WORD,
              ub, f);
}

const unsigned char *su_sparse_bytes(IceTSparseImage image, size_t *n)
{
    *n = (size_t)icetSparseImageGetCompressedBufferSize(image);
    return (const unsigned char *)image.opaque_internals;
}

int su_check_sparse(IceTSparseImage image, const su_bytes *expected,
                    const char *file, int line)
{
    size_t n;
    const unsigned char *got;
    if (icetSparseImageIsNull(image)) {
        return th_fail(file, line, "null sparse image");
    }
    got = su_sparse_bytes(image, &n);
    if (n != expected->n) {
        return th_fail(file, line, "sparse image has %d bytes, expected %d",
                       (int)n, (int)expected->n);
    }
    return th_check_bytes(got, expected->b, n, "sparse image", file, line);
}
