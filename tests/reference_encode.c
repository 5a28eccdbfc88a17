/* reference_encode.c - the sparse byte formats described in
 * src/include/IceTDevImage.h (classic active-pixel runs and layered runs),
 * encoded and decoded plainly from raw library-format arrays. */

#include "reference.h"

#include <stdlib.h>
#include <string.h>

#define REF_HEADER_BYTES 28
#define REF_SPARSE_MAGIC 0x004D6000
#define REF_SPARSE_LAYERED_MAGIC 0x004D6001

static void put_int(unsigned char *at, IceTInt v) { memcpy(at, &v, 4); }
static void put_u32(unsigned char *at, IceTUnsignedInt32 v)
{
    memcpy(at, &v, 4);
}
static IceTInt get_int(const unsigned char *at)
{
    IceTInt v;
    memcpy(&v, at, 4);
    return v;
}
static IceTUnsignedInt32 get_u32(const unsigned char *at)
{
    IceTUnsignedInt32 v;
    memcpy(&v, at, 4);
    return v;
}

static void put_header(unsigned char *out, IceTInt magic, IceTEnum cf,
                       IceTEnum df, int w, int h, int max_pixels,
                       size_t bytes)
{
    put_int(out + 0, magic);
    put_int(out + 4, (IceTInt)cf);
    put_int(out + 8, (IceTInt)df);
    put_int(out + 12, w);
    put_int(out + 16, h);
    put_int(out + 20, max_pixels);
    put_int(out + 24, (IceTInt)bytes);
}

long long ref_sparse_bound(size_t record_bytes, long long num_pixels)
{
    long long r = (long long)record_bytes;
    long long bound = REF_HEADER_BYTES + 8 + num_pixels * r;
    if (r < 8) {
        bound += (8 - r) * ((num_pixels + 1) / 2);
    }
    return bound;
}

/* Alpha of a raw colour: the byte, or the float. */
static int alpha_nonzero(IceTEnum cf, const unsigned char *c)
{
    if (cf == ICET_IMAGE_COLOR_RGBA_UBYTE) {
        return c[3] != 0;
    } else {
        float a;
        memcpy(&a, c + 12, sizeof(a));
        return a != 0.0f;
    }
}

size_t ref_encode_sparse(IceTEnum mode, IceTEnum color_format,
                         IceTEnum depth_format, int width, int height,
                         int max_pixels, const void *color,
                         const float *depth, void *out, size_t out_size)
{
    const unsigned char *col = (const unsigned char *)color;
    unsigned char *o = (unsigned char *)out;
    size_t cb = ref_color_bytes(color_format);
    size_t db, rec, pos = REF_HEADER_BYTES;
    IceTEnum header_depth;
    int zmode = mode == ICET_COMPOSITE_MODE_Z_BUFFER;
    int p = 0, n;

    if (width < 0 || height < 0 || out_size < REF_HEADER_BYTES) {
        return 0;
    }
    if (zmode) {
        if (depth_format != ICET_IMAGE_DEPTH_FLOAT || !depth) return 0;
        if (cb == 0 && color_format != ICET_IMAGE_COLOR_NONE) return 0;
        header_depth = depth_format;
    } else if (mode == ICET_COMPOSITE_MODE_BLEND) {
        if (color_format != ICET_IMAGE_COLOR_RGBA_UBYTE &&
            color_format != ICET_IMAGE_COLOR_RGBA_FLOAT) return 0;
        header_depth = ICET_IMAGE_DEPTH_NONE;
    } else {
        return 0;
    }
    if (cb && !color) return 0;
    db = ref_depth_bytes(header_depth);
    rec = cb + db;
    n = width * height;

    while (p < n) {
        size_t run = pos;
        IceTUnsignedInt32 inactive = 0, active = 0;
        if (pos + 8 > out_size) return 0;
        pos += 8;
        while (p < n && !(zmode ? depth[p] < 1.0f
                                : alpha_nonzero(color_format, col + cb * p))) {
            inactive++;
            p++;
        }
        while (p < n && (zmode ? depth[p] < 1.0f
                               : alpha_nonzero(color_format, col + cb * p))) {
            if (pos + rec > out_size) return 0;
            if (cb) memcpy(o + pos, col + cb * (size_t)p, cb);
            if (db) memcpy(o + pos + cb, depth + p, db);
            pos += rec;
            active++;
            p++;
        }
        put_u32(o + run, inactive);
        put_u32(o + run + 4, active);
    }
    put_header(o, REF_SPARSE_MAGIC, color_format, header_depth, width,
               height, max_pixels, pos);
    return pos;
}

static int fail(const char **why, const char *reason)
{
    if (why) *why = reason;
    return 0;
}

/* Inside the decoders: free what was allocated, give the reason. */
#define REJECT(msg) \
    do { ref_sparse_free(out); return fail(why, msg); } while (0)

int ref_decode_sparse(const void *buf, size_t buf_size, ref_sparse *out,
                      const char **why)
{
    const unsigned char *b = (const unsigned char *)buf;
    size_t cb, db, rec, pos = REF_HEADER_BYTES, size;
    long long n, p = 0;

    memset(out, 0, sizeof(*out));
    if (!b || buf_size < REF_HEADER_BYTES)
        return fail(why, "buffer smaller than a header");
    if (get_int(b) != REF_SPARSE_MAGIC) return fail(why, "bad magic number");
    out->color_format = (IceTEnum)get_int(b + 4);
    out->depth_format = (IceTEnum)get_int(b + 8);
    out->width = get_int(b + 12);
    out->height = get_int(b + 16);
    out->max_pixels = get_int(b + 20);
    out->byte_size = get_int(b + 24);
    cb = ref_color_bytes(out->color_format);
    db = ref_depth_bytes(out->depth_format);
    if (cb == 0 && out->color_format != ICET_IMAGE_COLOR_NONE)
        return fail(why, "bad colour format");
    if (db == 0 && out->depth_format != ICET_IMAGE_DEPTH_NONE)
        return fail(why, "bad depth format");
    if (out->width < 0 || out->height < 0) return fail(why, "negative size");
    if (out->byte_size < REF_HEADER_BYTES || (size_t)out->byte_size > buf_size)
        return fail(why, "bytes-used field outside [28, buffer size]");
    size = (size_t)out->byte_size;
    rec = cb + db;
    n = (long long)out->width * out->height;
    if ((long long)(rec * 2 + 8) * n > 1ll << 40)
        return fail(why, "absurd size");

    out->active = (unsigned char *)calloc((size_t)n + 1, 1);
    out->color = (unsigned char *)calloc((size_t)n * cb + 1, 1);
    out->depth = db ? (float *)malloc(((size_t)n + 1) * sizeof(float)) : NULL;
    if (!out->active || !out->color || (db && !out->depth)) {
        REJECT("out of memory");
    }
    for (p = 0; db && p < n; p++) out->depth[p] = 1.0f;
    p = 0;

    /* Trailing zero-length runs are legal, so read until the bytes end. */
    while (pos < size) {
        long long inactive, active, k;
        if (pos + 8 > size) REJECT("truncated run header");
        inactive = get_u32(b + pos);
        active = get_u32(b + pos + 4);
        pos += 8;
        out->num_runs++;
        if (p + inactive + active > n)
            REJECT("runs cover more than width*height pixels");
        p += inactive;
        if ((long long)(size - pos) < active * (long long)rec)
            REJECT("truncated pixel records");
        for (k = 0; k < active; k++, p++) {
            out->active[p] = 1;
            memcpy(out->color + (size_t)p * cb, b + pos, cb);
            if (db) memcpy(out->depth + p, b + pos + cb, db);
            pos += rec;
        }
    }
    if (p != n) REJECT("runs cover fewer than width*height pixels");
    return 1;
}

void ref_sparse_free(ref_sparse *s)
{
    free(s->active);
    free(s->color);
    free(s->depth);
    s->active = NULL;
    s->color = NULL;
    s->depth = NULL;
}

void ref_sparse_to_image(const ref_sparse *s, const double bg[4],
                         ref_image *img)
{
    int p, n = s->width * s->height;
    size_t cb = ref_color_bytes(s->color_format);
    for (p = 0; p < n; p++) {
        if (s->active[p]) {
            ref_image one;
            one.width = one.height = 1;
            one.color = img->color + 4 * p;
            one.depth = img->depth + p;
            ref_image_import(&one, s->color_format, s->depth_format,
                             s->color + (size_t)p * cb,
                             s->depth ? s->depth + p : NULL);
            if (!s->depth) img->depth[p] = 1.0;
        } else {
            memcpy(img->color + 4 * p, bg, 4 * sizeof(double));
            img->depth[p] = 1.0;
        }
    }
}

size_t ref_encode_sparse_layered(IceTEnum color_format, int width,
                                 int height, int num_layers, int max_pixels,
                                 const void *color, const float *depth,
                                 void *out, size_t out_size)
{
    const unsigned char *col = (const unsigned char *)color;
    unsigned char *o = (unsigned char *)out;
    size_t cb = ref_color_bytes(color_format);
    size_t frag = cb + 4, cnt = sizeof(IceTLayerCount);
    size_t pos = REF_HEADER_BYTES;
    int p = 0, n;

    if (color_format != ICET_IMAGE_COLOR_RGBA_UBYTE &&
        color_format != ICET_IMAGE_COLOR_RGBA_FLOAT) return 0;
    if (width < 0 || height < 0 || num_layers < 0 || !col || !depth ||
        out_size < REF_HEADER_BYTES) return 0;
    n = width * height;

    while (p < n) {
        size_t run = pos;
        IceTUnsignedInt32 inactive = 0, active = 0, fragments = 0;
        if (pos + 12 > out_size) return 0;
        pos += 12;
        while (p < n) {
            int count = 0;
            size_t first = (size_t)p * (size_t)num_layers;
            while (count < num_layers &&
                   alpha_nonzero(color_format, col + (first + count) * cb)) {
                count++;
            }
            if (count == 0) {
                if (active > 0) break;   /* a new run starts here */
                inactive++;
                p++;
                continue;
            }
            {
                IceTLayerCount c = (IceTLayerCount)count;
                int l;
                if ((int)c != count) return 0;
                if (pos + cnt + (size_t)count * frag > out_size) return 0;
                memcpy(o + pos, &c, cnt);
                pos += cnt;
                for (l = 0; l < count; l++) {
                    memcpy(o + pos, col + (first + l) * cb, cb);
                    memcpy(o + pos + cb, depth + first + l, 4);
                    pos += frag;
                }
            }
            active++;
            fragments += (IceTUnsignedInt32)count;
            p++;
        }
        put_u32(o + run, inactive);
        put_u32(o + run + 4, active);
        put_u32(o + run + 8, fragments);
    }
    put_header(o, REF_SPARSE_LAYERED_MAGIC, color_format,
               ICET_IMAGE_DEPTH_FLOAT, width, height, max_pixels, pos);
    return pos;
}

void ref_sparse_layered_free(ref_sparse_layered *s)
{
    free(s->counts);
    free(s->first);
    free(s->color);
    free(s->depth);
    s->counts = s->first = NULL;
    s->color = NULL;
    s->depth = NULL;
}

#define REJECT_LAYERED(msg) \
    do { ref_sparse_layered_free(out); return fail(why, msg); } while (0)

int ref_decode_sparse_layered(const void *buf, size_t buf_size,
                              ref_sparse_layered *out, const char **why)
{
    const unsigned char *b = (const unsigned char *)buf;
    size_t cb, frag, cnt = sizeof(IceTLayerCount), pos = REF_HEADER_BYTES;
    size_t size, max_frags;
    long long n, p = 0;

    memset(out, 0, sizeof(*out));
    if (!b || buf_size < REF_HEADER_BYTES)
        return fail(why, "buffer smaller than a header");
    if (get_int(b) != REF_SPARSE_LAYERED_MAGIC)
        return fail(why, "bad magic number");
    out->color_format = (IceTEnum)get_int(b + 4);
    out->width = get_int(b + 12);
    out->height = get_int(b + 16);
    out->max_pixels = get_int(b + 20);
    out->byte_size = get_int(b + 24);
    cb = ref_color_bytes(out->color_format);
    if (cb == 0 && out->color_format != ICET_IMAGE_COLOR_NONE)
        return fail(why, "bad colour format");
    if ((IceTEnum)get_int(b + 8) != ICET_IMAGE_DEPTH_FLOAT)
        return fail(why, "depth format is not FLOAT");
    if (out->width < 0 || out->height < 0) return fail(why, "negative size");
    if (out->byte_size < REF_HEADER_BYTES || (size_t)out->byte_size > buf_size)
        return fail(why, "bytes-used field outside [28, buffer size]");
    size = (size_t)out->byte_size;
    frag = cb + 4;
    n = (long long)out->width * out->height;
    if (n > (1ll << 31)) return fail(why, "absurd size");
    max_frags = size / frag + 1;   /* no stream holds more fragments */

    out->counts = (int *)calloc((size_t)n + 1, sizeof(int));
    out->first = (int *)calloc((size_t)n + 1, sizeof(int));
    out->color = (unsigned char *)malloc(max_frags * cb + 1);
    out->depth = (float *)malloc(max_frags * sizeof(float));
    if (!out->counts || !out->first || !out->color || !out->depth)
        REJECT_LAYERED("out of memory");

    while (pos < size) {
        long long inactive, active, frags, sum = 0, k;
        if (pos + 12 > size) REJECT_LAYERED("truncated run header");
        inactive = get_u32(b + pos);
        active = get_u32(b + pos + 4);
        frags = get_u32(b + pos + 8);
        pos += 12;
        out->num_runs++;
        if (p + inactive + active > n)
            REJECT_LAYERED("runs cover more than width*height pixels");
        for (k = 0; k < inactive; k++, p++) out->first[p] = out->num_fragments;
        for (k = 0; k < active; k++, p++) {
            IceTLayerCount c;
            long long l, count;
            if (pos + cnt > size) REJECT_LAYERED("truncated fragment count");
            memcpy(&c, b + pos, cnt);
            pos += cnt;
            count = (long long)c;
            if (count < 0 || (long long)(size - pos) < count * (long long)frag)
                REJECT_LAYERED("truncated fragments");
            out->counts[p] = (int)count;
            out->first[p] = out->num_fragments;
            for (l = 0; l < count; l++) {
                size_t f = (size_t)out->num_fragments++;
                memcpy(out->color + f * cb, b + pos, cb);
                memcpy(out->depth + f, b + pos + cb, 4);
                pos += frag;
            }
            sum += count;
        }
        if (active > 0 && sum != frags)
            REJECT_LAYERED("run fragment total differs from its counts");
    }
    if (p != n) REJECT_LAYERED("runs cover fewer than width*height pixels");
    return 1;
}
